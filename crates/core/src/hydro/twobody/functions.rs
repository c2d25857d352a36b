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

/// The twelve strain scalars (Jeffrey 1992; Kim & Karrila scaling: `G` by `4 pi mu a_1^2`, `H` by `8 pi mu a_1^3`,
/// `M` by `(20/3) pi mu a_1^3`): `X^G_11, X^G_12, Y^G_11, Y^G_12, Y^H_11, Y^H_12, X^M_11, X^M_12, Y^M_11, Y^M_12,
/// Z^M_11, Z^M_12` (docs/physics.md §3.2).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StrainScalars {
    pub xg11: f64,
    pub xg12: f64,
    pub yg11: f64,
    pub yg12: f64,
    pub yh11: f64,
    pub yh12: f64,
    pub xm11: f64,
    pub xm12: f64,
    pub ym11: f64,
    pub ym12: f64,
    pub zm11: f64,
    pub zm12: f64,
}

impl StrainScalars {
    pub fn to_array(self) -> [f64; 12] {
        [
            self.xg11, self.xg12, self.yg11, self.yg12, self.yh11, self.yh12, self.xm11, self.xm12, self.ym11,
            self.ym12, self.zm11, self.zm12,
        ]
    }
    pub fn from_array(a: [f64; 12]) -> Self {
        StrainScalars {
            xg11: a[0],
            xg12: a[1],
            yg11: a[2],
            yg12: a[3],
            yh11: a[4],
            yh12: a[5],
            xm11: a[6],
            xm12: a[7],
            ym11: a[8],
            ym12: a[9],
            zm11: a[10],
            zm12: a[11],
        }
    }
}

/// Names of the strain scalars in [`StrainScalars::to_array`] order.
pub const STRAIN_NAMES: [&str; 12] =
    ["XG11", "XG12", "YG11", "YG12", "YH11", "YH12", "XM11", "XM12", "YM11", "YM12", "ZM11", "ZM12"];

/// All 22 scalars: the ten of [`Scalars`], then the twelve of [`StrainScalars`].
const COUNT: usize = 22;

/// The lambda-independent coefficient tables of the recurrences, in the order of [`SERIES`]. Computing them
/// takes a few seconds on 2 cores (O(ORDER^4)); they are committed in `coefficients.bin`, generated from
/// [`Tables::compute`] and checked against it bit for bit by a test, so that a near-field run starts at once.
pub struct Tables {
    series: Vec<Series>,
}

/// The series of the tables, with whether each carries the factor `lambda^(k mod 2)`.
const SERIES: [(&str, bool); 12] = [
    ("XA", false),
    ("YA", false),
    ("YB", false),
    ("XC11", false),
    ("XC12", false),
    ("YC", true),
    ("XG", false),
    ("YG", false),
    ("YH", true),
    ("XM", true),
    ("YM", true),
    ("ZM", true),
];

/// The committed tables: a header (`MAGIC`, then `ORDER` as a little-endian u64) and the coefficients `c[k][q]`,
/// `k = 0..=ORDER`, `q = 0..=k`, of every series of [`SERIES`] in turn, as little-endian f64.
const COMMITTED: &[u8] = include_bytes!("coefficients.bin");
const MAGIC: &[u8; 8] = b"dhd-2b\0\x02";

impl Tables {
    /// From the recurrences (docs/physics.md §3).
    pub fn compute() -> Tables {
        // the recurrences are independent: compute them side by side
        let (((xa, xg), (ya, yb, yg)), (((xc11, xc12), (yc, yh)), (xm, (ym, zm)))) = rayon::join(
            || rayon::join(|| recurrence::xa_xg(ORDER), || recurrence::ya_yb_yg(ORDER)),
            || {
                rayon::join(
                    || rayon::join(|| recurrence::xc(ORDER), || recurrence::yc_yh(ORDER)),
                    || {
                        rayon::join(
                            || recurrence::xm(ORDER),
                            || rayon::join(|| recurrence::ym(ORDER), || recurrence::zm(ORDER)),
                        )
                    },
                )
            },
        );
        Tables { series: vec![xa, ya, yb, xc11, xc12, yc, xg, yg, yh, xm, ym, zm] }
    }

    fn get(&self, name: &str) -> &Series {
        &self.series[SERIES.iter().position(|(n, _)| *n == name).expect("a series of SERIES")]
    }

    /// The committed form (see [`COMMITTED`]).
    pub fn encode(&self) -> Vec<u8> {
        let mut out = MAGIC.to_vec();
        out.extend_from_slice(&(ORDER as u64).to_le_bytes());
        for s in &self.series {
            for row in &s.c {
                row.iter().for_each(|c| out.extend_from_slice(&c.to_le_bytes()));
            }
        }
        out
    }

