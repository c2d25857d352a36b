//! Tabulated resistance scalars for one size ratio: the singular closed forms are evaluated exactly and
//! only the smooth series remainder is interpolated, on a uniform grid in `u = ln xi` (where it is smooth
//! down to contact), with 4-point Lagrange (cubic) interpolation. A lookup of the ten force-torque scalars
//! costs about 0.1-0.2 us (the twelve strain scalars are a lookup of their own); the interpolation error is
//! below 1e-7 of the value (2e-7 for the strain scalars; tested against direct sums), far below the 5e-5
//! truncation error of the series near contact.

use super::functions::{AtRatio, Scalars, StrainScalars, FORCE, STRAIN};

/// Smallest tabulated gap `xi = 2 h / (a1 + a2)`: below it the roughness regularisation applies.
pub const XI_MIN: f64 = 1e-7;
/// Largest tabulated gap (centre distance `s = 2 + XI_MAX`).
pub const XI_MAX: f64 = 10.0;
const NODES: usize = 1200;

/// Lagrange weights of the cubic through nodes `i-1, i, i+1, i+2` at `i + t`.
pub fn cubic_weights(t: f64) -> [f64; 4] {
    [
        -t * (t - 1.0) * (t - 2.0) / 6.0,
        (t + 1.0) * (t - 1.0) * (t - 2.0) / 2.0,
        -(t + 1.0) * t * (t - 2.0) / 2.0,
        (t + 1.0) * t * (t - 1.0) / 6.0,
    ]
}

pub struct PairTable {
    exact: AtRatio,
    u0: f64,
    h: f64,
    /// remainder of each of the 22 scalars at each node
    rem: Vec<[f64; 22]>,
}

impl PairTable {
    pub fn new(lambda: f64) -> Self {
        let exact = AtRatio::new(lambda);
        let (u0, u1) = (XI_MIN.ln(), XI_MAX.ln());
        let h = (u1 - u0) / (NODES - 1) as f64;
        // two extra nodes on each side keep the stencil inside the table
        let rem = (0..NODES + 4)
            .map(|k| {
                let xi = (u0 + (k as f64 - 2.0) * h).exp();
                exact.remainder_sums(2.0 + xi, 0)
            })
            .collect();
        PairTable { exact, u0, h, rem }
    }

    pub fn lambda(&self) -> f64 {
        self.exact.lambda
    }

    /// The ten force-torque scalars at gap `xi` summed directly, without the table: for values far smaller than
    /// the interpolation error of the singular parts and remainders (at size ratios of 1e3 and more).
    pub fn direct(&self, xi: f64) -> Scalars {
        self.exact.at(2.0 + xi)
    }

    /// The ten force-torque scalars at gap `xi` (clamped to the table's range).
    pub fn at(&self, xi: f64) -> Scalars {
        Scalars::from_array(self.interpolate(xi, FORCE.start))
    }

    /// The twelve strain scalars at gap `xi` (clamped to the table's range).
    pub fn strain_at(&self, xi: f64) -> StrainScalars {
        StrainScalars::from_array(self.interpolate(xi, STRAIN.start))
    }

    fn interpolate<const N: usize>(&self, xi: f64, first: usize) -> [f64; N] {
        let xi = xi.clamp(XI_MIN, XI_MAX);
        let x = (xi.ln() - self.u0) / self.h + 2.0;
        let i = (x.floor() as usize).clamp(1, NODES + 1);
        let t = x - i as f64;
        let w = cubic_weights(t);
        let mut r = [0.0; N];
        for (k, wk) in w.iter().enumerate() {
            let row = &self.rem[i - 1 + k];
            for f in 0..N {
                r[f] += wk * row[first + f];
            }
        }
        let sing: [f64; N] = self.exact.singular_sums(2.0 + xi, first);
        std::array::from_fn(|f| sing[f] + r[f])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_matches_direct_sums() {
        for lambda in [1.0, 0.3, 4.0] {
            let t = PairTable::new(lambda);
            // (worst error, scalar, gap) of the force-torque and of the strain scalars
            let mut worst = [(0.0f64, 0, 0.0); 2];
            for k in 0..200 {
                let xi = (XI_MIN.ln() + (XI_MAX / XI_MIN).ln() * (k as f64 + 0.37) / 200.0).exp();
                let a: Vec<f64> = t.at(xi).to_array().into_iter().chain(t.strain_at(xi).to_array()).collect();
                let b: Vec<f64> =
                    t.exact.at(2.0 + xi).to_array().into_iter().chain(t.exact.strain_at(2.0 + xi).to_array()).collect();
                for f in 0..22 {
                    // relative, with the O(1) scale of the self terms as floor for the small coupling scalars
                    let e = (a[f] - b[f]).abs() / b[f].abs().max(1e-2);
                    let w = &mut worst[(f >= 10) as usize];
                    if e > w.0 {
                        *w = (e, f, xi);
                    }
                }
            }
            for (w, bound) in worst.iter().zip([1e-7, 2e-7]) {
                assert!(w.0 < bound, "lambda {lambda}: interpolation error {:e} (scalar {}, xi {:e})", w.0, w.1, w.2);
            }
        }
    }
}
