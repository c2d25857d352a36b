//! Twin-multipole coefficients of Jeffrey & Onishi, J. Fluid Mech. 139 (1984) 261, computed from their
//! recurrences (as corrected by Townsend, arXiv:1802.08226, 2023) for any size ratio (docs/physics.md §3).
//!
//! Every far-field series is `X = sum_k e_k y^k` with `y = 2/s`, `s = 2r/(a1 + a2)`, and
//! `e_k(lambda) = sum_q c[k][q] t^q u^(k-q)`, `t = lambda/(1+lambda)`, `u = 1/(1+lambda)` (this form of
//! `f_k(lambda) / (2 (1+lambda))^k` never overflows). The coefficients do not depend on `lambda`: they
//! are computed once, up to order [`ORDER`].

/// Highest power of `2/s` kept. At `s = 2.3` the raw series has converged to 1e-6 by then; closer, the
/// near-contact forms take over (see `functions`).
pub const ORDER: usize = 150;

/// Coefficient table `c[k][q]`, `q = 0..=k`, of one series.
#[derive(Clone, Debug)]
pub struct Series {
    pub c: Vec<Vec<f64>>,
    /// An extra factor `lambda^(k mod 2)` (the Y^C series).
    pub odd_lambda: bool,
}

impl Series {
    /// `e_k(lambda)` for `k = 0..=ORDER`.
    pub fn coefficients(&self, lambda: f64) -> Vec<f64> {
        let t = lambda / (1.0 + lambda);
        let u = 1.0 / (1.0 + lambda);
        self.c
            .iter()
            .enumerate()
            .map(|(k, row)| {
                // Horner in t/u for stability; u^k t^0 ... evaluated by powers
                let mut sum = 0.0;
                let mut tq = 1.0;
                for (q, &cq) in row.iter().enumerate() {
                    if cq != 0.0 {
                        sum += cq * tq * u.powi((k - q) as i32);
                    }
                    tq *= t;
                }
                if self.odd_lambda && k % 2 == 1 {
                    sum *= lambda;
                }
                sum
            })
            .collect()
    }
}

/// A dense 3-index array `a[n][p][q]` with zero outside its range.
struct Cube {
    n: usize,
    data: Vec<f64>,
}

impl Cube {
    fn new(n: usize) -> Self {
        Cube { n, data: vec![0.0; (n + 1) * (n + 1) * (n + 1)] }
    }
    fn get(&self, i: i64, p: i64, q: i64) -> f64 {
        let n = self.n as i64;
        if i < 0 || p < 0 || q < 0 || i > n || p > n || q > n {
            return 0.0;
        }
        self.data[((i * (n + 1) + p) * (n + 1) + q) as usize]
    }
    fn set(&mut self, i: usize, p: usize, q: usize, v: f64) {
        let n = self.n;
        self.data[(i * (n + 1) + p) * (n + 1) + q] = v;
    }
}

/// Binomial coefficients up to `2 * ORDER + 2` as f64 (Pascal's triangle).
struct Binomial(Vec<Vec<f64>>);

impl Binomial {
    fn new(n: usize) -> Self {
        let mut t = vec![vec![0.0; n + 1]; n + 1];
        for i in 0..=n {
            t[i][0] = 1.0;
            for j in 1..=i {
                t[i][j] = t[i - 1][j - 1] + if j < i { t[i - 1][j] } else { 0.0 };
            }
        }
        Binomial(t)
    }
    fn c(&self, n: i64, k: i64) -> f64 {
        if k < 0 || n < 0 || k > n {
            0.0
        } else {
            self.0[n as usize][k as usize]
        }
    }
}

fn table(order: usize, f: impl Fn(usize, usize) -> f64) -> Vec<Vec<f64>> {
    (0..=order).map(|k| (0..=k).map(|q| f(k - q, q)).collect()).collect()
}

