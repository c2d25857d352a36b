//! The simulated system: particles, fluid and their state. State only; no physics here.
//!
//! Ordering of generalised vectors (docs/physics.md §0): per particle `(U_i, W_i)`, so the 6N velocity vector is
//! `u = (U_1, W_1, U_2, W_2, ...)` and components `6 i .. 6 i + 3` are translation, `6 i + 3 .. 6 i + 6`
//! rotation. Every matrix in `hydro` uses the same order.

use crate::flow::Flow;
use crate::kinematics::Kinematics;
use nalgebra::{UnitQuaternion, Vector3};
use std::f64::consts::PI;
use std::sync::Arc;

/// Boltzmann constant, J/K (exact, SI 2019).
pub const K_B: f64 = 1.380649e-23;

/// The suspending fluid (docs/physics.md §0, §7).
#[derive(Clone, Debug, PartialEq)]
pub struct Fluid {
    /// Dynamic viscosity `mu`, Pa s.
    pub viscosity: f64,
    /// Density `rho_f`, kg/m^3 (buoyancy only: fluid inertia is neglected, §1).
    pub density: f64,
    /// Temperature, K. Zero means non-Brownian.
    pub temperature: f64,
}

impl Fluid {
    /// Thermal energy `kT`, J.
    pub fn kt(&self) -> f64 {
        K_B * self.temperature
    }
}

/// Fixed properties of one sphere.
#[derive(Clone, Debug, PartialEq)]
pub struct Particle {
    /// Radius `a`, m.
    pub radius: f64,
    /// Density `rho_p`, kg/m^3.
    pub density: f64,
    /// Constant external force, N.
    pub force: Vector3<f64>,
    /// Constant external torque, N m.
    pub torque: Vector3<f64>,
}

impl Particle {
    /// A sphere of radius `a` (m) and density `rho_p` (kg/m^3) with no external force or torque.
    pub fn sphere(radius: f64, density: f64) -> Particle {
        Particle { radius, density, force: Vector3::zeros(), torque: Vector3::zeros() }
    }
    pub fn volume(&self) -> f64 {
        4.0 / 3.0 * PI * self.radius.powi(3)
    }
    /// Mass `m = 4/3 pi a^3 rho_p`, kg.
    pub fn mass(&self) -> f64 {
        self.volume() * self.density
    }
    /// Moment of inertia of a uniform sphere `J = 2/5 m a^2`, kg m^2.
    pub fn inertia(&self) -> f64 {
        0.4 * self.mass() * self.radius * self.radius
    }
}

/// The dynamic state: positions, orientations, velocities, step and time.
#[derive(Debug, PartialEq)]
pub struct State {
    pub positions: Vec<Vector3<f64>>,
    pub orientations: Vec<UnitQuaternion<f64>>,
    /// Generalised velocity `u`, length 6N, order of the module docs.
    pub velocity: Vec<f64>,
    pub step: u64,
    pub time: f64,
}

impl Clone for State {
    fn clone(&self) -> Self {
        State {
            positions: self.positions.clone(),
            orientations: self.orientations.clone(),
            velocity: self.velocity.clone(),
            step: self.step,
            time: self.time,
        }
    }
    /// Field by field, reusing the buffers: the step loop saves the state every step.
    fn clone_from(&mut self, s: &Self) {
        self.positions.clone_from(&s.positions);
        self.orientations.clone_from(&s.orientations);
        self.velocity.clone_from(&s.velocity);
        self.step = s.step;
        self.time = s.time;
    }
}

impl State {
    pub fn translational(&self, i: usize) -> Vector3<f64> {
        Vector3::from_column_slice(&self.velocity[6 * i..6 * i + 3])
    }
    pub fn angular(&self, i: usize) -> Vector3<f64> {
        Vector3::from_column_slice(&self.velocity[6 * i + 3..6 * i + 6])
    }
}

