//! The exact resistance of a sphere near a plane no-slip wall (docs/physics.md §10.2), computed here from the
//! bispherical-coordinate solutions of Stokes flow, not from fitted formulas:
//! - translation normal to the wall: Brenner (1961), a series;
//! - rotation about the normal: Jeffery (1915), a series;
//! - translation parallel to the wall (O'Neill 1964) and rotation about a parallel axis (Dean & O'Neill 1963):
//!   the tridiagonal systems of those papers, truncated at `N` terms and solved, with the force and torque
//!   of Goldman, Cox & Brenner (1967a). Both give the translation-rotation coupling; the two values are the
//!   same by the reciprocal theorem, which the tests check.
//!
//! `cosh(alpha) = h / a`, `h` the centre's height above the wall, `a` the radius, `xi = (h - a) / a` the gap.
//! The sums converge like `exp(-2 n alpha)`; the truncation (`terms`) keeps them to round-off (about 1e-13
//! relative, tested by doubling it). Near contact `alpha ~ sqrt(2 xi)`, so the cost grows like `xi^-1/2`:
//! [`WallTable`] tabulates the functions once.

use std::f64::consts::SQRT_2;

/// The dimensionless resistance of a sphere at gap `xi` above a wall with normal `n`:
/// `F = -6 pi mu a [xa (n.U) n + ya (U - (n.U) n)] - 6 pi mu a^2 yb (W x n)`,
/// `T = -8 pi mu a^3 [xc (n.W) n + yc (W - (n.W) n)] - 6 pi mu a^2 yb (n x U)`.
/// All tend to 1 (`yb` to 0) far from the wall; `xa ~ 1/xi`, `ya`, `yc` and `yb ~ ln(1/xi)` at contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallScalars {
    pub xa: f64,
    pub ya: f64,
    pub yb: f64,
    pub xc: f64,
    pub yc: f64,
}

impl WallScalars {
    pub fn to_array(self) -> [f64; 5] {
        [self.xa, self.ya, self.yb, self.xc, self.yc]
    }
    pub fn from_array(v: [f64; 5]) -> Self {
        WallScalars { xa: v[0], ya: v[1], yb: v[2], xc: v[3], yc: v[4] }
    }
}

/// The five scalars at gap `xi`, each from its series or system (the coupling `yb` from the translation
/// problem's torque).
pub fn exact(xi: f64) -> WallScalars {
    let alpha = (1.0 + xi).acosh();
    let t = parallel_translation(alpha);
    let r = parallel_rotation(alpha);
    WallScalars { xa: normal_translation(alpha), ya: t.force, yb: t.torque, xc: normal_rotation(alpha), yc: r.torque }
}

/// Brenner (1961): `F = -6 pi mu a U xa`,
/// `xa = 4/3 sinh(alpha) sum_n n(n+1)/((2n-1)(2n+3)) [(2 sinh((2n+1) alpha) + (2n+1) sinh(2 alpha)) /
/// (4 sinh^2((n+1/2) alpha) - (2n+1)^2 sinh^2(alpha)) - 1]`. Numerator and denominator are divided by
/// `exp((2n+1) alpha)` (with `e = exp(-(2n+1) alpha)`) so that no term overflows.
pub fn normal_translation(alpha: f64) -> f64 {
    let (sh, sh2) = (alpha.sinh(), (2.0 * alpha).sinh());
    let mut sum = 0.0;
    for n in 1..=terms(alpha) {
        let nf = n as f64;
        let k = 2.0 * nf + 1.0;
        let e = (-k * alpha).exp();
        let bracket = ((1.0 - e * e) + k * sh2 * e) / ((1.0 - e).powi(2) - k * k * sh * sh * e) - 1.0;
        sum += nf * (nf + 1.0) / ((2.0 * nf - 1.0) * (2.0 * nf + 3.0)) * bracket;
    }
    4.0 / 3.0 * sh * sum
}

/// Jeffery (1915): `T = -8 pi mu a^3 W xc`, `xc = sinh^3(alpha) sum_{n>=1} csch^3(n alpha)`.
pub fn normal_rotation(alpha: f64) -> f64 {
    let sh = alpha.sinh();
    let mut sum = 0.0;
    for n in 1..=terms(alpha) {
        let e = (-(n as f64) * alpha).exp();
        sum += (2.0 * e / (1.0 - e * e)).powi(3);
    }
    sh.powi(3) * sum
}

