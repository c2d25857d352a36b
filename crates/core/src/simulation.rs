//! One DHD step in one place (docs/physics.md §1): hydrodynamics at the current configuration, then the
//! non-hydrodynamic forces, then the integrator, then a check that the new state is finite.

use crate::forces::Force;
use crate::hydro::lubrication::LubricationParams;
use crate::hydro::{BrownianStress, Hydrodynamics, Model, NotPositiveDefinite};
use crate::integrate::{Integrator, Noise, Scheme, SchemeError};
use crate::system::{State, System};

/// Why a step failed. The state is left as it was after the failure; outputs already written are intact.
#[derive(Debug, Clone, PartialEq)]
pub enum FailureKind {
    /// The hydrodynamics or the scheme refused the step (a matrix not positive definite, `dt` outside the
    /// scheme's stable range, ...).
    Scheme(SchemeError),
    /// A NaN or infinity appeared in the state.
    NonFinite { particle: usize, quantity: &'static str },
    /// The seed's distance-joint iteration ([`crate::rattle`]) did not converge for this pair.
    Constraint { pair: (usize, usize), error: f64 },
}

#[derive(Debug, Clone, PartialEq)]
pub struct StepFailure {
    /// Index of the step that failed (0 = the first step).
    pub step: u64,
    pub time: f64,
    pub kind: FailureKind,
}

impl std::fmt::Display for StepFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "step {} (t = {:e} s): ", self.step, self.time)?;
        match &self.kind {
            FailureKind::Scheme(e) => write!(f, "{e}"),
            FailureKind::NonFinite { particle, quantity } => write!(
                f,
                "the {quantity} of particle {particle} is not finite; the step is unstable or a force diverged: \
                 reduce integrator.dt or check the forces on that particle"
            ),
            FailureKind::Constraint { pair, error } => write!(
                f,
                "the seed's joint iteration did not converge for particles {} and {} (distance off by {error:.1e}, \
                 relative); reduce integrator.dt or use the default joint_solver = \"frame\"",
                pair.0, pair.1
            ),
        }
    }
}

impl std::error::Error for StepFailure {}

/// A system, its forces, its hydrodynamics and an integrator, composed.
pub struct Simulation {
    pub system: System,
    pub hydro: Hydrodynamics,
    pub forces: Vec<Box<dyn Force>>,
    pub integrator: Box<dyn Integrator>,
    pub noise: Noise,
    pub dt: f64,
    /// Fraction of a radius a particle may move during sub-steps before the hydrodynamics is refreshed.
    pub refresh: f64,
    /// Fraction of a radius a particle may move over whole steps before the hydrodynamics is
    /// recomputed; 0 (the default) recomputes it every step.
    pub reuse: f64,
    /// Sub-steps taken so far (equal to the steps when no force asked for sub-stepping).
    pub substeps: u64,
    /// Hydrodynamic refreshes within steps so far.
    pub refreshes: u64,
    /// Hydrodynamic updates at the start of steps so far (fewer than the steps when `reuse > 0`).
    pub updates: u64,
    qp: Vec<f64>,
    /// `Q_p` of the degrees of freedom, `K^T Q_p`.
    qp_dof: Vec<f64>,
    /// The background flow at the current positions (6N), refilled every sub-step.
    u_inf: Vec<f64>,
    /// With hydrodynamic blocks and an inertial scheme without noise: the spheres' accelerations over the
    /// last sub-step (6N), so that the force a sphere exerts on the fluid is `Q_p - m du/dt`, not `Q_p`
    /// ([`Hydrodynamics::add_group_coupling`]); empty otherwise.
    accel: Vec<f64>,
    /// `Q_p - m du/dt` (6N), the loads the groups' coupling carries.
    fluid_force: Vec<f64>,
    /// The flow the degrees of freedom see (`u_inf` itself when every sphere is free; with fixed spheres,
    /// the velocity the free ones would have without forces: [`Hydrodynamics::flow_velocity`]).
    u_inf_dof: Vec<f64>,
    saved: State,
    /// Positions at the last hydrodynamic update (within a step, and across steps for `reuse`).
    anchor: Vec<nalgebra::Vector3<f64>>,
    /// Whether `hydro` holds the matrices of an earlier configuration that may be reused.
    hydro_valid: bool,
    /// The scene's seed, from which the draws of the Brownian stress are seeded frame by frame.
    seed: u64,
    /// The Brownian stress's random finite difference, made at the first frame that asks for it.
    brownian: Option<Box<BrownianStress>>,
    /// Every sticky merge so far ([`crate::merge`]), in order.
    pub merges: Vec<crate::merge::Merge>,
    /// Distance joints held by the seed's iteration after every sub-step, if any ([`crate::rattle`]).
    pub rattle: Option<crate::rattle::Rattle>,
}

