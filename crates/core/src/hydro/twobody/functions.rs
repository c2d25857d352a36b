//! The ten two-sphere resistance scalars at any gap, in Kim & Karrila scaling (docs/physics.md §3.1).
//!
//! Each function is evaluated in Jeffrey & Onishi's "lubrication form": the closed-form functions
//! `B1 = y^p / (1 - y^2)` (the `1/xi` squeeze), `B2` (the `log(1/xi)` shear and rotation) and `B3`
//! (the `xi log(1/xi)` term), with `y = 2/s`, carry the singular near-contact behaviour with the
//! coefficients of the near-contact asymptotics (G1, G2, G3, g2, ...), and the twin-multipole series
//! supplies the rest: `X = sum_j g_j B_j(y) + sum_k (e_k - sum_j g_j sigma_jk) y^k`, `sigma_jk` the
//! Taylor coefficients of `B_j`. This is exactly the series wherever the series converges (`s > 2`), and
//! since the remainders `e_k - sum_j g_j sigma_jk` decay algebraically it converges at contact too,
//! where it tends to the asymptotic form with its O(1) constant (AX11, ...) as the sum of remainders.

use super::recurrence::{self, Series, ORDER};
use std::sync::OnceLock;

/// The ten scalars `X^A_11, X^A_12, Y^A_11, Y^A_12, Y^B_11, Y^B_12, X^C_11, X^C_12, Y^C_11, Y^C_12`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Scalars {
    pub xa11: f64,
    pub xa12: f64,
    pub ya11: f64,
    pub ya12: f64,
    pub yb11: f64,
    pub yb12: f64,
    pub xc11: f64,
    pub xc12: f64,
    pub yc11: f64,
    pub yc12: f64,
}

impl Scalars {
    pub fn to_array(self) -> [f64; 10] {
        [self.xa11, self.xa12, self.ya11, self.ya12, self.yb11, self.yb12, self.xc11, self.xc12, self.yc11, self.yc12]
    }
    pub fn from_array(a: [f64; 10]) -> Self {
        Scalars {
            xa11: a[0],
            xa12: a[1],
            ya11: a[2],
            ya12: a[3],
            yb11: a[4],
            yb12: a[5],
            xc11: a[6],
            xc12: a[7],
            yc11: a[8],
            yc12: a[9],
        }
    }
}

/// Names of the scalars in [`Scalars::to_array`] order.
pub const NAMES: [&str; 10] = ["XA11", "XA12", "YA11", "YA12", "YB11", "YB12", "XC11", "XC12", "YC11", "YC12"];

/// The lambda-independent coefficient tables of the recurrences. Computing them takes about 1.1 s on 2 cores
/// (O(ORDER^4)); they are committed in `coefficients.bin`, generated from [`Tables::compute`] and checked
/// against it bit for bit by a test, so that a near-field run starts at once.
pub struct Tables {
    xa: Series,
    ya: Series,
    yb: Series,
    xc11: Series,
    xc12: Series,
    yc: Series,
}

/// The committed tables: a header (`MAGIC`, then `ORDER` as a little-endian u64) and the coefficients `c[k][q]`,
/// `k = 0..=ORDER`, `q = 0..=k`, of X^A, Y^A, Y^B, X^C_11, X^C_12 and Y^C as little-endian f64.
const COMMITTED: &[u8] = include_bytes!("coefficients.bin");
const MAGIC: &[u8; 8] = b"dhd-2b\0\x01";

impl Tables {
    /// From the recurrences (docs/physics.md §3).
    pub fn compute() -> Tables {
        // the four recurrences are independent: compute them side by side
        let ((xa, (ya, yb)), ((xc11, xc12), yc)) = rayon::join(
            || rayon::join(|| recurrence::xa(ORDER), || recurrence::ya_yb(ORDER)),
            || rayon::join(|| recurrence::xc(ORDER), || recurrence::yc(ORDER)),
        );
        Tables { xa, ya, yb, xc11, xc12, yc }
    }

    fn series(&self) -> [&Series; 6] {
        [&self.xa, &self.ya, &self.yb, &self.xc11, &self.xc12, &self.yc]
    }

    /// The committed form (see [`COMMITTED`]).
    pub fn encode(&self) -> Vec<u8> {
        let mut out = MAGIC.to_vec();
        out.extend_from_slice(&(ORDER as u64).to_le_bytes());
        for s in self.series() {
            for row in &s.c {
                row.iter().for_each(|c| out.extend_from_slice(&c.to_le_bytes()));
            }
        }
        out
    }

