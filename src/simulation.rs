//! One DHD step in one place (PHYSICS.md §1): hydrodynamics at the current configuration, then the
//! non-hydrodynamic forces, then the integrator, then a check that the new state is finite.

use crate::forces::Force;
use crate::hydro::lubrication::LubricationParams;
use crate::hydro::{Hydrodynamics, Model, NotPositiveDefinite};
use crate::integrate::{Integrator, Noise};
use crate::system::System;

/// Why a step failed. The state is left as it was after the failure; outputs already written are intact.
#[derive(Debug, Clone, PartialEq)]
pub enum FailureKind {
    NotPositiveDefinite(NotPositiveDefinite),
    /// A NaN or infinity appeared in the state.
    NonFinite { particle: usize, quantity: &'static str },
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
            FailureKind::NotPositiveDefinite(e) => write!(
                f,
                "{e}; check for overlapping or coincident particles near particle {}, or a NaN in the scene",
                e.particle()
            ),
            FailureKind::NonFinite { particle, quantity } => write!(
                f,
                "the {quantity} of particle {particle} is not finite; the step is unstable or a force diverged: \
                 reduce integrator.dt or check the forces on that particle"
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
    qp: Vec<f64>,
}

impl Simulation {
    pub fn new(
        system: System,
        model: Model,
        lubrication: LubricationParams,
        forces: Vec<Box<dyn Force>>,
        mut integrator: Box<dyn Integrator>,
        dt: f64,
        seed: u64,
    ) -> Self {
        let brownian = system.fluid.kt() > 0.0;
        let hydro = Hydrodynamics::new(model, &system, brownian, lubrication);
        integrator.setup(&system);
        let qp = vec![0.0; 6 * system.len()];
        Simulation { system, hydro, forces, integrator, noise: Noise::new(seed), dt, qp }
    }

    /// The non-hydrodynamic forces and torques `Q_p` at the current configuration (6N).
    pub fn forces_now(&mut self) -> &[f64] {
        self.qp.fill(0.0);
        for f in &self.forces {
            f.add(&self.system, &mut self.qp);
        }
        &self.qp
    }

    /// Advances one step of `dt`.
    pub fn step(&mut self) -> Result<(), StepFailure> {
        let fail = |s: &System, kind| StepFailure { step: s.state.step, time: s.state.time, kind };
        self.hydro
            .update(&self.system)
            .map_err(|e| fail(&self.system, FailureKind::NotPositiveDefinite(e)))?;
        self.forces_now();
        self.integrator
            .integrate(&mut self.system, &mut self.hydro, &self.qp, self.dt, &mut self.noise)
            .map_err(|e| fail(&self.system, FailureKind::NotPositiveDefinite(e)))?;
        if let Some(kind) = non_finite(&self.system) {
            let mut f = fail(&self.system, kind);
            f.step -= 1;
            f.time -= self.dt;
            return Err(f);
        }
        Ok(())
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