impl Simulation {
    pub fn new(
        system: System,
        model: Model,
        lubrication: LubricationParams,
        forces: Vec<Box<dyn Force>>,
        integrator: Box<dyn Integrator>,
        dt: f64,
        seed: u64,
    ) -> Self {
        let hydro =
            Hydrodynamics::new(model, &system, Simulation::factors_resistance(&system, &*integrator), lubrication);
        Simulation::with_hydrodynamics(system, hydro, forces, integrator, dt, seed)
    }

    /// Whether the hydrodynamics of `system` stepped by `integrator` must factor `R` (for the noise, or for a
    /// scheme that solves with it): the `brownian` of [`Hydrodynamics::new`].
    pub fn factors_resistance(system: &System, integrator: &dyn Integrator) -> bool {
        system.fluid.kt() > 0.0 || integrator.solves_with_resistance()
    }

    /// As [`new`](Self::new) with hydrodynamics built by the caller (e.g. [`Hydrodynamics::in_blocks`]), with
    /// `brownian` from [`factors_resistance`](Self::factors_resistance).
    pub fn with_hydrodynamics(
        system: System,
        mut hydro: Hydrodynamics,
        forces: Vec<Box<dyn Force>>,
        mut integrator: Box<dyn Integrator>,
        dt: f64,
        seed: u64,
    ) -> Self {
        integrator.setup(&system, &mut hydro);
        let qp = vec![0.0; 6 * system.len()];
        let u_inf = vec![0.0; 6 * system.len()];
        let dofs = system.kinematics.dofs();
        let (qp_dof, u_inf_dof) = (vec![0.0; dofs], vec![0.0; dofs]);
        let saved = system.state.clone();
        Simulation {
            system,
            hydro,
            forces,
            integrator,
            noise: Noise::new(seed),
            dt,
            refresh: 0.1,
            reuse: 0.0,
            anchor: saved.positions.clone(),
            hydro_valid: false,
            substeps: 0,
            refreshes: 0,
            updates: 0,
            qp,
            qp_dof,
            accel: Vec::new(),
            fluid_force: Vec::new(),
            u_inf,
            u_inf_dof,
            saved,
            seed,
            brownian: None,
            merges: Vec::new(),
            rattle: None,
        }
    }

    /// Sizes the hydrodynamics and the scheme again for the system's degrees of freedom (after merges,
    /// or when a checkpoint brings other bodies).
    pub fn rebuild(&mut self) {
        let factor_r = Simulation::factors_resistance(&self.system, &*self.integrator);
        self.hydro = self.hydro.fresh(&self.system, factor_r);
        self.integrator.setup(&self.system, &mut self.hydro);
        let dofs = self.system.kinematics.dofs();
        self.qp_dof.resize(dofs, 0.0);
        self.u_inf_dof.resize(dofs, 0.0);
        self.hydro_valid = false;
        self.brownian = None;
    }

    /// Merges what touches through sticky materials after a step (docs/physics.md §9).
    fn merge_sticky(&mut self) {
        let Some(contact) = self.force::<crate::contact::Contact>() else { return };
        if !contact.has_sticky() {
            return;
        }
        let pairs = contact.sticky_contacts(&self.system);
        if pairs.is_empty() {
            return;
        }
        let merges = crate::merge::merge_touching(&mut self.system, &pairs);
        if !merges.is_empty() {
            self.merges.extend(merges);
            self.rebuild();
        }
    }