/// Force and torque of one of the two parallel problems, normalised as [`WallScalars`].
#[derive(Clone, Copy, Debug)]
pub struct Parallel {
    pub force: f64,
    pub torque: f64,
}

/// Translation parallel to the wall (O'Neill 1964): `ya` (drag by `6 pi mu a U`) and the coupling `yb`
/// (torque by `6 pi mu a^2 U`).
pub fn parallel_translation(alpha: f64) -> Parallel {
    let s = solve(alpha, Problem::Translation);
    Parallel { force: s.force, torque: s.torque }
}

/// Rotation about an axis parallel to the wall (Dean & O'Neill 1963): the coupling `yb` (force by
/// `6 pi mu a^2 W`) and `yc` (torque by `8 pi mu a^3 W`).
pub fn parallel_rotation(alpha: f64) -> Parallel {
    let s = solve(alpha, Problem::Rotation);
    Parallel { force: s.force, torque: s.torque }
}

/// Terms kept in the series: the `n`-th decays like `exp(-2 n alpha)`, so `40 / alpha` leaves `exp(-80)`.
fn terms(alpha: f64) -> usize {
    ((40.0 / alpha).ceil() as usize).clamp(30, 2_000_000)
}

#[derive(Clone, Copy, PartialEq)]
enum Problem {
    Translation,
    Rotation,
}

/// The system for the coefficients `A_n` (`n = 1..N`) of the parallel problems, the other coefficients
/// `B_n..E_n` from them, and the force and torque (Goldman, Cox & Brenner 1967a, eqs. for `F*` and `T*`),
/// returned with the signs and normalisation of [`WallScalars`].
fn solve(alpha: f64, problem: Problem) -> Parallel {
    let n_max = terms(alpha);
    let (sh, coth) = (alpha.sinh(), 1.0 / alpha.tanh());
    let half = |n: usize| (n as f64 + 0.5) * alpha;
    // k_n for n = 0..=N+1
    let k: Vec<f64> = (0..n_max + 2).map(|n| (n as f64 + 0.5) / half(n).tanh() - coth).collect();
    // L_n of the rotation problem (zero for translation)
    let l = |n: usize| -> f64 {
        if problem == Problem::Translation {
            return 0.0;
        }
        let nf = n as f64;
        -((-(nf - 0.5) * alpha).exp() / (2.0 * nf - 1.0) - (-(nf + 1.5) * alpha).exp() / (2.0 * nf + 3.0)) / SQRT_2
    };
    let (mut sub, mut diag, mut sup, mut rhs) =
        (vec![0.0; n_max], vec![0.0; n_max], vec![0.0; n_max], vec![0.0; n_max]);
    for row in 0..n_max {
        let n = row + 1;
        let nf = n as f64;
        let ca = (2.0 * nf - 1.0) * k[n - 1] - (2.0 * nf - 3.0) * k[n];
        let cb = (2.0 * nf + 5.0) * k[n] - (2.0 * nf + 3.0) * k[n + 1];
        sub[row] = ca * (nf - 1.0) / (2.0 * nf - 1.0);
        diag[row] = -ca * nf / (2.0 * nf + 1.0) - cb * (nf + 1.0) / (2.0 * nf + 1.0);
        sup[row] = cb * (nf + 2.0) / (2.0 * nf + 3.0);
        let csch = |x: f64| 1.0 / x.sinh();
        rhs[row] = match problem {
            Problem::Translation => {
                SQRT_2 * (2.0 / half(n).tanh() - 1.0 / ((nf - 0.5) * alpha).tanh() - 1.0 / half(n + 1).tanh())
            }
            Problem::Rotation => {
                let b = (2.0 * nf + 1.0).powi(2)
                    * (alpha.exp() / (2.0 * nf - 1.0) + (-alpha).exp() / (2.0 * nf + 3.0))
                    * csch(half(n))
                    - (2.0 * nf - 1.0) * csch((nf - 0.5) * alpha)
                    - (2.0 * nf + 3.0) * csch(half(n + 1));
                -SQRT_2 * (-half(n)).exp() / ((2.0 * nf + 1.0) * sh) * b
            }
        };
    }
    let a_coef = tridiagonal(&sub, &diag, &sup, rhs);
    // A_n with A_0 = A_{N+1} = 0
    let a = |n: usize| if n == 0 || n > n_max { 0.0 } else { a_coef[n - 1] };
    let (mut f_sum, mut g_sum) = (0.0, 0.0);
    for n in 0..n_max {
        let nf = n as f64;
        let csch_half = 1.0 / half(n).sinh();
        let am = if n >= 2 { a(n - 1) } else { 0.0 };
        let e_n = match problem {
            Problem::Translation => 2.0 * SQRT_2 * (-half(n)).exp() * csch_half,
            Problem::Rotation => (SQRT_2 * (2.0 * nf + 1.0) * (-half(n)).exp() - l(n) / sh) * csch_half,
        } + k[n] * (nf - 1.0) * nf / (2.0 * nf - 1.0) * am
            - k[n] * (nf + 1.0) * (nf + 2.0) / (2.0 * nf + 3.0) * a(n + 1);
        let c_n = if n == 0 {
            0.0
        } else {
            let t =
                -2.0 * k[n] * ((nf - 1.0) / (2.0 * nf - 1.0) * am - a(n) + (nf + 2.0) / (2.0 * nf + 3.0) * a(n + 1));
            t + if problem == Problem::Rotation { 4.0 * l(n) / sh * csch_half } else { 0.0 }
        };
        let b_n = if n == 0 { 0.0 } else { (nf - 1.0) * am - (2.0 * nf + 1.0) * a(n) + (nf + 2.0) * a(n + 1) };
        let d_n = -0.5 * (nf - 1.0) * nf * am + 0.5 * (nf + 1.0) * (nf + 2.0) * a(n + 1);
        let e = (-(2.0 * nf + 1.0) * alpha).exp();
        let nn = nf * (nf + 1.0);
        f_sum += e_n + nn * c_n;
        g_sum += (2.0 + e) * (nn * (2.0 * a(n) + c_n * coth) - (2.0 * nf + 1.0 - coth) * e_n)
            + (2.0 - e) * (nn * b_n * coth - (2.0 * nf + 1.0 - coth) * d_n);
    }
    match problem {
        // F = -6 pi mu a U ya; T = 8 pi mu a^2 U (g sinh^2 / (12 sqrt 2)) about n x U
        Problem::Translation => {
            Parallel { force: SQRT_2 / 6.0 * sh * f_sum, torque: -4.0 / 3.0 * g_sum * sh * sh / (12.0 * SQRT_2) }
        }
        Problem::Rotation => Parallel {
            force: SQRT_2 / 6.0 * sh * sh * f_sum,
            torque: (1.0 - g_sum * sh.powi(3) / (4.0 * SQRT_2)) / 3.0,
        },
    }
}

