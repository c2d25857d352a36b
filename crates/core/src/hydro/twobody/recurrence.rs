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

/// The axisymmetric recurrences (JO §3; Townsend eqs. 5-9), started from `P = V = delta_{start, n}`: a sphere
/// translating along the line of centres (`start = 1`) or in axisymmetric straining flow (`start = 2`,
/// Jeffrey 1992). Returns the `P` coefficients.
fn axial(order: usize, start: usize) -> Cube {
    let b = Binomial::new(2 * order + 4);
    let mut p = Cube::new(order);
    let mut v = Cube::new(order);
    p.set(start, 0, 0, 1.0);
    v.set(start, 0, 0, 1.0);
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
    p
}

/// The series `scale * P(n, k-q, q)` of a coefficient cube.
fn series(p: &Cube, n: i64, scale: f64, order: usize, odd_lambda: bool) -> Series {
    Series { c: table(order, |pp, qq| scale * p.get(n, pp as i64, qq as i64)), odd_lambda }
}

/// X^A (squeeze along the line of centres, `P(1)`) and X^G (the stresslet that motion induces, `3/4 P(2)`;
/// Ichiki et al. 2013 eq. 94) from the translation problem.
pub fn xa_xg(order: usize) -> (Series, Series) {
    let p = axial(order, 1);
    (series(&p, 1, 1.0, order, false), series(&p, 2, 0.75, order, false))
}

/// X^M: axisymmetric straining flow (Jeffrey 1992; Ichiki et al. eq. 105): `P(2)` of the problem started at
/// `n = 2`, with the factor `lambda^(k mod 2)`.
pub fn xm(order: usize) -> Series {
    series(&axial(order, 2), 2, 1.0, order, true)
}

/// How a transverse problem starts.
#[derive(Clone, Copy, PartialEq)]
enum Start {
    /// `P = V = delta_1n`: translation across the line of centres (Y^A, Y^B, Y^G).
    Translation,
    /// `Q = delta_1n`: rotation about an axis across it (Y^C, Y^H).
    Rotation,
    /// `P = V = delta_2n`: straining flow of azimuthal order 1 (Y^M; Jeffrey 1992).
    Strain,
}

