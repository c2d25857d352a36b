//! The Brownian stress of Brownian spheres, `S_B = -kT div (R_SU R_FU^-1)` (Brady, J. Chem. Phys. 98 (1993)
//! 3335; docs/physics.md §12), by a random finite difference (Banchio & Brady, J. Chem. Phys. 118 (2003)
//! 10323): with `S_W(x)` the stresslets of spheres at `x` moving at `M W` in a fluid at rest (so
//! `S_W = -R_SU M W`), `W ~ N(0, I)` over the translations,
//! `S_B ~ (kT / delta) [S_W(x + delta W / 2) - S_W(x - delta W / 2)]`,
//! whose mean is `-kT d_k (R_SU M)_k` to `O(delta^2)`. Its noise is of the size of the stress itself, so a
//! few frames give its mean; the stresslets of the noisy velocities carry the same mean (§12) with a
//! noise `a / (v_th tau)` times larger.

use super::{Displaced, Hydrodynamics, NotPositiveDefinite};
use crate::system::System;

/// One configuration's draws of the random finite difference; its buffers are kept between frames.
pub struct BrownianStress {
    at: Displaced,
    delta: f64,
    mw: Vec<f64>,
    v: Vec<f64>,
    e: Vec<f64>,
    s: Vec<f64>,
}

impl BrownianStress {
    /// Buffers for the configurations of `system` (a second copy of `hydro`'s matrices), with
    /// `delta = 1e-4 a_min`, as the drift's random finite difference (docs/physics.md §5.5).
    pub fn new(system: &System, hydro: &Hydrodynamics) -> Self {
        let n = system.len();
        let amin = system.particles.iter().map(|p| p.radius).fold(f64::INFINITY, f64::min);
        BrownianStress {
            at: Displaced::new(system, hydro, true),
            delta: 1e-4 * amin,
            mw: vec![0.0; system.kinematics.dofs()],
            v: vec![0.0; 6 * n],
            e: vec![0.0; 5 * n],
            s: vec![0.0; 5 * n],
        }
    }

    /// `out` (5N) = one draw of `-kT div (R_SU M)` at the configuration of `system`, from `w`: standard normal
    /// numbers over the degrees of freedom (their rotational parts are set to zero: `R` does not depend on
    /// orientations, so they would only add noise). Two hydrodynamic updates.
    pub fn sample(&mut self, system: &System, w: &mut [f64], out: &mut [f64]) -> Result<(), NotPositiveDefinite> {
        for block in w.chunks_mut(6) {
            block[3..].fill(0.0);
        }
        out.fill(0.0);
        let scale = system.fluid.kt() / self.delta;
        for sign in [1.0, -1.0] {
            self.at.update_at(system, w, 0.5 * sign * self.delta)?;
            let Displaced { hydro, system: displaced, .. } = &mut self.at;
            self.mw.copy_from_slice(w);
            hydro.solve_resistance(&mut self.mw);
            system.kinematics.spread(&self.mw, &mut self.v);
            hydro.stresslets_at(displaced, &self.v, &self.e, &mut self.s);
            out.iter_mut().zip(&self.s).for_each(|(o, s)| *o += sign * scale * s);
        }
        Ok(())
    }
}
