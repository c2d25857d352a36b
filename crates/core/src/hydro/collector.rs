//! A fixed collector sphere in the hydrodynamics (docs/physics.md §10.5): each particle feels the collector as
//! the fixed second sphere of an exact two-sphere problem, a one-body term `R_11(collector) - R_0` added to its
//! block of `R`. The collector is not a degree of freedom and not in the far field, since the collector flow
//! (Happel's or Stokes') already carries its disturbance of the stream.
//!
//! `R_11` of a sphere of radius `a` next to a fixed sphere of radius `a_c`, ratio `lambda = a_c / a`, gap `g`:
//! - `rpy`: the 11 block of the inverse of the pair's RPY mobility (the leading reflection, exact far away);
//! - `rpy+lubrication`, `lambda <= SWITCH_RATIO`: Jeffrey & Onishi's exact functions (§3), as for pairs;
//! - `rpy+lubrication`, `lambda > SWITCH_RATIO`: their series no longer converges near contact at order 150
//!   (at `lambda = 100` `X^C_11` is 12 % off at contact), so there the particle sees the collector as a
//!   curved wall: the exact sphere-plane functions (§10.2) with the singular terms' coefficients of the
//!   two-sphere problem at `lambda` in place of the plane's (`1/delta` by `k^2`, `k = lambda / (1 + lambda)`;
//!   the logarithms' likewise), joined to Jeffrey & Onishi's, which converge at every ratio from
//!   `g = JO_FROM a_c`, by a factor on each scalar's departure from the isolated sphere that goes linearly
//!   in `g / a_c` from 1 at contact to the two-sphere value at `JO_FROM a_c`. Measured against the exact
//!   functions where both exist (tests): its error is `O(1 / lambda)` of Stokes' drag.
//!
//! Beyond a centre distance of `6 (a + a_c)` (gap `xi = 10` in the two-sphere units) the exact and RPY
//! values agree to 2e-4 of Stokes' drag, and the RPY block alone is kept.

use super::corrections::OneBodyCorrection;
use super::lubrication::{rpy_pair_mobility, ScalarCache};
use super::twobody::functions::singular;
use super::twobody::table::XI_MAX;
use super::wall::blake::frame;
use super::wall::near::{exact_resistance, far_resistance};
use super::wall::shear;
use super::wall::sphere_plane::WallScalars;
use crate::flow::Flow;
use crate::geometry::Ball;
use nalgebra::{Matrix6, Vector3};
use std::f64::consts::PI;

/// Size ratio `a_c / a` above which the near field is the curved wall's (a particle smaller than a
/// twentieth of the collector).
pub const SWITCH_RATIO: f64 = 10.0;
/// Gap, in collector radii, from which Jeffrey & Onishi's series converges at any size ratio (checked to
/// `lambda = 1e4`).
pub const JO_FROM: f64 = 0.2;

/// The two-sphere and curved-wall scalars (as arrays) where they are joined.
type Join = ([f64; 5], [f64; 5]);

/// A sphere's scalars with the key they were computed for: its centre and radius.
type Remembered = ([f64; 4], WallScalars);

/// The collector's one-body term (module docs).
pub struct CollectorHydro {
    ball: Ball,
    /// The exact near field (`rpy+lubrication`) or the RPY pair alone (`rpy`).
    exact: bool,
    /// Smallest gap seen, in particle radii (`hydrodynamics.roughness`).
    roughness: f64,
    tables: ScalarCache,
    offsets: std::sync::OnceLock<[f64; 5]>,
    /// Per size ratio (its bits): the two-sphere and curved-wall scalars at the join `JO_FROM`.
    joins: std::sync::RwLock<std::collections::HashMap<u64, Join>>,
    /// Per sphere: the scalars of its last [`OneBodyCorrection::correction`], keyed by its centre and radius,
    /// which [`OneBodyCorrection::flow_force`] of the same update reuses.
    last: std::sync::Mutex<Vec<Option<Remembered>>>,
}

impl CollectorHydro {
    pub fn new(ball: Ball, exact: bool, roughness: f64) -> Self {
        CollectorHydro {
            ball,
            exact,
            roughness,
            tables: ScalarCache::default(),
            offsets: Default::default(),
            joins: Default::default(),
            last: Default::default(),
        }
    }