    /// The first force of type `T` (e.g. the [`crate::contact::Contact`] model, for its contact records).
    pub fn force<T: Force>(&self) -> Option<&T> {
        self.forces.iter().find_map(|f| (&**f as &dyn std::any::Any).downcast_ref::<T>())
    }

    /// The non-hydrodynamic forces and torques `Q_p` at the current configuration (6N).
    pub fn forces_now(&mut self) -> &[f64] {
        self.qp.fill(0.0);
        for f in &self.forces {
            f.add(&self.system, &mut self.qp);
        }
        &self.qp
    }

    /// The generalised forces on the degrees of freedom (`qp_dof`, with the flow's coupling through the
    /// hydrodynamics) and the flow's velocity as they see it (`u_inf_dof`), for the current state.
    fn loads_now(&mut self) {
        self.forces_now();
        self.system.kinematics.gather(&self.qp, &mut self.qp_dof);
        self.hydro.add_strain_force(&mut self.qp_dof);
        if self.system.flow.is_zero() {
            self.u_inf_dof.fill(0.0);
        } else {
            crate::flow::fill(&*self.system.flow, &self.system.state.positions, &mut self.u_inf);
            self.hydro.flow_velocity(&self.u_inf, &mut self.u_inf_dof);
        }
        if self.hydro.blocks().is_none() {
            return;
        }
        let lagging = self.integrator.scheme() != crate::integrate::Scheme::Overdamped && self.system.fluid.kt() == 0.0;
        if lagging && self.accel.len() != self.qp.len() {
            self.accel = vec![0.0; self.qp.len()];
        }
        if lagging && self.fluid_force.len() != self.qp.len() {
            self.fluid_force = vec![0.0; self.qp.len()];
        }
        if !lagging {
            return self.hydro.add_group_coupling(&self.system, &self.qp, &mut self.u_inf_dof);
        }
        // the force on the fluid is the drag, Q_p - m du/dt, with the last sub-step's acceleration
        for (i, p) in self.system.particles.iter().enumerate() {
            let (m, j) = (p.mass(), p.inertia());
            for k in 0..6 {
                let m = if k < 3 { m } else { j };
                self.fluid_force[6 * i + k] = self.qp[6 * i + k] - m * self.accel[6 * i + k];
            }
        }
        self.hydro.add_group_coupling(&self.system, &self.fluid_force, &mut self.u_inf_dof);
    }

    /// The spheres' noise-free overdamped velocities `u_inf + M Q` (6N, docs/physics.md §5.4), with the flow at
    /// the spheres left in `u_inf`. Allocates.
    fn drift_velocity(&mut self) -> Vec<f64> {
        self.loads_now();
        let mut u = self.qp_dof.clone();
        self.hydro.solve_resistance(&mut u);
        u.iter_mut().zip(&self.u_inf_dof).for_each(|(u, w)| *u += w);
        let mut v = vec![0.0; 6 * self.system.len()];
        self.system.kinematics.spread(&u, &mut v);
        v
    }

    /// Advances one step of `dt` (docs/physics.md §5.6): hydrodynamics once at the start, then as many
    /// sub-steps as the stiffest force asks for (contact: `t_c / 50`), with the hydrodynamic matrices held
    /// and refreshed only when a particle has moved more than `refresh` of its radius. On failure the
    /// state is restored to the start of the step.
    pub fn step(&mut self) -> Result<(), StepFailure> {
        self.saved.clone_from(&self.system.state);
        // the bodies' poses are part of K: a step that moves them copies it first, so this keeps the old
        let kinematics = self.system.kinematics.clone();
        let result = self.advance();
        if result.is_err() {
            self.system.state.clone_from(&self.saved);
            self.system.kinematics = kinematics;
            self.hydro_valid = false;
        } else {
            self.merge_sticky();
        }
        result
    }