/// X^A: squeeze along the line of centres (JO §3; Townsend eqs. 5-9). `e_k = sum P(1, k-q, q) ...`.
pub fn xa(order: usize) -> Series {
    let b = Binomial::new(2 * order + 4);
    let mut p = Cube::new(order);
    let mut v = Cube::new(order);
    p.set(1, 0, 0, 1.0);
    v.set(1, 0, 0, 1.0);
    for m in 1..=order {
        for pp in 0..=m {
            let qq = m - pp;
            let (pi, qi) = (pp as i64, qq as i64);
            for n in 1..=order.min(pp + 1) {
                let nf = n as f64;
                let ni = n as i64;
                let mut sp = 0.0;
                let mut sv = 0.0;
                for s in 1..=qq {
                    let (sf, si) = (s as f64, s as i64);
                    let c = b.c(ni + si, ni);
                    sp += c
                        * (nf * (2.0 * nf + 1.0) * (2.0 * nf * sf - nf - sf + 2.0)
                            / (2.0 * (nf + 1.0) * (2.0 * sf - 1.0) * (nf + sf))
                            * p.get(si, qi - si, pi - ni + 1)
                            - nf * (2.0 * nf - 1.0) / (2.0 * (nf + 1.0)) * p.get(si, qi - si, pi - ni - 1)
                            - nf * (4.0 * nf * nf - 1.0) / (2.0 * (nf + 1.0) * (2.0 * sf + 1.0))
                                * v.get(si, qi - si - 2, pi - ni + 1));
                    sv += c * p.get(si, qi - si, pi - ni - 1);
                }
                p.set(n, pp, qq, sp);
                v.set(n, pp, qq, sp - 2.0 * nf / ((nf + 1.0) * (2.0 * nf + 3.0)) * sv);
            }
        }
    }
    Series { c: table(order, |pp, qq| p.get(1, pp as i64, qq as i64)), odd_lambda: false }
}

/// The coupled P, Q, V recurrences of the transverse problems (JO §4 and §7; Townsend eq. 18),
/// started from `P = V = delta_1n` (translation, Y^A and Y^B) or `Q = delta_1n` (rotation, Y^C).
fn transverse(order: usize, rotation: bool) -> (Cube, Cube) {
    let b = Binomial::new(2 * order + 4);
    let mut p = Cube::new(order);
    let mut q = Cube::new(order);
    let mut v = Cube::new(order);
    if rotation {
        q.set(1, 0, 0, 1.0);
    } else {
        p.set(1, 0, 0, 1.0);
        v.set(1, 0, 0, 1.0);
    }
    for m in 1..=order {
        for pp in 0..=m {
            let qq = m - pp;
            let (pi, qi) = (pp as i64, qq as i64);
            for n in 1..=order.min(pp + 1) {
                let nf = n as f64;
                let ni = n as i64;
                let (mut sp, mut sq, mut sv) = (0.0, 0.0, 0.0);
                for s in 1..=qq {
                    let (sf, si) = (s as f64, s as i64);
                    let c = b.c(ni + si, ni + 1);
                    sp += c
                        * ((2.0 * nf + 1.0) / (2.0 * (nf + 1.0))
                            * (3.0 * (nf + sf) - (nf * sf + 1.0) * (2.0 * nf * sf - sf - nf + 2.0))
                            / (sf * (nf + sf) * (2.0 * sf - 1.0))
                            * p.get(si, qi - si, pi - ni + 1)
                            + nf * (2.0 * nf - 1.0) / (2.0 * (nf + 1.0)) * p.get(si, qi - si, pi - ni - 1)
                            + nf * (4.0 * nf * nf - 1.0) / (2.0 * (nf + 1.0) * (2.0 * sf + 1.0))
                                * v.get(si, qi - si - 2, pi - ni + 1)
                            - 2.0 * (4.0 * nf * nf - 1.0) / (3.0 * (nf + 1.0)) * q.get(si, qi - si - 1, pi - ni + 1));
                    sq += c
                        * (sf / (nf + 1.0) * q.get(si, qi - si - 1, pi - ni)
                            - 3.0 / (2.0 * nf * sf * (nf + 1.0)) * p.get(si, qi - si, pi - ni));
                    sv += c * p.get(si, qi - si, pi - ni - 1);
                }
                p.set(n, pp, qq, sp);
                q.set(n, pp, qq, sq);
                v.set(n, pp, qq, sp + 2.0 * nf / ((nf + 1.0) * (2.0 * nf + 3.0)) * sv);
            }
        }
    }
    (p, q)
}

/// Y^A and Y^B: translation perpendicular to the line of centres (JO §4, §5).
pub fn ya_yb(order: usize) -> (Series, Series) {
    let (p, q) = transverse(order, false);
    (
        Series { c: table(order, |pp, qq| p.get(1, pp as i64, qq as i64)), odd_lambda: false },
        Series { c: table(order, |pp, qq| 2.0 * q.get(1, pp as i64, qq as i64)), odd_lambda: false },
    )
}

/// Y^C: rotation perpendicular to the line of centres (JO §7).
pub fn yc(order: usize) -> Series {
    let (_, q) = transverse(order, true);
    Series { c: table(order, |pp, qq| q.get(1, pp as i64, qq as i64)), odd_lambda: true }
}

