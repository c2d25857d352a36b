//! Keeping the drift `kT div M` when a step is longer than `tau` (docs/physics.md §1, §5.5).
//!
//! The inertial equation needs no drift term: it emerges from the correlation between a particle's
//! velocity and the change of `R` along its path, built up over `tau`. A scheme that freezes `R` over a
//! step loses the part of that correlation built inside the step, which is all of it when `dt >> tau`:
//! such a step is then overdamped Euler-Maruyama without `kT div M`, whose stationary density is
//! proportional to `det R` instead of uniform (two spheres pile up at contact under lubrication).
//! Two remedies, one per scheme family:
//! - [`Midpoint`] (Fixman's midpoint, for `drag-implicit`): the step is taken twice with the same noise
//!   `L(x) xi`, the second time with `R` at `x + u* dt / 2` from the first. For `dt >> tau` the
//!   displacement `dt M(x_mid) (F + sqrt(2 kT / dt) L xi)` then has mean `kT div M dt` (the correlation
//!   between `x_mid - x` and `L xi` gives `kT d_k M_ik`); for `dt << tau` it reproduces the in-step force
//!   `-kT (dt / 2) d_k R_ij (M_m^-1)_jk` of the exact dynamics, so it is consistent in both limits.
//! - [`RandomFiniteDifference`] (Delong et al. 2014), for `overdamped` and `exponential`: an unbiased
//!   estimate of `kT div M` (or of a contraction of `d M` with a weight, below) from two evaluations of
//!   `M` at `x +- delta W / 2`.
//!
//! How much drift a frozen step misses (used by `exponential`, to first order in the gradient of `R`):
//! inside a step started at `x` the exact friction is `R(x + dx(s))`, the frozen one `R(x)`; the difference
//! exerts the force `-d_k R_ij dx_k(s) u_j(s)`, of mean `-kT d_k R_ij C_kj(s)` with
//! `kT C(s) = <dx(s) u(s)^T> = int_0^s e^(-A (s - s')) kT M_m^-1 ds'`, `A = M_m^-1 R`, for the frozen
//! process started from Maxwell's distribution (the stationary one). In the modes of
//! `M_m^-1/2 R M_m^-1/2 = V diag(lambda) V^T`: `C(s) = M_m^-1/2 V diag((1 - e^(-lambda s)) / lambda) V^T M_m^-1/2`.
//! Averaged over the step, `(1/dt) int C ds = M_m^-1/2 V diag(w / lambda) V^T M_m^-1/2` with
//! `w = 1 - (1 - e^-x)/x`, `x = lambda dt`; with `d R = -R (d M) R` the mean missing force is
//! `kT R_il d_k M_lm P_mk`, `P = M_m^1/2 V diag(w) V^T M_m^-1/2`: `kT R div M` (the overdamped drift's
//! force) when every `x >> 1`, `O(dt)` when every `x << 1`. Its impulse sets the displacement it causes in
//! the long run, which is what the stationary density depends on to this order. The weight belongs to the
//! modes of the correlation `C` (the direction of the derivative), not to the modes of the force: the
//! `(G - H) / r` part of `div M` for a pair comes from tangential motion (slow modes), though it points
//! along the line of centres (the stiff squeeze mode). Weighting by the force's modes made
//! `exponential` at `dt / tau = 0.1` spend 1.6 times too long at contact (`pair_equilibrium`).
//!
//! Both are only built when `kT > 0` and the mobility of the degrees of freedom depends on the
//! configuration: through a near field or a non-free-space far field, or through a turning body frame.
//! RPY in unbounded fluid is divergence-free for spheres, but a rigid body's `K^T R K` turns with it, and
//! its divergence over the frame's rotations is `kT` times the axial vector of the antisymmetric part of
//! its translation-rotation coupling (docs/physics.md §9): zero where the body is tracked at its centre
//! of mobility, `-2 D_r d` for a centre of mass `d` away from it.

use super::{Noise, SchemeError};
use crate::hydro::{Displaced, Hydrodynamics, Model};
use crate::mass::Mass;
use crate::system::System;

/// Whether a scheme stepping over `tau` misses a drift in this system (module docs).
pub fn needed(system: &System, hydro: &Hydrodynamics) -> bool {
    let turning = system.kinematics.has_turning_frames() && hydro.model() != Model::None;
    (hydro.has_divergence() || turning) && system.fluid.kt() > 0.0
}

/// The correction `make` builds, if the system needs one and the scene has not turned it off.
pub fn build<T>(on: bool, system: &System, hydro: &Hydrodynamics, make: impl FnOnce() -> T) -> Option<T> {
    (on && needed(system, hydro)).then(make)
}

/// Fixman's midpoint for the drag-implicit step (module docs): the step is retaken with `R` at the
/// predicted midpoint, from a second set of hydrodynamic buffers (no noise factor). Holding the far field
/// and moving only the near field would be cheaper, but it biases the equilibrium at gaps of 0.05-0.2 a,
/// where the far field's gradient is not negligible (measured with `pair_equilibrium`).
pub struct Midpoint {
    at: Displaced,
    /// The background flow at the midpoint (6N) and as the degrees of freedom see it (only with a flow).
    u_mid: Vec<f64>,
    u_mid_dof: Vec<f64>,
}

