//! Exact Ornstein-Uhlenbeck update at frozen `R` and forces, docs/physics.md §5.3 (Chandrasekhar 1943;
//! Ermak & Buckholz 1980).

use super::drift::{self, RandomFiniteDifference};
use super::{displace_dofs, DriftMethod, Integrator, Noise, Scheme, SchemeError};
use crate::hydro::Hydrodynamics;
use crate::mass::Mass;
use crate::system::System;

/// With `S = M_m^-1/2 R M_m^-1/2 = V diag(lambda) V^T` and modal velocities `y = V^T M_m^1/2 u`, each mode is
/// an independent OU process `dy = (-lambda y + g) dt + sqrt(2 kT lambda) dW`, `g = V^T M_m^-1/2 Q_p`, for the
/// velocity relative to the flow `u - u_inf(x)` (the flow held at the start of the step, which adds
/// `u_inf h` to the displacement).
/// The new velocity and the displacement `int y dt` are drawn from their exact joint Gaussian:
/// `Var y' = kT (1 - e^2)`, `Var Y = (2 kT / lambda^2) [lambda h - 2 (1 - e) + (1 - e^2)/2]`,
/// `Cov = kT (1 - e)^2 / lambda`, `e = exp(-lambda h)`.
///
/// With a near-field model and `kT > 0` the frozen step misses the mean force `-kT d_k R_ij C_kj(s)` that
/// the change of `R` along the path exerts inside the step, `C(s) = <dx(s) u(s)^T> / kT` the in-step
/// correlation of displacement and velocity (derived in the [`drift`] module docs). Its impulse over the step
/// is added as a constant force, estimated by random finite differences paired through the modes
/// ([`impulse_weight`]): for `dt >> tau` it is `kT R div M`, the overdamped drift; for `dt << tau` it
/// vanishes like `dt`.
///
/// Properties: exact equipartition, velocity autocorrelation and diffusion at any `dt` for frozen `R` and
/// forces; stable for every `dt`. Cost: a symmetric eigendecomposition per hydrodynamic update (about ten
/// Cholesky factorisations), nothing for diagonal models.
#[derive(Default)]
pub struct Exponential {
    mass: Mass,
    buf: [Vec<f64>; 8],
    /// 6N scratch for spreading the displacement to the spheres (fixed spheres only).
    sphere: Vec<f64>,
    rfd: Option<RandomFiniteDifference>,
    no_drift: bool,
}

/// Share of the overdamped drift that a frozen step of `x = lambda dt` misses in a mode of the in-step
/// correlation: `(1/dt) int_0^dt lambda C(s) ds = 1 - (1 - e^-x) / x`, with `lambda C(s) = 1 - e^(-lambda s)`
/// ([`drift`] module docs); `x / 2` for `x -> 0`, 1 for `x -> inf`.
pub fn impulse_weight(x: f64) -> f64 {
    1.0 - phi1(x)
}

/// `(1 - e^-x)/x`, accurate for small x.
fn phi1(x: f64) -> f64 {
    if x < 1e-8 {
        1.0 - 0.5 * x
    } else {
        -(-x).exp_m1() / x
    }
}

impl Integrator for Exponential {
    fn scheme(&self) -> Scheme {
        Scheme::Exponential
    }

    fn drift_method(&self) -> Option<DriftMethod> {
        Some(DriftMethod {
            description: "random finite differences, weighted per mode: two more updates per step",
            copies: 1,
            copies_factor_r: true,
        })
    }

    /// The eigenvectors, the matrix they are computed from, and the eigensolver's workspace.
    fn own_matrices(&self) -> usize {
        3
    }

    fn set_drift_correction(&mut self, on: bool) {
        self.no_drift = !on;
    }

    /// With the drift correction: the weight assumes `R` frozen for one step only, not over a run of
    /// contact sub-steps.
    fn fresh_hydrodynamics(&self) -> bool {
        self.rfd.is_some()
    }

    fn setup(&mut self, system: &System, hydro: &mut Hydrodynamics) {
        let n = system.kinematics.dofs();
        self.rfd = drift::build(!self.no_drift, system, hydro, || RandomFiniteDifference::new(system, hydro));
        self.mass = Mass::of(system);
        self.buf = std::array::from_fn(|_| vec![0.0; n]);
    }

