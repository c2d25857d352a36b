//! Piecewise polynomials on the real line: the exact algebra of the spherical means that build the
//! overlap-regularised grand mobility ([`super::overlap`], docs/physics.md §2.4).
//!
//! Only what those means need: antiderivatives, shifts of the argument, linear combinations and
//! evaluation. Coefficients are monomial, so arguments should be of order one (callers scale lengths).

/// `polys[k]` (coefficients of `t^0, t^1, ..`) holds on `(breaks[k-1], breaks[k])`; the first and last
/// pieces extend to minus and plus infinity.
#[derive(Clone, Debug, PartialEq)]
pub struct Piecewise {
    breaks: Vec<f64>,
    polys: Vec<Vec<f64>>,
}

/// Breakpoints closer than this are one (the piece between them would be a rounding artefact).
const MERGE: f64 = 1e-12;

impl Piecewise {
    /// A piecewise polynomial from sorted `breaks` and one coefficient vector more than there are breaks.
    pub fn new(breaks: Vec<f64>, polys: Vec<Vec<f64>>) -> Self {
        assert_eq!(polys.len(), breaks.len() + 1, "one polynomial per piece");
        assert!(breaks.windows(2).all(|w| w[0] <= w[1]), "breaks sorted");
        Piecewise { breaks, polys }
    }

    /// Index of the piece holding `t` (at a break, the piece to its right).
    pub fn piece(&self, t: f64) -> usize {
        self.breaks.partition_point(|&b| b <= t)
    }

    /// The interval `(lo, hi)` of piece `k`.
    pub fn interval(&self, k: usize) -> (f64, f64) {
        let lo = if k == 0 { f64::NEG_INFINITY } else { self.breaks[k - 1] };
        let hi = self.breaks.get(k).copied().unwrap_or(f64::INFINITY);
        (lo, hi)
    }

    /// Coefficients of piece `k`.
    pub fn coefficients(&self, k: usize) -> &[f64] {
        &self.polys[k]
    }

    pub fn eval(&self, t: f64) -> f64 {
        horner(&self.polys[self.piece(t)], t)
    }

    /// The continuous antiderivative that vanishes at `t = 0`.
    pub fn antiderivative(&self) -> Self {
        let mut polys: Vec<Vec<f64>> = self
            .polys
            .iter()
            .map(|p| std::iter::once(0.0).chain(p.iter().enumerate().map(|(n, c)| c / (n + 1) as f64)).collect())
            .collect();
        // the piece holding 0 vanishes there already; the others are joined continuously outwards
        let k0 = self.piece(0.0);
        for k in k0 + 1..polys.len() {
            let b = self.breaks[k - 1];
            polys[k][0] += horner(&polys[k - 1], b) - horner(&polys[k], b);
        }
        for k in (0..k0).rev() {
            let b = self.breaks[k];
            polys[k][0] += horner(&polys[k + 1], b) - horner(&polys[k], b);
        }
        Piecewise { breaks: self.breaks.clone(), polys }
    }

    /// `t -> p(t + c)`: every piece Taylor-shifted, every break moved by `-c`.
    pub fn shifted(&self, c: f64) -> Self {
        let polys = self
            .polys
            .iter()
            .map(|p| {
                // q_k = sum_{n >= k} p_n C(n, k) c^(n - k), by repeated synthetic division
                let mut q = p.clone();
                for k in 0..q.len() {
                    for n in (k..q.len() - 1).rev() {
                        q[n] += c * q[n + 1];
                    }
                }
                q
            })
            .collect();
        Piecewise { breaks: self.breaks.iter().map(|b| b - c).collect(), polys }
    }

    /// `sum_k w_k p_k` over the union of the breaks.
    pub fn combine(terms: &[(f64, &Piecewise)]) -> Self {
        let mut breaks: Vec<f64> = terms.iter().flat_map(|(_, p)| p.breaks.iter().copied()).collect();
        breaks.sort_by(f64::total_cmp);
        breaks.dedup_by(|b, a| *b - *a < MERGE);
        let probe = |k: usize| match (k.checked_sub(1).map(|i| breaks[i]), breaks.get(k)) {
            (None, None) => 0.0,
            (None, Some(&hi)) => hi - 1.0,
            (Some(lo), None) => lo + 1.0,
            (Some(lo), Some(&hi)) => 0.5 * (lo + hi),
        };
        let polys = (0..=breaks.len())
            .map(|k| {
                let t = probe(k);
                let mut sum = Vec::new();
                for (w, p) in terms {
                    let c = &p.polys[p.piece(t)];
                    if sum.len() < c.len() {
                        sum.resize(c.len(), 0.0);
                    }
                    for (s, c) in sum.iter_mut().zip(c) {
                        *s += w * c;
                    }
                }
                sum
            })
            .collect();
        Piecewise { breaks, polys }
    }
}

fn horner(p: &[f64], t: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, c| acc * t + c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// `|t|` and its antiderivative `t |t| / 2`, shifted and combined, against direct evaluation.
    #[test]
    fn antiderivatives_shifts_and_sums_are_pointwise_exact() {
        let abs = Piecewise::new(vec![0.0], vec![vec![0.0, -1.0], vec![0.0, 1.0]]);
        let int = abs.antiderivative();
        let sum = Piecewise::combine(&[(2.0, &int.shifted(0.7)), (-1.0, &abs.shifted(-0.3))]);
        for t in [-3.1, -0.71, -0.2, 0.0, 0.25, 0.31, 1.9] {
            assert_relative_eq!(int.eval(t), t * t.abs() / 2.0, epsilon = 1e-15);
            let want = (t + 0.7) * (t + 0.7f64).abs() - (t - 0.3f64).abs();
            assert_relative_eq!(sum.eval(t), want, epsilon = 1e-14);
        }
        // a jump (sign t) integrates to the continuous |t|
        let sign = Piecewise::new(vec![0.0], vec![vec![-1.0], vec![1.0]]).antiderivative();
        assert_relative_eq!(sign.eval(-2.0), 2.0, epsilon = 1e-15);
        assert_relative_eq!(sign.eval(0.5), 0.5, epsilon = 1e-15);
    }
}
