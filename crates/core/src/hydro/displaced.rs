//! Hydrodynamics at a displaced copy of the configuration: what a midpoint step and a random finite
//! difference evaluate besides the current one (docs/physics.md §5.5, §12).

use super::{Hydrodynamics, NotPositiveDefinite};
use crate::system::System;

/// A second set of hydrodynamic buffers, and the copy of the system they are updated at.
pub struct Displaced {
    pub hydro: Box<Hydrodynamics>,
    /// The displaced copy (positions only differ from the system it was made from).
    pub system: System,
    /// The displacement spread to the spheres (6N; fixed spheres only), or scaled (rigid bodies).
    sphere: Vec<f64>,
}

impl Displaced {
    /// Buffers like `hydro`'s (with the factor of `R` if `factor_r`), for configurations of `system`.
    pub fn new(system: &System, hydro: &Hydrodynamics, factor_r: bool) -> Self {
        Displaced { hydro: Box::new(hydro.fresh(system, factor_r)), system: system.clone(), sphere: Vec::new() }
    }

    /// Updates the hydrodynamics at positions `x + scale K d` (translational parts of the generalised
    /// vector `d` spread to the spheres; `R` does not depend on orientations). Rigid bodies are moved and
    /// turned as bodies, so that `K` is the displaced configuration's too.
    pub fn update_at(
        &mut self,
        system: &System,
        d: &[f64],
        scale: f64,
    ) -> Result<&mut Hydrodynamics, NotPositiveDefinite> {
        if system.kinematics.has_bodies() {
            self.sphere.clear();
            self.sphere.extend(d.iter().map(|v| v * scale));
            self.system.kinematics = system.kinematics.clone();
            self.system.state.positions.clone_from(&system.state.positions);
            self.system.state.orientations.clone_from(&system.state.orientations);
            std::sync::Arc::make_mut(&mut self.system.kinematics).displace(&mut self.system.state, &self.sphere);
            self.hydro.update(&self.system)?;
            return Ok(&mut self.hydro);
        }
        let d = if system.kinematics.is_identity() {
            d
        } else {
            self.sphere.resize(6 * system.len(), 0.0);
            system.kinematics.spread(d, &mut self.sphere);
            &self.sphere
        };
        let (x, y) = (&system.state.positions, &mut self.system.state.positions);
        for i in 0..x.len() {
            for c in 0..3 {
                y[i][c] = x[i][c] + scale * d[6 * i + c];
            }
        }
        self.hydro.update(&self.system)?;
        Ok(&mut self.hydro)
    }
}