    fn advance(&mut self) -> Result<(), StepFailure> {
        let (step, time) = (self.system.state.step, self.system.state.time);
        let fail = |kind| StepFailure { step, time, kind };
        let pd = |e: NotPositiveDefinite| fail(FailureKind::Scheme(e.into()));
        let keep = self.hydro_valid
            && self.reuse > 0.0
            && !self.integrator.fresh_hydrodynamics()
            && !self.moved_beyond(&self.anchor, self.reuse);
        if !keep {
            self.hydro_valid = false;
            self.hydro.update(&self.system).map_err(pd)?;
            self.anchor.clone_from(&self.system.state.positions);
            self.hydro_valid = true;
            self.updates += 1;
        }
        if step == 0
            && self.integrator.scheme() == Scheme::Overdamped
            && self.system.state.velocity.iter().all(|v| *v == 0.0)
        {
            // an overdamped state's velocity is the last step's mean, zero before the first: the contact
            // sub-steps would not see a sphere driven onto a surface within it
            self.system.state.velocity = self.drift_velocity();
        }
        let mut done = 0.0;
        let mut h = self.dt;
        let mut first = true;
        while done < self.dt * (1.0 - 1e-12) {
            let remaining = self.dt - done;
            if let Some(limit) =
                self.forces.iter().filter_map(|f| f.step_limit(&self.system, remaining)).reduce(f64::min)
            {
                if limit < h.min(remaining) {
                    h = remaining / (remaining / limit).ceil();
                }
            }
            h = h.min(remaining);
            if !first && (self.integrator.fresh_hydrodynamics() || self.moved_beyond(&self.anchor, self.refresh)) {
                self.hydro_valid = false;
                self.hydro.update(&self.system).map_err(pd)?;
                self.anchor.clone_from(&self.system.state.positions);
                self.hydro_valid = true;
                self.refreshes += 1;
            }
            first = false;
            self.loads_now();
            let (qp, u_inf) = (&self.qp_dof, &self.u_inf_dof);
            if let Some(r) = &mut self.rattle {
                r.remember(&self.system.state.positions);
            }
            let lagging = !self.accel.is_empty();
            if lagging {
                self.accel.copy_from_slice(&self.system.state.velocity);
            }
            self.integrator
                .integrate(&mut self.system, &mut self.hydro, qp, u_inf, h, &mut self.noise)
                .map_err(|e| fail(FailureKind::Scheme(e)))?;
            if lagging {
                for (a, u) in self.accel.iter_mut().zip(&self.system.state.velocity) {
                    *a = (u - *a) / h;
                }
            }
            if let Some(r) = &self.rattle {
                r.correct(&mut self.system.state, h)
                    .map_err(|e| fail(FailureKind::Constraint { pair: e.pair, error: e.error }))?;
            }
            if let Some(kind) = non_finite(&self.system) {
                return Err(fail(kind));
            }
            done += h;
            self.substeps += 1;
        }
        self.system.state.step += 1;
        self.system.state.time = time + self.dt;
        Ok(())
    }

    /// Whether a particle has moved more than `fraction` of its radius since `anchor`.
    fn moved_beyond(&self, anchor: &[nalgebra::Vector3<f64>], fraction: f64) -> bool {
        let s = &self.system;
        (0..s.len()).any(|i| (s.state.positions[i] - anchor[i]).norm() > fraction * s.particles[i].radius)
    }

    /// The particles' stresslets at the current state (5N, [`Hydrodynamics::stresslets`]), with the
    /// hydrodynamics brought up to the current configuration first (an update, as the next step would
    /// make); `Ok(false)` for models without stresslets.
    pub fn stresslets(&mut self, out: &mut [f64]) -> Result<bool, NotPositiveDefinite> {
        if !self.hydro.has_stresslets() {
            return Ok(false);
        }
        self.update_to_now()?;
        Ok(self.hydro.stresslets(&self.system, out))
    }