    /// Reads [`encode`](Self::encode)'s form; `None` if the header, the order or the length differ.
    pub fn decode(bytes: &[u8]) -> Option<Tables> {
        let per_series = (ORDER + 1) * (ORDER + 2) / 2;
        if bytes.len() != 16 + 6 * 8 * per_series
            || &bytes[..8] != MAGIC
            || bytes[8..16] != (ORDER as u64).to_le_bytes()
        {
            return None;
        }
        let mut values = bytes[16..].chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")));
        let mut series = |odd_lambda: bool| Series {
            c: (0..=ORDER).map(|k| values.by_ref().take(k + 1).collect()).collect(),
            odd_lambda,
        };
        let (xa, ya, yb, xc11, xc12) = (series(false), series(false), series(false), series(false), series(false));
        Some(Tables { xa, ya, yb, xc11, xc12, yc: series(true) })
    }
}

/// The tables: the committed ones, or (if that file does not match this build's order) from the recurrences.
pub fn tables() -> &'static Tables {
    static T: OnceLock<Tables> = OnceLock::new();
    T.get_or_init(|| Tables::decode(COMMITTED).unwrap_or_else(Tables::compute))
}

/// Near-contact coefficients of (B1, B2, B3) for each scalar, Kim & Karrila scaling (docs/physics.md §3.1).
pub fn singular(lambda: f64) -> [[f64; 3]; 10] {
    let l = lambda;
    let l1 = 1.0 + l;
    let g1 = 2.0 * l * l / l1.powi(3);
    let g2 = l * (1.0 + 7.0 * l + l * l) / (5.0 * l1.powi(3));
    let g3 = (1.0 + 18.0 * l - 29.0 * l * l + 18.0 * l.powi(3) + l.powi(4)) / (42.0 * l1.powi(3));
    let ya2 = 4.0 * l * (2.0 + l + 2.0 * l * l) / (15.0 * l1.powi(3));
    let ya3 = 2.0 * (16.0 - 45.0 * l + 58.0 * l * l - 45.0 * l.powi(3) + 16.0 * l.powi(4)) / (375.0 * l1.powi(3));
    let b2 = -l * (4.0 + l) / (5.0 * l1 * l1);
    let b3 = -(32.0 - 33.0 * l + 83.0 * l * l + 43.0 * l.powi(3)) / (250.0 * l1 * l1);
    let xc3 = l * l / (4.0 * l1);
    let c2 = 2.0 * l / (5.0 * l1);
    let c3 = (8.0 + 6.0 * l + 33.0 * l * l) / (125.0 * l1);
    let c4 = l * l / (10.0 * l1);
    let c5 = l * (43.0 - 24.0 * l + 43.0 * l * l) / (500.0 * l1);
    [
        [g1, g2, g3],
        [-g1, -g2, -g3],
        [0.0, ya2, ya3],
        [0.0, -ya2, -ya3],
        [0.0, b2, b3],
        [0.0, -b2, -b3],
        [0.0, 0.0, -xc3],
        [0.0, 0.0, xc3],
        [0.0, c2, c3],
        [0.0, c4, c5],
    ]
}

/// Parity of the powers of `y` in each scalar's series (0 even, 1 odd).
const PARITY: [usize; 10] = [0, 1, 0, 1, 1, 0, 0, 1, 0, 1];

/// Taylor coefficient `sigma_jk` of basis function `j` (0: B1, 1: B2, 2: B3) of parity `p` at power `k`.
fn sigma(j: usize, p: usize, k: usize) -> f64 {
    let kf = k as f64;
    match (j, p) {
        (0, _) => 1.0,
        (1, 0) => {
            if k == 0 {
                0.0
            } else {
                2.0 / kf
            }
        }
        (1, 1) => 2.0 / kf,
        (2, 0) => match k {
            0 => 0.0,
            2 => 1.0,
            _ => -4.0 / (kf * (kf - 2.0)),
        },
        (2, 1) => {
            if k == 1 {
                4.0
            } else {
                -4.0 / (kf * (kf - 2.0))
            }
        }
        _ => unreachable!(),
    }
}

/// The closed-form basis functions at `y = 2/s`.
fn basis(j: usize, p: usize, y: f64) -> f64 {
    let x = y * y;
    match (j, p) {
        (0, 0) => 1.0 / (1.0 - x),
        (0, 1) => y / (1.0 - x),
        (1, 0) => -(1.0 - x).ln(),
        (1, 1) => ((1.0 + y) / (1.0 - y)).ln(),
        (2, 0) => -(1.0 - x) * (1.0 - x).ln(),
        (2, 1) => (1.0 - x) * ((1.0 + y) / (1.0 - y)).ln() + 2.0 * y,
        _ => unreachable!(),
    }
}

/// Per-lambda series of remainders, ready to be summed at any gap.
pub struct AtRatio {
    pub lambda: f64,
    sing: [[f64; 3]; 10],
    /// Remainder coefficients `r_k` of each scalar (index k, zero for the other parity).
    rem: [Vec<f64>; 10],
}