/// Solves the tridiagonal system `sub[i] x[i-1] + diag[i] x[i] + sup[i] x[i+1] = rhs[i]` by Gaussian
/// elimination with partial pivoting (LAPACK's `gtsv`; the systems here are not diagonally dominant).
fn tridiagonal(sub: &[f64], diag: &[f64], sup: &[f64], mut rhs: Vec<f64>) -> Vec<f64> {
    let n = diag.len();
    // rows as (d, u1, u2): the diagonal and up to two super-diagonals after row swaps
    let mut d = diag.to_vec();
    let mut u1: Vec<f64> = sup.to_vec();
    let mut u2 = vec![0.0; n];
    let mut l = sub.to_vec();
    for i in 0..n.saturating_sub(1) {
        // row i+1 has (l[i+1], d[i+1], u1[i+1]) in columns (i, i+1, i+2)
        if l[i + 1].abs() > d[i].abs() {
            // swap rows i and i+1
            let (di, u1i, u2i) = (d[i], u1[i], u2[i]);
            d[i] = l[i + 1];
            u1[i] = d[i + 1];
            u2[i] = if i + 1 < n - 1 { u1[i + 1] } else { 0.0 };
            l[i + 1] = di;
            d[i + 1] = u1i;
            u1[i + 1] = u2i;
            rhs.swap(i, i + 1);
        }
        let m = l[i + 1] / d[i];
        d[i + 1] -= m * u1[i];
        if i + 1 < n - 1 {
            u1[i + 1] -= m * u2[i];
        }
        rhs[i + 1] -= m * rhs[i];
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let mut v = rhs[i];
        if i + 1 < n {
            v -= u1[i] * x[i + 1];
        }
        if i + 2 < n {
            v -= u2[i] * x[i + 2];
        }
        x[i] = v / d[i];
    }
    x
}

#[cfg(test)]
mod tests;