impl Midpoint {
    pub fn new(system: &System, hydro: &Hydrodynamics) -> Self {
        Midpoint { at: Displaced::new(system, hydro, false), u_mid: Vec::new(), u_mid_dof: Vec::new() }
    }

    /// Solves `(M_m + dt R(x_mid)) v = rhs` in place, `x_mid = x + u* dt / 2`, `u*` the predicted velocity
    /// (6N). With a flow, `rhs = M_m (u - u_inf(x)) + ...` and `u_inf = u_inf(x)`: the velocity is taken
    /// relative to the flow at the midpoint, `rhs - M_m (u_inf(x_mid) - u_inf(x))`, and `rhs` returns
    /// `v + u_inf(x_mid)`, so a uniform flow only shifts the velocities.
    pub fn solve(
        &mut self,
        system: &System,
        predicted: &[f64],
        m: &Mass,
        dt: f64,
        rhs: &mut [f64],
        u_inf: Option<&[f64]>,
    ) -> Result<(), SchemeError> {
        self.at.update_at(system, predicted, 0.5 * dt)?;
        let Some(u_inf) = u_inf else {
            self.at.hydro.solve_shifted(m, dt, rhs)?;
            return Ok(());
        };
        self.u_mid.resize(6 * system.len(), 0.0);
        self.u_mid_dof.resize(rhs.len(), 0.0);
        crate::flow::fill(&*system.flow, &self.at.system.state.positions, &mut self.u_mid);
        self.at.hydro.flow_velocity(&self.u_mid, &mut self.u_mid_dof);
        // M_m (u_inf(x_mid) - u_inf(x)), in u_mid (whose sphere values are spent)
        let shift = &mut self.u_mid[..rhs.len()];
        for k in 0..rhs.len() {
            shift[k] = self.u_mid_dof[k] - u_inf[k];
        }
        m.mul_in_place(shift);
        rhs.iter_mut().zip(shift.iter()).for_each(|(r, s)| *r -= s);
        self.at.hydro.solve_shifted(m, dt, rhs)?;
        rhs.iter_mut().zip(&self.u_mid_dof).for_each(|(v, f)| *v += f);
        Ok(())
    }
}

/// `kT div M ~ (kT / delta) [M(x + delta W / 2) - M(x - delta W / 2)] W`, `W ~ N(0, I)`,
/// `delta = 1e-4 a_min` (Delong, Balboa Usabiaga & Donev 2014): unbiased to `O(delta^2)`, its noise
/// averages out over steps like the Brownian increment's. [`drift_paired`](Self::drift_paired) gives the
/// contraction `kT d_k M_lm P_mk` with any matrix `P` instead of the identity.
pub struct RandomFiniteDifference {
    at: Displaced,
    delta: f64,
    w: Vec<f64>,
    pw: Vec<f64>,
    mw: Vec<f64>,
    /// Per degree of freedom, whether the mobility depends on it ([`Kinematics::moves_mobility`]).
    ///
    /// [`Kinematics::moves_mobility`]: crate::kinematics::Kinematics::moves_mobility
    moves: Vec<bool>,
}

impl RandomFiniteDifference {
    pub fn new(system: &System, hydro: &Hydrodynamics) -> Self {
        let n = system.kinematics.dofs();
        let amin = system.particles.iter().map(|p| p.radius).fold(f64::INFINITY, f64::min);
        RandomFiniteDifference {
            at: Displaced::new(system, hydro, true),
            delta: 1e-4 * amin,
            w: vec![0.0; n],
            pw: vec![0.0; n],
            mw: vec![0.0; n],
            moves: system.kinematics.moves_mobility(),
        }
    }

    /// `out = kT div M` at the configuration of `system` (one draw; uses `6N` numbers of `noise`).
    pub fn drift(&mut self, system: &System, noise: &mut Noise, out: &mut [f64]) -> Result<(), SchemeError> {
        self.drift_paired(system, noise, |w, pw| pw.copy_from_slice(w), out)
    }

    /// `out = kT d_k M_lm P_mk`, an unbiased estimate from one draw: `M(x +- delta W / 2)` is applied to
    /// `P W`, which `pair(W, P W)` writes, since `E[(P W)_m W_k] = P_mk`.
    pub fn drift_paired(
        &mut self,
        system: &System,
        noise: &mut Noise,
        pair: impl FnOnce(&[f64], &mut [f64]),
        out: &mut [f64],
    ) -> Result<(), SchemeError> {
        noise.fill_normal(&mut self.w);
        for (w, moves) in self.w.iter_mut().zip(&self.moves) {
            // a sphere's M does not depend on its orientation: its rotational components of W would only
            // add variance; a body frame's does (the drift of an asymmetric body is the axial vector of its
            // coupling's antisymmetric part)
            if !moves {
                *w = 0.0;
            }
        }
        pair(&self.w, &mut self.pw);
        out.fill(0.0);
        let kt = system.fluid.kt();
        for sign in [1.0, -1.0] {
            let h = self.at.update_at(system, &self.w, 0.5 * sign * self.delta)?;
            if sign > 0.0 {
                // an iterative solver's error must cancel in the difference, not be divided by delta
                h.pair_solves();
            }
            self.mw.copy_from_slice(&self.pw);
            h.solve_resistance(&mut self.mw);
            for (o, m) in out.iter_mut().zip(&self.mw) {
                *o += sign * kt / self.delta * m;
            }
        }
        Ok(())
    }
}