    fn integrate(
        &mut self,
        system: &mut System,
        hydro: &mut Hydrodynamics,
        qp: &[f64],
        u_inf: &[f64],
        h: f64,
        noise: &mut Noise,
    ) -> Result<(), SchemeError> {
        let n = self.mass.len();
        hydro.modes(&self.mass).map_err(SchemeError::Other)?;
        let (lambda, v) = (hydro.mode_rates(), hydro.mode_vectors());
        let [force, y, g, xi, gd, ym, xi2, disp] = &mut self.buf;
        // velocity relative to the flow, held over the step
        let flow = !system.flow.is_zero();
        system.kinematics.velocity_of(&system.state, y);
        force.copy_from_slice(qp);
        self.mass.sqrt_solve_in_place(force);
        if flow {
            y.iter_mut().zip(u_inf).for_each(|(y, f)| *y -= f);
        }
        self.mass.sqrt_mul_in_place(y);
        // to modal coordinates and back: y = V^T x, x = V y
        let to_modes = |x: &[f64], out: &mut [f64]| match &v {
            None => out.copy_from_slice(x),
            Some(v) => {
                for k in 0..n {
                    out[k] = (0..n).map(|i| v[(i, k)] * x[i]).sum();
                }
            }
        };
        let from_modes = |x: &[f64], out: &mut [f64]| match &v {
            None => out.copy_from_slice(x),
            Some(v) => {
                for i in 0..n {
                    out[i] = (0..n).map(|k| v[(i, k)] * x[k]).sum();
                }
            }
        };
        to_modes(y, ym);
        to_modes(force, g);
        if let Some(rfd) = &mut self.rfd {
            // the impulse the frozen step misses: kT R_il d_k M_lm P_mk with
            // P = M_m^1/2 V diag(impulse_weight) V^T M_m^-1/2 = R C-bar (module docs)
            let mass = &self.mass;
            let pair = |w: &[f64], pw: &mut [f64]| {
                force.copy_from_slice(w);
                mass.sqrt_solve_in_place(force);
                to_modes(force, gd);
                for k in 0..n {
                    gd[k] *= impulse_weight(lambda[k] * h);
                }
                from_modes(gd, pw);
                mass.sqrt_mul_in_place(pw);
            };
            rfd.drift_paired(system, noise, pair, xi)?;
            hydro.resistance_mul(xi, force);
            self.mass.sqrt_solve_in_place(force);
            to_modes(force, gd);
            for k in 0..n {
                g[k] += gd[k];
            }
        }
        let kt = system.fluid.kt();
        noise.fill_normal(xi);
        noise.fill_normal(xi2);
        for k in 0..n {
            let l = lambda[k];
            let x = l * h;
            let (one_minus_e, e) = (-(-x).exp_m1(), (-x).exp());
            let p1 = phi1(x) * h; // (1 - e)/lambda
            let y0 = ym[k];
            let (y1, int_y) = if x == 0.0 {
                (y0 + g[k] * h, y0 * h + 0.5 * g[k] * h * h)
            } else {
                (y0 * e + g[k] * p1, y0 * p1 + g[k] * (h - p1) / l)
            };
            let (mut ny, mut nint) = (0.0, 0.0);
            if kt > 0.0 && x > 0.0 {
                let var_y = kt * (-(-2.0 * x).exp_m1());
                let bracket = if x < 1e-3 {
                    x.powi(3) / 3.0 - x.powi(4) / 4.0 + 7.0 * x.powi(5) / 60.0
                } else {
                    x - 2.0 * one_minus_e - 0.5 * (-2.0 * x).exp_m1()
                };
                let var_int = 2.0 * kt * bracket / (l * l);
                let cov = kt * one_minus_e * one_minus_e / l;
                // 2x2 Cholesky of [[var_y, cov], [cov, var_int]]
                let l11 = var_y.sqrt();
                let l21 = if l11 > 0.0 { cov / l11 } else { 0.0 };
                let l22 = (var_int - l21 * l21).max(0.0).sqrt();
                ny = l11 * xi[k];
                nint = l21 * xi[k] + l22 * xi2[k];
            }
            ym[k] = y1 + ny;
            disp[k] = int_y + nint;
        }
        // back: u = M_m^-1/2 V y
        from_modes(ym, y);
        from_modes(disp, xi);
        self.mass.sqrt_solve_in_place(y);
        self.mass.sqrt_solve_in_place(xi);
        if flow {
            for k in 0..n {
                y[k] += u_inf[k];
                xi[k] += u_inf[k] * h;
            }
        }
        system.kinematics.clone().spread(y, &mut system.state.velocity);
        displace_dofs(system, xi, &mut self.sphere);
        Ok(())
    }
}