    /// Reads [`encode`](Self::encode)'s form; `None` if the header, the order or the length differ.
    pub fn decode(bytes: &[u8]) -> Option<Tables> {
        let per_series = (ORDER + 1) * (ORDER + 2) / 2;
        if bytes.len() != 16 + SERIES.len() * 8 * per_series
            || &bytes[..8] != MAGIC
            || bytes[8..16] != (ORDER as u64).to_le_bytes()
        {
            return None;
        }
        let mut values = bytes[16..].chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")));
        let series = SERIES
            .iter()
            .map(|&(_, odd_lambda)| Series {
                c: (0..=ORDER).map(|k| values.by_ref().take(k + 1).collect()).collect(),
                odd_lambda,
            })
            .collect();
        Some(Tables { series })
    }
}

/// The tables: the committed ones, or (if that file does not match this build's order) from the recurrences.
pub fn tables() -> &'static Tables {
    static T: OnceLock<Tables> = OnceLock::new();
    T.get_or_init(|| Tables::decode(COMMITTED).unwrap_or_else(Tables::compute))
}

/// Near-contact coefficients of (B1, B2, B3) for each of the 22 scalars, Kim & Karrila scaling (docs/physics.md
/// §3.1; the strain scalars' from Jeffrey 1992 as corrected by Townsend 2023, §3.2).
pub fn singular(lambda: f64) -> [[f64; 3]; COUNT] {
    let l = lambda;
    let l1 = 1.0 + l;
    let (c2, c3) = (l1 * l1, l1.powi(3));
    let g1 = 2.0 * l * l / c3;
    let g2 = l * (1.0 + 7.0 * l + l * l) / (5.0 * c3);
    let g3 = (1.0 + 18.0 * l - 29.0 * l * l + 18.0 * l.powi(3) + l.powi(4)) / (42.0 * c3);
    let ya2 = 4.0 * l * (2.0 + l + 2.0 * l * l) / (15.0 * c3);
    let ya3 = 2.0 * (16.0 - 45.0 * l + 58.0 * l * l - 45.0 * l.powi(3) + 16.0 * l.powi(4)) / (375.0 * c3);
    let b2 = -l * (4.0 + l) / (5.0 * c2);
    let b3 = -(32.0 - 33.0 * l + 83.0 * l * l + 43.0 * l.powi(3)) / (250.0 * c2);
    let xc3 = l * l / (4.0 * l1);
    let yc2 = 2.0 * l / (5.0 * l1);
    let yc3 = (8.0 + 6.0 * l + 33.0 * l * l) / (125.0 * l1);
    let yc4 = l * l / (10.0 * l1);
    let yc5 = l * (43.0 - 24.0 * l + 43.0 * l * l) / (500.0 * l1);
    let xg1 = 3.0 * l * l / c3;
    let xg2 = 3.0 * (l + 12.0 * l * l - 4.0 * l.powi(3)) / (10.0 * c3);
    let xg3 = (5.0 + 181.0 * l - 453.0 * l * l + 566.0 * l.powi(3) - 65.0 * l.powi(4)) / (140.0 * c3);
    let yg2 = (4.0 * l - l * l + 7.0 * l.powi(3)) / (10.0 * c3);
    let yg3 = (32.0 - 179.0 * l + 532.0 * l * l - 356.0 * l.powi(3) + 221.0 * l.powi(4)) / (500.0 * c3);
    let yh2 = (2.0 * l - l * l) / (10.0 * c2);
    let yh3 = (16.0 - 61.0 * l + 180.0 * l * l + 2.0 * l.powi(3)) / (500.0 * c2);
    let yh5 = (l * l + 7.0 * l.powi(3)) / (20.0 * c2);
    let yh6 = (43.0 * l + 147.0 * l * l - 185.0 * l.powi(3) + 221.0 * l.powi(4)) / (1000.0 * c2);
    let xm1 = 6.0 * l * l / (5.0 * c3);
    let xm2 = 3.0 * (l + 17.0 * l * l - 9.0 * l.powi(3)) / (25.0 * c3);
    let xm3 = (5.0 + 272.0 * l - 831.0 * l * l + 1322.0 * l.powi(3) - 415.0 * l.powi(4)) / (350.0 * c3);
    let xm4 = 6.0 * l.powi(3) / (5.0 * c3);
    let xm5 = 3.0 * (-4.0 * l * l + 17.0 * l.powi(3) - 4.0 * l.powi(4)) / (25.0 * c3);
    let xm6 = (-65.0 * l + 832.0 * l * l - 1041.0 * l.powi(3) + 832.0 * l.powi(4) - 65.0 * l.powi(5)) / (350.0 * c3);
    let ym2 = 6.0 * (l - l * l + 4.0 * l.powi(3)) / (25.0 * c3);
    let ym3 = (24.0 - 201.0 * l + 882.0 * l * l - 1182.0 * l.powi(3) + 591.0 * l.powi(4)) / (625.0 * c3);
    let ym5 = 3.0 * (7.0 * l * l - 10.0 * l.powi(3) + 7.0 * l.powi(4)) / (50.0 * c3);
    let ym6 = 3.0 * l * (221.0 - 728.0 * l + 1902.0 * l * l - 728.0 * l.powi(3) + 221.0 * l.powi(4)) / (2500.0 * c3);
    let zm3 = -3.0 * (l * l + l.powi(4)) / (10.0 * c3);
    [
        [g1, g2, g3],
        [-g1, -g2, -g3],
        [0.0, ya2, ya3],
        [0.0, -ya2, -ya3],
        [0.0, b2, b3],
        [0.0, -b2, -b3],
        [0.0, 0.0, -xc3],
        [0.0, 0.0, xc3],
        [0.0, yc2, yc3],
        [0.0, yc4, yc5],
        [xg1, xg2, xg3],
        [-xg1, -xg2, -xg3],
        [0.0, yg2, yg3],
        [0.0, -yg2, -yg3],
        [0.0, yh2, yh3],
        [0.0, yh5, yh6],
        [xm1, xm2, xm3],
        [xm4, xm5, xm6],
        [0.0, ym2, ym3],
        [0.0, ym5, ym6],
        [0.0, 0.0, zm3],
        [0.0, 0.0, -zm3],
    ]
}