/// Particles, fluid, gravity and state: everything a force or an integrator may read.
#[derive(Clone, Debug)]
pub struct System {
    pub fluid: Fluid,
    /// Which spheres move, and how: the degrees of freedom the integrators step.
    pub kinematics: Arc<Kinematics>,
    /// The fluid's undisturbed flow `u_inf(x)` (zero: a [`Uniform`](crate::flow::Uniform) of velocity 0).
    pub flow: Arc<dyn Flow>,
    /// Gravitational acceleration, m/s^2.
    pub gravity: Vector3<f64>,
    /// No-slip walls that the hydrodynamics sees (docs/physics.md §10; walls for contact are the
    /// [`Contact`](crate::contact::Contact) force's own).
    pub walls: Vec<crate::geometry::Plane>,
    /// A fixed collector sphere that the hydrodynamics sees (docs/physics.md §10.5; for contact it is a
    /// surface of the [`Contact`](crate::contact::Contact) force, like walls).
    pub collector: Option<crate::geometry::Ball>,
    pub particles: Vec<Particle>,
    pub state: State,
}

impl System {
    /// Free spheres at rest at `positions` (unit orientations, step 0), in a still fluid without gravity:
    /// the starting point for code that builds a system without a scene (set `flow`, `gravity` or
    /// `kinematics` afterwards).
    pub fn at_rest(fluid: Fluid, particles: Vec<Particle>, positions: Vec<Vector3<f64>>) -> System {
        let n = particles.len();
        assert_eq!(positions.len(), n, "one position per particle");
        let state = State {
            positions,
            orientations: vec![UnitQuaternion::identity(); n],
            velocity: vec![0.0; 6 * n],
            step: 0,
            time: 0.0,
        };
        System {
            fluid,
            kinematics: Arc::new(Kinematics::free(n)),
            flow: crate::flow::still(),
            gravity: Vector3::zeros(),
            walls: Vec::new(),
            collector: None,
            particles,
            state,
        }
    }

    pub fn len(&self) -> usize {
        self.particles.len()
    }
    pub fn is_empty(&self) -> bool {
        self.particles.is_empty()
    }
    pub fn radii(&self) -> Vec<f64> {
        self.particles.iter().map(|p| p.radius).collect()
    }
    /// Number of spheres that move (the rest are fixed).
    pub fn free_count(&self) -> usize {
        (0..self.len()).filter(|&i| !self.kinematics.is_fixed(i)).count()
    }
    /// Translational and rotational kinetic energy of the motion relative to the background flow
    /// (`u - u_inf(x)`, `w - Omega_inf(x)`: the peculiar motion, whose mean is `kT / 2` per degree of
    /// freedom at equilibrium), J. Fixed spheres do not count; a rigid body counts as one, `m |U_b|^2 / 2`
    /// and `W_b . J W_b / 2`, relative to the flow at its centre of mass.
    pub fn kinetic_energy(&self) -> (f64, f64) {
        let mut et = 0.0;
        let mut er = 0.0;
        let still = self.flow.is_zero();
        for (i, _) in self.kinematics.free_spheres() {
            let p = &self.particles[i];
            let (mut u, mut w) = (self.state.translational(i), self.state.angular(i));
            if !still {
                let x = &self.state.positions[i];
                u -= self.flow.velocity(x);
                w -= self.flow.angular_velocity(x);
            }
            et += 0.5 * p.mass() * u.norm_squared();
            er += 0.5 * p.inertia() * w.norm_squared();
        }
        for (_, body) in self.kinematics.bodies() {
            let (mut u, mut w) = body.velocity(&self.state);
            if !still {
                u -= self.flow.velocity(&body.centre);
                w -= self.flow.angular_velocity(&body.centre);
            }
            et += 0.5 * body.mass() * u.norm_squared();
            er += 0.5 * w.dot(&(body.inertia() * w));
            if body.joint() == crate::body::Joint::Distance {
                for &i in &body.members {
                    let mut w = self.state.angular(i);
                    if !still {
                        w -= self.flow.angular_velocity(&self.state.positions[i]);
                    }
                    er += 0.5 * self.particles[i].inertia() * w.norm_squared();
                }
            }
        }
        (et, er)
    }
}