    /// [`CollectorHydro::scalars`] of sphere `i` (radius `a`, centre `x`, gap `delta`), remembered for the
    /// flow force of the same configuration.
    fn scalars_of(&self, i: usize, a: f64, x: &Vector3<f64>, delta: f64) -> Option<WallScalars> {
        let key = [x.x, x.y, x.z, a];
        let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(Some((k, s))) = last.get(i) {
            if *k == key {
                return Some(*s);
            }
        }
        let s = self.scalars(self.ball.radius / a, delta)?;
        if last.len() <= i {
            last.resize(i + 1, None);
        }
        last[i] = Some((key, s));
        Some(s)
    }

    /// The exact `R_11` scalars (wall convention of [`WallScalars`]) of a sphere at gap `delta` (in its radii)
    /// from a fixed sphere `lambda` times larger; `None` beyond the two-sphere table.
    pub fn scalars(&self, lambda: f64, delta: f64) -> Option<WallScalars> {
        let xi = 2.0 * delta / (1.0 + lambda);
        if xi > XI_MAX {
            return None;
        }
        if lambda <= SWITCH_RATIO || delta >= JO_FROM * lambda {
            return Some(self.two_sphere(lambda, xi));
        }
        Some(self.curved(lambda, delta))
    }

    /// The curved-wall scalars joined to the two-sphere ones at `JO_FROM` (module docs), for `delta` below
    /// `JO_FROM lambda`.
    fn curved(&self, lambda: f64, delta: f64) -> WallScalars {
        let t = delta / lambda;
        let (j, p) = self.join(lambda);
        let w = t / JO_FROM;
        let offsets = self.offsets();
        let mut here = curved_wall(lambda, delta).to_array();
        for (h, o) in here.iter_mut().zip(offsets) {
            *h += o / lambda * (1.0 - w);
        }
        // departures from the isolated sphere (1, and 0 for the coupling yb), scaled to meet the two-sphere
        // values at JO_FROM
        WallScalars::from_array(std::array::from_fn(|k| {
            let base = if k == 2 { 0.0 } else { 1.0 };
            let (dp, dj) = (p[k] - base, j[k] - base);
            // a sphere's departure is a fraction of the plane's; where the curved wall's has the other sign
            // (its logarithms outlast the plane's own departures, x^3 in the rotations), the join is additive
            let f = dj / dp;
            if (0.0..=2.0).contains(&f) {
                base + (here[k] - base) * (1.0 + w * (f - 1.0))
            } else {
                here[k] + w * (j[k] - p[k])
            }
        }))
    }

    /// The two-sphere and curved-wall scalars at the join, computed once per size ratio (the direct sums of
    /// the two-sphere series are the expensive part of a step otherwise).
    fn join(&self, lambda: f64) -> Join {
        let key = lambda.to_bits();
        if let Some(v) = self.joins.read().unwrap_or_else(|e| e.into_inner()).get(&key) {
            return *v;
        }
        let j = self.two_sphere(lambda, 2.0 * JO_FROM * lambda / (1.0 + lambda)).to_array();
        let v = (j, curved_wall(lambda, JO_FROM * lambda).to_array());
        self.joins.write().unwrap_or_else(|e| e.into_inner()).insert(key, v);
        v
    }

    /// `lambda` times the O(1) constants by which the curved wall misses the exact functions at contact,
    /// measured at `SWITCH_RATIO` (at ratios 5 to 15 these products are constant to 10 % but for `X^A`, whose
    /// `1/delta` dominates; module docs).
    fn offsets(&self) -> [f64; 5] {
        *self.offsets.get_or_init(|| {
            let (l, delta) = (SWITCH_RATIO, 1e-4);
            let (j, p) = (self.two_sphere(l, 2.0 * delta / (1.0 + l)).to_array(), curved_wall(l, delta).to_array());
            std::array::from_fn(|k| l * (j[k] - p[k]))
        })
    }

    /// Jeffrey & Onishi's `R_11` scalars at two-sphere gap `xi`, in the wall convention.
    /// Above the switch ratio they are summed directly: the departures far out (1e-11 at ratio 1e4) are
    /// below the table's interpolation error.
    fn two_sphere(&self, lambda: f64, xi: f64) -> WallScalars {
        let t = self.tables.table(lambda);
        Self::wall_convention(&if lambda > SWITCH_RATIO { t.direct(xi) } else { t.at(xi) })
    }

