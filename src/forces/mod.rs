//! Non-hydrodynamic forces and torques `Q_p` (PHYSICS.md §1, §7). Each force adds into a 6N vector in the
//! order of `system`; none knows about hydrodynamics or integrators.

use crate::system::System;

/// A conservative or external force field.
pub trait Force: Send + Sync {
    fn name(&self) -> &'static str;
    /// Adds this force's contribution to `q` (length 6N, `(F_1, T_1, F_2, T_2, ...)`).
    fn add(&self, system: &System, q: &mut [f64]);
    /// The largest step that resolves this force over the next `dt` (stiff forces such as contact);
    /// `None` if any step will do. The simulation sub-steps to honour it.
    fn step_limit(&self, _system: &System, _dt: f64) -> Option<f64> {
        None
    }
}

impl<T: Force> Force for std::sync::Arc<T> {
    fn name(&self) -> &'static str {
        (**self).name()
    }
    fn add(&self, system: &System, q: &mut [f64]) {
        (**self).add(system, q)
    }
    fn step_limit(&self, system: &System, dt: f64) -> Option<f64> {
        (**self).step_limit(system, dt)
    }
}

/// Gravity with buoyancy, `F_i = (m_i - rho_f V_i) g` (§7).
pub struct Gravity;

impl Force for Gravity {
    fn name(&self) -> &'static str {
        "gravity"
    }
    fn add(&self, system: &System, q: &mut [f64]) {
        let g = system.gravity;
        for (i, p) in system.particles.iter().enumerate() {
            let f = g * (p.mass() - system.fluid.density * p.volume());
            for k in 0..3 {
                q[6 * i + k] += f[k];
            }
        }
    }
}

/// Constant external force and torque per particle (`particles.force`, `particles.torque`).
pub struct External;

impl Force for External {
    fn name(&self) -> &'static str {
        "external"
    }
    fn add(&self, system: &System, q: &mut [f64]) {
        for (i, p) in system.particles.iter().enumerate() {
            for k in 0..3 {
                q[6 * i + k] += p.force[k];
                q[6 * i + 3 + k] += p.torque[k];
            }
        }
    }
}

/// The forces a scene needs: gravity only if it is non-zero, external only if any particle has one.
pub fn for_system(system: &System) -> Vec<Box<dyn Force>> {
    let mut f: Vec<Box<dyn Force>> = Vec::new();
    if system.gravity.norm() > 0.0 {
        f.push(Box::new(Gravity));
    }
    if system.particles.iter().any(|p| p.force.norm() > 0.0 || p.torque.norm() > 0.0) {
        f.push(Box::new(External));
    }
    f
}

/// A harmonic trap (an optical tweezer) holding every particle near `centre`: `F_i = -k (x_i - centre)`,
/// potential `k |x_i - centre|^2 / 2`. Used by the equilibrium validation, where it confines a pair without
/// walls, so that the Boltzmann distribution of the separation is known in closed form.
pub struct HarmonicTrap {
    pub centre: nalgebra::Vector3<f64>,
    /// N/m.
    pub stiffness: f64,
}

impl Force for HarmonicTrap {
    fn name(&self) -> &'static str {
        "harmonic trap"
    }
    fn add(&self, system: &System, q: &mut [f64]) {
        for (i, x) in system.state.positions.iter().enumerate() {
            let f = -(x - self.centre) * self.stiffness;
            for k in 0..3 {
                q[6 * i + k] += f[k];
            }
        }
    }
}