    /// Brady's split of the particles' stresslets at the current state (5N each, docs/physics.md §12):
    /// `hydrodynamic`, the stresslets of the noise-free velocities `u_inf + M (Q_p + R_FE e)`, and `brownian`,
    /// one draw of `-kT div (R_SU M)` ([`BrownianStress`]; two more hydrodynamic updates, and a second copy
    /// of the matrices from the first call on). The draw is seeded by the scene's seed and the step, so it
    /// neither depends on which frames are written nor takes numbers from the dynamics' noise. `Ok(false)`
    /// unless the model has stresslets and `kT > 0`.
    pub fn brownian_split(
        &mut self,
        hydrodynamic: &mut [f64],
        brownian: &mut [f64],
    ) -> Result<bool, NotPositiveDefinite> {
        if !self.hydro.has_stresslets() || self.system.fluid.kt() <= 0.0 {
            return Ok(false);
        }
        self.update_to_now()?;
        let dofs = self.system.kinematics.dofs();
        let mut v = self.drift_velocity();
        if !self.system.flow.is_zero() {
            v.iter_mut().zip(&self.u_inf).for_each(|(v, f)| *v -= f);
        }
        let mut w = vec![0.0; dofs];
        let e: Vec<f64> = (self.system.state.positions.iter())
            .flat_map(|x| crate::hydro::stresslet::to_vector(&self.system.flow.strain_rate(x)))
            .collect();
        self.hydro.stresslets_at(&self.system, &v, &e, hydrodynamic);
        let step = self.system.state.step;
        Noise::new(self.seed ^ 0x4252_4144_5953 ^ step.wrapping_mul(0x9E37_79B9_7F4A_7C15)).fill_normal(&mut w);
        let (system, hydro) = (&self.system, &self.hydro);
        let b = self.brownian.get_or_insert_with(|| Box::new(BrownianStress::new(system, hydro)));
        b.sample(&self.system, &mut w, brownian)?;
        Ok(true)
    }

    /// The spheres' noise-free overdamped velocities now, `u_inf + M Q` (6N: `U_1, W_1, U_2, ...`, SI units),
    /// the hydrodynamics brought to the current configuration first. Allocates; not for hot loops.
    /// Schemes that never solve with `R` do not factor it: a fresh set of hydrodynamics that does serves then.
    pub fn velocities(&mut self) -> Result<Vec<f64>, NotPositiveDefinite> {
        if self.hydro.factors_resistance() {
            self.update_to_now()?;
            return Ok(self.drift_velocity());
        }
        let mut factored = self.hydro.fresh(&self.system, true);
        factored.update(&self.system)?;
        std::mem::swap(&mut self.hydro, &mut factored);
        let v = self.drift_velocity();
        std::mem::swap(&mut self.hydro, &mut factored);
        Ok(v)
    }

    /// Brings the held hydrodynamics to the current configuration, if it is not there.
    fn update_to_now(&mut self) -> Result<(), NotPositiveDefinite> {
        if !self.hydro_valid || self.moved_beyond(&self.anchor, 0.0) {
            self.hydro_valid = false;
            self.hydro.update(&self.system)?;
            self.anchor.clone_from(&self.system.state.positions);
            self.hydro_valid = true;
            self.updates += 1;
        }
        Ok(())
    }

    /// The spheres' accelerations over the last sub-step that hydrodynamic blocks' coupling lags by (6N; empty
    /// unless blocks are stepped by an inertial scheme without noise): part of the state a checkpoint keeps.
    pub fn lagged_acceleration(&self) -> &[f64] {
        &self.accel
    }

    /// Restores [`lagged_acceleration`](Self::lagged_acceleration) (on resume).
    pub fn set_lagged_acceleration(&mut self, accel: Vec<f64>) {
        self.accel = accel;
    }

    /// Forgets the held hydrodynamics (after the state was changed from outside, e.g. on resume).
    pub fn invalidate_hydrodynamics(&mut self) {
        self.hydro_valid = false;
    }
}