/// X^C: rotation about the line of centres (JO §6). The flow is a pure swirl, `v_phi ~ r^-(n+1) P_n^1`,
/// reflected between the spheres: the singular harmonic `n` of sphere 1 seen from sphere 2 is the
/// regular harmonic `s` with coefficient `C(n+s, n+1) a1^(n+1) / r^(n+s+1)`, which a rigid sphere
/// cancels with a singular harmonic of strength `a2^(2s+1)`. With `alpha(n; p, q)` and `beta(s; p, q)`
/// the coefficients of `(a1/r)^p (a2/r)^q` at spheres 1 and 2 when sphere 1 rotates:
/// `beta(s; p, q) = sum_n C(n+s, n+1) alpha(n; p-n-1, q-s)`, `alpha(n; p, q) = sum_s C(n+s, s+1) beta(s; p-n, q-s-1)`.
/// Torques in Kim & Karrila scaling: `X^C_11 = sum alpha(1; p, q) ...`, `X^C_12 = -lambda^2 sum beta(1; p, q) ...`.
/// (Reproduces JO's f_3 = 8 lambda^3, f_6 = 64 lambda^3, f_8 = 768 lambda^5.)
pub fn xc(order: usize) -> (Series, Series) {
    let b = Binomial::new(2 * order + 4);
    let mut alpha = Cube::new(order);
    let mut beta = Cube::new(order);
    alpha.set(1, 0, 0, 1.0);
    for m in 1..=order {
        for pp in 0..=m {
            let qq = m - pp;
            let (pi, qi) = (pp as i64, qq as i64);
            for n in 1..=order {
                let ni = n as i64;
                let mut sb = 0.0;
                let mut sa = 0.0;
                for k in 1..pi.max(qi) {
                    sb += b.c(k + ni, k + 1) * alpha.get(k, pi - k - 1, qi - ni);
                    sa += b.c(ni + k, k + 1) * beta.get(k, pi - ni, qi - k - 1);
                }
                beta.set(n, pp, qq, sb);
                alpha.set(n, pp, qq, sa);
            }
        }
    }
    (
        Series { c: table(order, |pp, qq| alpha.get(1, pp as i64, qq as i64)), odd_lambda: false },
        Series { c: table(order, |pp, qq| beta.get(1, pp as i64, qq as i64)), odd_lambda: false },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f_k(lambda) = (2 (1+lambda))^k e_k(lambda).
    fn f(series: &Series, k: usize, lambda: f64) -> f64 {
        series.coefficients(lambda)[k] * (2.0 * (1.0 + lambda)).powi(k as i32)
    }

    /// Polynomials f_k(lambda) as tabulated by Jeffrey & Onishi (1984), Tables 1 and 3 (also in Ichiki's libstokes).
    #[test]
    fn low_orders_match_jeffrey_onishi() {
        let xa = xa(12);
        let (ya, _) = ya_yb(12);
        let (xc11, _) = xc(12);
        for l in [0.5, 1.0, 2.0] {
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
            assert!(close(f(&xa, 1, l), 3.0 * l));
            assert!(close(f(&xa, 2, l), 9.0 * l));
            assert!(close(f(&xa, 3, l), -4.0 * l + 27.0 * l * l - 4.0 * l.powi(3)));
            assert!(close(f(&xa, 4, l), -24.0 * l + 81.0 * l * l + 36.0 * l.powi(3)));
            assert!(close(
                f(&xa, 6, l),
                16.0 * l + 108.0 * l * l + 281.0 * l.powi(3) + 648.0 * l.powi(4) + 144.0 * l.powi(5)
            ));
            assert!(close(f(&ya, 1, l), 1.5 * l));
            assert!(close(f(&ya, 3, l), 2.0 * l + 3.375 * l * l + 2.0 * l.powi(3)));
            assert!(close(f(&ya, 4, l), 6.0 * l + 5.0625 * l * l + 18.0 * l.powi(3)));
            assert!(close(
                f(&ya, 8, l),
                l * l * (279.0 + l * (532.625 + l * (493.62890625 + l * (-14.625 + l * (648.0 + l * 288.0)))))
            ));
            assert!(close(f(&xc11, 6, l), 64.0 * l.powi(3)));
            assert!(close(f(&xc11, 8, l), 768.0 * l.powi(5)));
            assert!(close(f(&xc11, 12, l), 4096.0 * l.powi(6) + 40960.0 * l.powi(9)));
        }
    }
}