/// The coupled P, Q, V recurrences of the transverse problems (JO §4 and §7; Townsend eq. 18).
fn transverse(order: usize, start: Start) -> (Cube, Cube) {
    let b = Binomial::new(2 * order + 4);
    let mut p = Cube::new(order);
    let mut q = Cube::new(order);
    let mut v = Cube::new(order);
    match start {
        Start::Rotation => q.set(1, 0, 0, 1.0),
        Start::Translation => {
            p.set(1, 0, 0, 1.0);
            v.set(1, 0, 0, 1.0);
        }
        Start::Strain => {
            p.set(2, 0, 0, 1.0);
            v.set(2, 0, 0, 1.0);
        }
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

/// Y^A, Y^B (`2 Q(1)`) and Y^G (`3/4 P(2)`; Ichiki et al. eq. 115): translation across the line of centres
/// (JO §4, §5).
pub fn ya_yb_yg(order: usize) -> (Series, Series, Series) {
    let (p, q) = transverse(order, Start::Translation);
    (series(&p, 1, 1.0, order, false), series(&q, 1, 2.0, order, false), series(&p, 2, 0.75, order, false))
}

/// Y^C (`Q(1)`) and Y^H (`-3/8 P(2)`; Ichiki et al. eq. 120), both with `lambda^(k mod 2)`: rotation about an
/// axis across the line of centres (JO §7).
pub fn yc_yh(order: usize) -> (Series, Series) {
    let (p, q) = transverse(order, Start::Rotation);
    (series(&q, 1, 1.0, order, true), series(&p, 2, -0.375, order, true))
}

/// Y^M (`P(2)`, with `lambda^(k mod 2)`; Jeffrey 1992, Ichiki et al. eq. 125).
pub fn ym(order: usize) -> Series {
    let (p, _) = transverse(order, Start::Strain);
    series(&p, 2, 1.0, order, true)
}

/// Z^M: straining flow of azimuthal order 2 (Jeffrey 1992 eqs. 73-76, Townsend's corrections), started from
/// `P = V = delta_2n`; `P(2)` with `lambda^(k mod 2)` (Ichiki et al. eq. 131). Harmonics start at `n = 2`.
pub fn zm(order: usize) -> Series {
    let b = Binomial::new(2 * order + 4);
    let mut p = Cube::new(order);
    let mut q = Cube::new(order);
    let mut v = Cube::new(order);
    p.set(2, 0, 0, 1.0);
    v.set(2, 0, 0, 1.0);
    for m in 1..=order {
        for pp in 0..=m {
            let qq = m - pp;
            let (pi, qi) = (pp as i64, qq as i64);
            for n in 2..=order.min(pp + 1) {
                let nf = n as f64;
                let ni = n as i64;
                let (mut sp, mut sq, mut sv) = (0.0, 0.0, 0.0);
                for s in 2..=qq {
                    let (sf, si) = (s as f64, s as i64);
                    let c = b.c(ni + si, ni + 2);
                    sp += c
                        * (-2.0 * (2.0 * nf + 1.0) * (2.0 * nf - 1.0) / (nf + 1.0)
                            * q.get(si, qi - si - 1, pi - ni + 1)
                            + nf * (2.0 * nf + 1.0) * (2.0 * nf - 1.0) / (2.0 * (nf + 1.0) * (2.0 * sf + 1.0))
                                * v.get(si, qi - si - 2, pi - ni + 1)
                            + (2.0 * nf + 1.0) / (nf + 1.0)
                                * (nf * sf * (nf + sf - 2.0 * nf * sf - 2.0)
                                    - 4.0 * (2.0 * nf * sf - 4.0 * sf - 4.0 * nf + 2.0))
                                / (2.0 * sf * (nf + sf) * (2.0 * sf - 1.0))
                                * p.get(si, qi - si, pi - ni + 1)
                            + nf * (2.0 * nf - 1.0) / (2.0 * (nf + 1.0)) * p.get(si, qi - si, pi - ni - 1));
                    sq += c
                        * (sf / (nf + 1.0) * q.get(si, qi - si - 1, pi - ni)
                            - 2.0 / (nf * sf * (nf + 1.0)) * p.get(si, qi - si, pi - ni));
                    sv += c * p.get(si, qi - si, pi - ni - 1);
                }
                p.set(n, pp, qq, sp);
                q.set(n, pp, qq, sq);
                v.set(n, pp, qq, sp + 2.0 * nf / ((nf + 1.0) * (2.0 * nf + 3.0)) * sv);
            }
        }
    }
    series(&p, 2, 1.0, order, true)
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
    (series(&alpha, 1, 1.0, order, false), series(&beta, 1, 1.0, order, false))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f_k(lambda) = (2 (1+lambda))^k e_k(lambda).
    fn f(series: &Series, k: usize, lambda: f64) -> f64 {
        series.coefficients(lambda)[k] * (2.0 * (1.0 + lambda)).powi(k as i32)
    }

    /// The strain problems' polynomials f_k(lambda) as tabulated by Ichiki et al. (2013; in libstokes), with
    /// Jeffrey's (1992) factor lambda^(k mod 2) where it applies.
    #[test]
    fn strain_low_orders_match_the_tables() {
        let (_, xg) = xa_xg(8);
        let (_, _, yg) = ya_yb_yg(8);
        let (_, yh) = yc_yh(8);
        let (xm, ym, zm) = (xm(8), ym(8), zm(8));
        for l in [0.5f64, 1.0, 2.0] {
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
            let p = |k: i32| l.powi(k);
            assert!(close(f(&xg, 2, l), 15.0 * l));
            assert!(close(f(&xg, 3, l), 45.0 * l));
            assert!(close(f(&xg, 4, l), -36.0 * l + 135.0 * p(2) - 60.0 * p(3)));
            assert!(close(f(&xg, 6, l), 216.0 * p(2) + 1215.0 * p(3) + 900.0 * p(4)));
            assert!(close(f(&yg, 4, l), 12.0 * l + 20.0 * p(3)));
            assert!(close(f(&yg, 5, l), 18.0 * l + 90.0 * p(3)));
            assert!(close(f(&yh, 3, l), 10.0 * p(3)));
            assert!(close(f(&yh, 4, l), 0.0));
            assert!(close(f(&xm, 0, l), 1.0));
            assert!(close(f(&xm, 3, l), 40.0 * p(3)));
            assert!(close(f(&xm, 4, l), 60.0 * l));
            assert!(close(f(&xm, 5, l), -192.0 * p(3) + 180.0 * p(4) - 192.0 * p(5)));
            assert!(close(f(&ym, 3, l), -20.0 * p(3)));
            assert!(close(f(&ym, 5, l), 128.0 * p(3) + 128.0 * p(5)));
            assert!(close(f(&zm, 0, l), 1.0));
            assert!(close(f(&zm, 4, l), 0.0));
            assert!(close(f(&zm, 5, l), 32.0 * p(3) + 32.0 * p(5)));
        }
    }

    /// Polynomials f_k(lambda) as tabulated by Jeffrey & Onishi (1984), Tables 1 and 3 (also in Ichiki's libstokes).
    #[test]
    fn low_orders_match_jeffrey_onishi() {
        let (xa, _) = xa_xg(12);
        let (ya, _, _) = ya_yb_yg(12);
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