    /// `R_11` scalars of the two-sphere problem in the wall convention.
    fn wall_convention(s: &super::twobody::Scalars) -> WallScalars {
        // Kim & Karrila scale the coupling by 4 pi mu a^2, the wall functions by 6 pi mu a^2
        WallScalars { xa: s.xa11, ya: s.ya11, yb: s.yb11 * 2.0 / 3.0, xc: s.xc11, yc: s.yc11 }
    }
}

/// The sphere-plane scalars at gap `delta` (particle radii) with the singular terms of a sphere `lambda`
/// times larger (module docs); beyond the wall table, the Rotne-Prager-Blake self resistance.
fn curved_wall(lambda: f64, delta: f64) -> WallScalars {
    let mut s = if delta <= super::wall::table::XI_MAX {
        super::wall::table::table().at(delta)
    } else {
        let m = far_resistance(1.0, 1.0 + delta, 1.0 / (6.0 * PI));
        WallScalars { xa: m[(2, 2)], ya: m[(0, 0)], yb: m[(4, 0)], xc: m[(5, 5)] * 0.75, yc: m[(3, 3)] * 0.75 }
    };
    let g = singular(lambda);
    let k = lambda / (1.0 + lambda);
    // ln(1 + 1/delta): the logarithm at contact, decaying far away
    let l = (1.0 + 1.0 / delta).ln();
    s.xa += (k * k - 1.0) / delta + (g[0][1] - 0.2) * l;
    s.ya += (g[2][1] - 8.0 / 15.0) * l;
    s.yb += 2.0 / 3.0 * (g[4][1] + 0.2) * l;
    s.yc += (g[8][1] - 0.4) * l;
    s
}

impl OneBodyCorrection for CollectorHydro {
    fn correction(&self, i: usize, a: f64, x: &Vector3<f64>, mu: f64) -> Option<[[f64; 6]; 6]> {
        let ac = self.ball.radius;
        let n = self.ball.normal(x);
        // a particle in or against the collector is seen at the smallest gap
        let delta = (self.ball.height(x) / a - 1.0).max(self.roughness);
        let r = ac + a * (1.0 + delta);
        if r > 1e3 * (a + ac) {
            return None;
        }
        let mut q6 = Matrix6::zeros();
        let q = frame(&n);
        q6.fixed_view_mut::<3, 3>(0, 0).copy_from(&q);
        q6.fixed_view_mut::<3, 3>(3, 3).copy_from(&q);
        let r11 = match self.exact.then(|| self.scalars_of(i, a, x, delta)).flatten() {
            Some(s) => q6 * exact_resistance(&s, a, mu) * q6.transpose(),
            None => {
                let m = rpy_pair_mobility(a, ac, &(n * r), mu);
                // positive definite for every separation: only a NaN position fails, which the step reports
                let rpy = m.try_inverse()?;
                rpy.fixed_view::<6, 6>(0, 0).into_owned()
            }
        };
        let (t, rot) = (6.0 * PI * mu * a, 8.0 * PI * mu * a.powi(3));
        let d = Matrix6::from_fn(|k, l| {
            r11[(k, l)]
                - if k != l {
                    0.0
                } else if k < 3 {
                    t
                } else {
                    rot
                }
        });
        Some(std::array::from_fn(|k| std::array::from_fn(|l| d[(k, l)])))
    }

    fn couples_flow(&self) -> bool {
        self.exact
    }

    /// The curved wall's held-sphere loads (docs/physics.md §10.5): above the switch ratio the particle sees
    /// the collector's surface as a wall the flow meets with no slip, and feels the plane's `super::wall::shear`
    /// loads beyond what its `R_11` gives, to `O(1/lambda)`. At comparable sizes the flow about the collector is
    /// not a shear on the particle's scale, and nothing is added.
    fn flow_force(&self, i: usize, a: f64, x: &Vector3<f64>, mu: f64, flow: &dyn Flow) -> Option<[f64; 6]> {
        let lambda = self.ball.radius / a;
        if !self.exact || lambda <= SWITCH_RATIO {
            return None;
        }
        let delta = (self.ball.height(x) / a - 1.0).max(self.roughness);
        if delta > super::wall::shear::XI_MAX {
            return None;
        }
        let s = self.scalars_of(i, a, x, delta)?;
        let q = frame(&self.ball.normal(x));
        shear::surface_flow_force(&q, flow, x, delta, a, mu, &exact_resistance(&s, a, mu))
    }
}

#[cfg(test)]
mod tests;