impl AtRatio {
    pub fn new(lambda: f64) -> Self {
        let t = tables();
        let xa = t.xa.coefficients(lambda);
        let ya = t.ya.coefficients(lambda);
        let yb = t.yb.coefficients(lambda);
        let xc11 = t.xc11.coefficients(lambda);
        let xc12 = t.xc12.coefficients(lambda);
        let yc = t.yc.coefficients(lambda);
        let l2 = lambda * lambda;
        // series coefficients e_k in KK scaling (module docs of `recurrence`)
        let e: [Vec<f64>; 10] = [
            xa.clone(),
            xa.iter().map(|v| -v).collect(),
            ya.clone(),
            ya.iter().map(|v| -v).collect(),
            yb.clone(),
            yb.iter().map(|v| -v).collect(),
            xc11,
            xc12.iter().map(|v| -l2 * v).collect(),
            yc.clone(),
            yc,
        ];
        let sing = singular(lambda);
        let rem =
            std::array::from_fn(|f| {
                let p = PARITY[f];
                (0..=ORDER)
                    .map(|k| {
                        if k % 2 != p {
                            0.0
                        } else {
                            e[f][k] - (0..3).map(|j| sing[f][j] * sigma(j, p, k)).sum::<f64>()
                        }
                    })
                    .collect()
            });
        AtRatio { lambda, sing, rem }
    }

    /// All ten scalars at centre distance `s = 2 r / (a1 + a2) > 2`.
    pub fn at(&self, s: f64) -> Scalars {
        let a = self.singular_sums(s);
        let b = self.remainder_sums(s);
        Scalars::from_array(std::array::from_fn(|f| a[f] + b[f]))
    }

    /// The closed-form singular part of each scalar at `s`.
    pub fn singular_sums(&self, s: f64) -> [f64; 10] {
        let y = 2.0 / s;
        std::array::from_fn(|f| {
            let p = PARITY[f];
            (0..3).filter(|&j| self.sing[f][j] != 0.0).map(|j| self.sing[f][j] * basis(j, p, y)).sum()
        })
    }

    /// The series of remainders of each scalar at `s` (smooth down to contact).
    pub fn remainder_sums(&self, s: f64) -> [f64; 10] {
        let y = 2.0 / s;
        std::array::from_fn(|f| {
            let p = PARITY[f];
            let mut v = 0.0;
            let mut yk = if p == 0 { 1.0 } else { y };
            for k in (p..=ORDER).step_by(2) {
                v += self.rem[f][k] * yk;
                yk *= y * y;
            }
            v
        })
    }

    /// The raw far-field series (no singular part), for checks where it converges.
    pub fn series(&self, s: f64, order: usize) -> Scalars {
        let y = 2.0 / s;
        let mut out = [0.0; 10];
        for f in 0..10 {
            let p = PARITY[f];
            let mut v: f64 = 0.0;
            for k in (p..=order.min(ORDER)).step_by(2) {
                let e = self.rem[f][k] + (0..3).map(|j| self.sing[f][j] * sigma(j, p, k)).sum::<f64>();
                v += e * y.powi(k as i32);
            }
            out[f] = v;
        }
        Scalars::from_array(out)
    }

    /// Remainder coefficients of scalar `f` (for diagnostics).
    pub fn remainders(&self, f: usize) -> &[f64] {
        &self.rem[f]
    }

    /// Size of the last remainder coefficients, a bound on the truncation error at contact.
    pub fn tail(&self) -> [f64; 10] {
        std::array::from_fn(|f| self.rem[f][ORDER - 1].abs().max(self.rem[f][ORDER].abs()) * ORDER as f64 / 2.0)
    }
}

#[cfg(test)]
mod committed {
    use super::*;

    /// The committed coefficients are the recurrences' output, bit for bit. After a change to the
    /// recurrences or to `ORDER`, regenerate them with
    /// `DHD_WRITE_COEFFICIENTS=1 cargo test --release -p dhd-core committed_coefficients`.
    #[test]
    fn committed_coefficients_are_the_recurrences() {
        let computed = Tables::compute().encode();
        if std::env::var_os("DHD_WRITE_COEFFICIENTS").is_some() {
            let path = concat!(env!("CARGO_MANIFEST_DIR"), "/src/hydro/twobody/coefficients.bin");
            std::fs::write(path, &computed).expect("write coefficients.bin");
        }
        assert!(Tables::decode(COMMITTED).is_some(), "coefficients.bin is not for ORDER = {ORDER}; regenerate it");
        assert!(computed == COMMITTED, "coefficients.bin differs from the recurrences; regenerate it");
    }
}
