//! Non-hydrodynamic forces and torques `Q_p` (docs/physics.md §1, §7). Each force adds into a 6N vector in the
//! order of `system`; none knows about hydrodynamics or integrators.

pub mod double_layer;
pub mod gaps;
pub mod van_der_waals;

use crate::system::System;

/// A conservative or external force field. `Any`, so that a simulation can hand a force back by its type
/// ([`crate::simulation::Simulation::force`]).
pub trait Force: std::any::Any + Send + Sync {
    fn name(&self) -> &'static str;
    /// Adds this force's contribution to `q` (length 6N, `(F_1, T_1, F_2, T_2, ...)`).
    fn add(&self, system: &System, q: &mut [f64]);
    /// Potential energy of the conservative part at the current configuration, J (zero of energy as
    /// each force documents; dissipative parts such as contact damping have none). Forces are
    /// `-grad energy` plus their dissipative part, which the tests check by finite differences.
    fn energy(&self, system: &System) -> f64;
    /// The largest step that resolves this force over the next `dt` (stiff forces such as contact);
    /// `None` if any step will do. The simulation sub-steps to honour it.
    fn step_limit(&self, _system: &System, _dt: f64) -> Option<f64> {
        None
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
    /// `-sum_i (m_i - rho_f V_i) g . x_i` (zero at the origin).
    fn energy(&self, system: &System) -> f64 {
        let g = system.gravity;
        let w = |(i, p): (usize, &crate::system::Particle)| {
            -(p.mass() - system.fluid.density * p.volume()) * g.dot(&system.state.positions[i])
        };
        system.particles.iter().enumerate().map(w).sum()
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
    /// `-sum_i F_i . x_i` (a constant torque has no potential in the positions; it is left out).
    fn energy(&self, system: &System) -> f64 {
        system.particles.iter().zip(&system.state.positions).map(|(p, x)| -p.force.dot(x)).sum()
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
/// walls, so that the Boltzmann distribution of the separation is known in closed form; in scenes,
/// `[[forces]] kind = "harmonic_trap"`.
#[derive(Clone, Debug, PartialEq)]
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
    fn energy(&self, system: &System) -> f64 {
        system.state.positions.iter().map(|x| 0.5 * self.stiffness * (x - self.centre).norm_squared()).sum()
    }
}

/// Asserts that `f`'s forces are minus the gradient of its energy: central differences with step `h` (m),
/// within `rel` of the largest force component.
#[cfg(test)]
pub(crate) fn assert_minus_gradient(f: &dyn Force, system: &System, h: f64, rel: f64) {
    let mut q = vec![0.0; 6 * system.len()];
    f.add(system, &mut q);
    let scale = q.iter().fold(1e-30f64, |m: f64, v: &f64| m.max(v.abs()));
    let mut s = system.clone();
    for i in 0..system.len() {
        for c in 0..3 {
            let x0 = s.state.positions[i][c];
            s.state.positions[i][c] = x0 + h;
            let up = f.energy(&s);
            s.state.positions[i][c] = x0 - h;
            let down = f.energy(&s);
            s.state.positions[i][c] = x0;
            let grad = (up - down) / (2.0 * h);
            assert!(
                (q[6 * i + c] + grad).abs() < rel * scale,
                "{}: particle {i} axis {c}: force {:e}, -dE/dx {:e}",
                f.name(),
                q[6 * i + c],
                -grad
            );
        }
    }
}

/// Spheres of `radii` and density 1050 at rest at `x` in water at `temperature`.
#[cfg(test)]
pub(crate) fn spheres_at(x: Vec<nalgebra::Vector3<f64>>, radii: &[f64], temperature: f64) -> System {
    let fluid = crate::system::Fluid { viscosity: 1e-3, density: 1000.0, temperature };
    let particles = radii.iter().map(|&a| crate::system::Particle::sphere(a, 1050.0)).collect();
    System::at_rest(fluid, particles, x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{Contact, Material, Wall};
    use crate::system::{Fluid, Particle};
    use nalgebra::Vector3;

    /// Every force is minus the gradient of its energy (at rest, where contact damping and friction
    /// vanish): central differences of `energy` against `add`, relative error of O(h^2).
    #[test]
    fn forces_are_minus_the_gradient_of_their_energy() {
        let fluid = Fluid { viscosity: 1e-3, density: 1000.0, temperature: 0.0 };
        let mut spheres = vec![Particle::sphere(1e-6, 2000.0), Particle::sphere(1.2e-6, 1500.0)];
        spheres[0].force = Vector3::new(1e-13, 0.0, 2e-13);
        // the spheres pressed into each other and into the wall (a scene would refuse such a start)
        let positions = vec![Vector3::new(0.0, 0.0, -0.1e-6), Vector3::new(2.1e-6, 0.3e-6, -0.1e-6)];
        let mut system = System::at_rest(fluid, spheres, positions);
        system.gravity = Vector3::new(0.3, 0.0, -9.81);
        let m =
            Material { young: 1e7, poisson: 0.3, damping: 1e-6, friction: 0.0, tangential_damping: 0.0, sticky: false };
        let plane = crate::geometry::Plane { point: Vector3::new(0.0, 0.0, -1.05e-6), normal: Vector3::z() };
        let wall = Wall { surface: crate::geometry::Surface::Plane(plane), material: m.clone() };
        let contact = Contact::new(vec![Some(m.clone()), Some(m)], vec![wall], 50.0);
        let mut forces = for_system(&system);
        forces.push(Box::new(HarmonicTrap { centre: Vector3::new(1e-7, 0.0, 2e-7), stiffness: 1e-6 }));
        forces.push(Box::new(contact));
        assert!(forces.len() >= 4, "gravity, external, trap and contact");
        for f in &forces {
            assert_minus_gradient(f.as_ref(), &system, 1e-11, 1e-5);
        }
    }
}