/// The first particle whose position, orientation or velocity is not finite.
fn non_finite(system: &System) -> Option<FailureKind> {
    let s = &system.state;
    for i in 0..s.positions.len() {
        let quantity = if !s.velocity[6 * i..6 * i + 6].iter().all(|v| v.is_finite()) {
            "velocity"
        } else if !s.positions[i].iter().all(|v| v.is_finite()) {
            "position"
        } else if !s.orientations[i].coords.iter().all(|v| v.is_finite()) {
            "orientation"
        } else {
            continue;
        };
        return Some(FailureKind::NonFinite { particle: i, quantity });
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::Scheme;
    use crate::system::{Fluid, Particle};
    use nalgebra::Vector3;

    /// A force that asks for a fixed sub-step, or that breaks on particle 1 after `fail_after` calls.
    struct Probe {
        limit: Option<f64>,
        fail_after: Option<usize>,
        calls: std::sync::atomic::AtomicUsize,
    }

    impl Force for Probe {
        fn name(&self) -> &'static str {
            "probe"
        }
        fn add(&self, _: &System, q: &mut [f64]) {
            let n = self.calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            q[0] += 1e-15;
            if self.fail_after.is_some_and(|k| n >= k) {
                q[6] = f64::NAN;
            }
        }
        fn energy(&self, _: &System) -> f64 {
            0.0
        }
        fn step_limit(&self, _: &System, _: f64) -> Option<f64> {
            self.limit
        }
    }

    fn simulation(probe: Probe, dt: f64) -> Simulation {
        let fluid = Fluid { viscosity: 1e-3, density: 1000.0, temperature: 0.0 };
        let spheres = vec![Particle::sphere(1e-6, 2000.0); 2];
        let system = System::at_rest(fluid, spheres, vec![Vector3::zeros(), Vector3::new(1e-5, 0.0, 0.0)]);
        let forces: Vec<Box<dyn Force>> = vec![Box::new(probe)];
        let scheme = Scheme::DragImplicit.build();
        Simulation::new(system, Model::FreeDraining, Default::default(), forces, scheme, dt, 1)
    }

    /// A step limit of `dt / 7.5` gives 8 equal sub-steps per step, and the step still ends at `t + dt`.
    #[test]
    fn steps_are_split_to_honour_the_stiffest_force() {
        let dt = 1e-6;
        let mut sim = simulation(Probe { limit: Some(dt / 7.5), fail_after: None, calls: 0.into() }, dt);
        for _ in 0..3 {
            sim.step().expect("step");
        }
        assert_eq!(sim.substeps, 24);
        assert_eq!(sim.system.state.step, 3);
        assert!((sim.system.state.time - 3.0 * dt).abs() < 1e-15 * dt);
        let probe = sim.force::<Probe>().expect("the probe is among the forces");
        assert_eq!(probe.calls.load(std::sync::atomic::Ordering::Relaxed), 24, "one force evaluation per sub-step");
    }

    /// A NaN in a sub-step fails the step, names the particle and quantity, and restores the state of the
    /// step's start (the sub-steps already taken are undone).
    #[test]
    fn a_non_finite_state_fails_the_step_and_restores_it() {
        let dt = 1e-6;
        let mut sim = simulation(Probe { limit: Some(dt / 4.0), fail_after: Some(6), calls: 0.into() }, dt);
        sim.step().expect("first step: four clean sub-steps");
        let before = sim.system.state.clone();
        let err = sim.step().expect_err("the third sub-step of step 1 breaks");
        assert_eq!(err.step, 1);
        assert_eq!(err.kind, FailureKind::NonFinite { particle: 1, quantity: "velocity" });
        assert!(err.to_string().contains("particle 1"), "{err}");
        assert_eq!(sim.system.state.positions, before.positions);
        assert_eq!(sim.system.state.velocity, before.velocity);
        assert_eq!((sim.system.state.step, sim.system.state.time), (before.step, before.time));
    }
}
