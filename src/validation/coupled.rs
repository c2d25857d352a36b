//! `coupled_diffusion`: two Brownian spheres (radii 2 um and 1 um, 6 um apart) with RPY hydrodynamics.
//! Over `t` with `tau << t << r^2 / D` the displacement covariance is `2 kT M t` (docs/physics.md §1; the
//! inertial offset `-2 kT M M_m M` is 1e-4 of it here, the drift of the configuration second order):
//! the cross-correlation `<dx_0 dx_1^T>` measures the pair mobility `M_01` of §2 directly.

use super::{scene, simulation, Check, Effort, Report};
use crate::hydro::stokes;
use crate::problems::stats::mean_se;
use crate::system::K_B;
use std::f64::consts::PI;
use std::path::Path;

pub fn coupled_diffusion(effort: Effort, _out: Option<&Path>) -> Report {
    coupled(effort, "dense")
}

/// The same with the matrix-free far field (`hydrodynamics.solver = "iterative"`, docs/methods.md, "Large
/// N"): the drag-implicit shifted solve by CG and the Brownian force `C xi` by Lanczos, whose covariance must
/// be the dense one's.
pub fn coupled_diffusion_iterative(effort: Effort, _out: Option<&Path>) -> Report {
    coupled(effort, "iterative")
}

fn coupled(effort: Effort, solver: &str) -> Report {
    let mut rep = Report::new(if solver == "dense" { "coupled_diffusion" } else { "coupled_diffusion_iterative" });
    let samples = if effort == Effort::Quick { 40_000 } else { 400_000 };
    let (dt, steps) = (1e-3, 10usize);
    let t = dt * steps as f64;
    let sets = [
        "fluid.temperature=298.15".into(),
        format!("integrator.dt={dt:e}"),
        format!("hydrodynamics.solver=\"{solver}\""),
    ];
    let sc = scene("pair", &sets);
    let mut sim = simulation(&sc);
    let start = sim.system.state.clone();
    let (mut xx, mut yy, mut s0, mut s1) = (vec![], vec![], vec![], vec![]);
    for _ in 0..samples {
        sim.system.state = start.clone();
        for _ in 0..steps {
            sim.step().expect("pair step");
        }
        let d0 = sim.system.state.positions[0] - start.positions[0];
        let d1 = sim.system.state.positions[1] - start.positions[1];
        xx.push(d0.x * d1.x);
        yy.push(0.5 * (d0.y * d1.y + d0.z * d1.z));
        s0.push(d0.norm_squared() / 3.0);
        s1.push(d1.norm_squared() / 3.0);
    }
    let kt = K_B * 298.15;
    let mu = sc.fluid.viscosity;
    let (a0, a1) = (sc.particles[0].radius, sc.particles[1].radius);
    let r = sc.particles[1].position[0] - sc.particles[0].position[0];
    let s = (a0 * a0 + a1 * a1) / (r * r);
    let m_par = (2.0 - 2.0 * s / 3.0) / (8.0 * PI * mu * r);
    let m_perp = (1.0 + s / 3.0) / (8.0 * PI * mu * r);
    let label = format!("{samples} independent samples of t = {t} s");
    for (name, data, m) in [
        ("<dx_0 dx_1> along the line of centres, m^2", &xx, m_par),
        ("<dy_0 dy_1> across it (y and z averaged), m^2", &yy, m_perp),
        ("<dx_0^2> per axis, m^2", &s0, 1.0 / stokes::drag(mu, a0)),
        ("<dx_1^2> per axis, m^2", &s1, 1.0 / stokes::drag(mu, a1)),
    ] {
        let (mean, se) = mean_se(data);
        rep.checks.push(Check::within_se(name, 2.0 * kt * m * t, mean, se, 3.0, &label));
    }
    rep.notes.push(format!(
        "pair r = {r:e} m, radii {a0:e} and {a1:e} m; RPY cross mobilities M_par = {m_par:.4e}, M_perp = {m_perp:.4e} m/(N s); solver {solver}"
    ));
    rep
}