/// Parity of the powers of `y` in each scalar's series (0 even, 1 odd).
const PARITY: [usize; COUNT] = [0, 1, 0, 1, 1, 0, 0, 1, 0, 1, 1, 0, 1, 0, 0, 1, 0, 1, 0, 1, 0, 1];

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
    sing: [[f64; 3]; COUNT],
    /// Remainder coefficients `r_k` of each scalar (index k, zero for the other parity).
    rem: [Vec<f64>; COUNT],
}

/// The ten force-torque scalars are the first of the 22, the twelve strain scalars the rest.
pub const FORCE: std::ops::Range<usize> = 0..10;
pub const STRAIN: std::ops::Range<usize> = 10..COUNT;

impl AtRatio {
    pub fn new(lambda: f64) -> Self {
        let t = tables();
        let c = |name: &str| t.get(name).coefficients(lambda);
        let neg = |v: &[f64]| v.iter().map(|x| -x).collect::<Vec<f64>>();
        let (xa, ya, yb, yc) = (c("XA"), c("YA"), c("YB"), c("YC"));
        let (xg, yg, yh, xm, ym, zm) = (c("XG"), c("YG"), c("YH"), c("XM"), c("YM"), c("ZM"));
        let l2 = lambda * lambda;
        // series coefficients e_k in KK scaling (module docs of `recurrence`); each scalar keeps one parity
        let e: [Vec<f64>; COUNT] = [
            xa.clone(),
            neg(&xa),
            ya.clone(),
            neg(&ya),
            yb.clone(),
            neg(&yb),
            c("XC11"),
            c("XC12").iter().map(|v| -l2 * v).collect(),
            yc.clone(),
            yc,
            xg.clone(),
            neg(&xg),
            yg.clone(),
            neg(&yg),
            yh.clone(),
            yh,
            xm.clone(),
            xm,
            ym.clone(),
            ym,
            zm.clone(),
            neg(&zm),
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

    /// The ten force-torque scalars at centre distance `s = 2 r / (a1 + a2) > 2`.
    pub fn at(&self, s: f64) -> Scalars {
        Scalars::from_array(self.sums(s, FORCE.start))
    }

    /// The twelve strain scalars at `s`.
    pub fn strain_at(&self, s: f64) -> StrainScalars {
        StrainScalars::from_array(self.sums(s, STRAIN.start))
    }

    fn sums<const N: usize>(&self, s: f64, first: usize) -> [f64; N] {
        let a: [f64; N] = self.singular_sums(s, first);
        let b: [f64; N] = self.remainder_sums(s, first);
        std::array::from_fn(|f| a[f] + b[f])
    }

    /// The closed-form singular part of scalars `first..first + N` at `s`.
    pub fn singular_sums<const N: usize>(&self, s: f64, first: usize) -> [f64; N] {
        let y = 2.0 / s;
        std::array::from_fn(|f| {
            let (f, p) = (first + f, PARITY[first + f]);
            (0..3).filter(|&j| self.sing[f][j] != 0.0).map(|j| self.sing[f][j] * basis(j, p, y)).sum()
        })
    }

    /// The series of remainders of scalars `first..first + N` at `s` (smooth down to contact).
    pub fn remainder_sums<const N: usize>(&self, s: f64, first: usize) -> [f64; N] {
        let y = 2.0 / s;
        std::array::from_fn(|f| {
            let (f, p) = (first + f, PARITY[first + f]);
            let mut v = 0.0;
            let mut yk = if p == 0 { 1.0 } else { y };
            for k in (p..=ORDER).step_by(2) {
                v += self.rem[f][k] * yk;
                yk *= y * y;
            }
            v
        })
    }

    /// The raw far-field series (no singular part) of all 22 scalars, for checks where it converges.
    pub fn series(&self, s: f64, order: usize) -> [f64; COUNT] {
        let y = 2.0 / s;
        std::array::from_fn(|f| {
            let p = PARITY[f];
            (p..=order.min(ORDER))
                .step_by(2)
                .map(|k| {
                    let e = self.rem[f][k] + (0..3).map(|j| self.sing[f][j] * sigma(j, p, k)).sum::<f64>();
                    e * y.powi(k as i32)
                })
                .sum()
        })
    }

    /// Remainder coefficients of scalar `f` (for diagnostics).
    pub fn remainders(&self, f: usize) -> &[f64] {
        &self.rem[f]
    }

    /// Size of the last remainder coefficients, a bound on the truncation error at contact.
    pub fn tail(&self) -> [f64; COUNT] {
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

#[cfg(test)]
mod contact {
    use super::*;

    /// The O(1) contact constants of the twelve strain scalars against Townsend's (2023) sums of the same
    /// series (Python Stokesian Dynamics, `functions_nearfield.py`, truncated at 100-200 terms), in Kim &
    /// Karrila scaling: `value - (g1/xi + g2 ln(1/xi) + g3 xi ln(1/xi))` at `xi = 1e-6`. A wrong singular
    /// coefficient would make this diverge; a wrong series would move it by far more than the truncations.
    #[test]
    fn strain_contact_constants_match_townsend() {
        let townsend: [(f64, [f64; 12]); 2] = [
            (
                1.0,
                [
                    -0.4692107, 0.1955081, -0.1411574, 0.1025006, -0.0740116, -0.0292903, 0.7168001, -0.1454242,
                    0.8846712, -0.2075813, 1.025097, -0.0723107,
                ],
            ),
            (
                2.0,
                [
                    -0.7803479, 0.2285935, -0.3293134, 0.1242197, -0.0568715, -0.085501, 0.7703874, -0.1323189,
                    0.5969622, -0.1591467, 1.0638109, -0.0577448,
                ],
            ),
        ];
        for (lambda, want) in townsend {
            let at = AtRatio::new(lambda);
            let xi: f64 = 1e-6;
            let value = at.strain_at(2.0 + xi).to_array();
            let sing = singular(lambda);
            let l1 = 1.0 + lambda;
            // Townsend's 12-constants are in Jeffrey's scaling: (1 + lambda)^2/4 for G, ^3/8 for H and M
            let scale = [
                1.0,
                l1 * l1 / 4.0,
                1.0,
                l1 * l1 / 4.0,
                1.0,
                l1.powi(3) / 8.0,
                1.0,
                l1.powi(3) / 8.0,
                1.0,
                l1.powi(3) / 8.0,
                1.0,
                l1.powi(3) / 8.0,
            ];
            for f in 0..12 {
                let g = sing[10 + f];
                let constant = value[f] - (g[0] / xi + g[1] * (1.0 / xi).ln() + g[2] * xi * (1.0 / xi).ln());
                let w = want[f] * scale[f];
                // both sums are truncated: ours within its tail estimate, Townsend's (100 terms for most) within
                // about 5e-4 (his X^M sums, the slowest, against ours); measured differences 1e-5 .. 9e-4
                let tolerance = (3.0 * at.tail()[10 + f]).max(5e-4);
                assert!(
                    (constant - w).abs() < tolerance,
                    "lambda {lambda} {}: {constant:.7} against {w:.7}",
                    STRAIN_NAMES[f]
                );
            }
        }
    }
}
