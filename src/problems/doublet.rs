//! The settling unequal doublet: a deterministic problem whose `R` changes along the trajectory, shared by
//! `dhd chart` (accuracy against cost) and the `deterministic_limit` validation case (order of convergence).

use crate::integrate::Scheme;
use crate::scene::Scene;

/// Viscosity of the doublet's fluid, Pa s.
const MU: f64 = 1e-3;

/// The settling unequal doublet shared by `dhd chart` and the `deterministic_limit` case: glass spheres
/// of 10 and 6 um (RPY, kT = 0), the large one overtaking the small one so that `R` changes, run for
/// `taus` relaxation times of the large sphere at `dt = tau / per_tau`. Returns the scene, the steps and dt.
pub fn doublet_scene(scheme: Scheme, per_tau: f64, taus: f64) -> (Scene, u64, f64) {
    let (a, rho) = (1e-5, 2500.0);
    let tau = 2.0 * rho * a * a / (9.0 * MU);
    let dt = tau / per_tau;
    let steps = (taus * per_tau).round().max(1.0) as u64;
    let text = format!(
        "[fluid]\nviscosity = {MU:e}\ndensity = 1000.0\n[gravity]\nacceleration = [0.0, 0.0, -9.81]\n[hydrodynamics]\nmodel = \"rpy\"\n\
         [integrator]\nscheme = \"{scheme}\"\ndt = {dt:e}\nsteps = {steps}\n\
         [[particles]]\nposition = [0.0, 0.0, 0.0]\nradius = {a:e}\ndensity = {rho}\n\
         [[particles]]\nposition = [3.0e-5, 0.0, 1.0e-5]\nradius = {:e}\ndensity = {rho}\n",
        0.6 * a
    );
    (Scene::parse(&text, "doublet", &[]).expect("doublet scene"), steps, dt)
}
