//! `filtration_limits`: `dhd study filtration` against its exact limits (docs/studies.md): interception with
//! gravity along the flow (deterministic, exact for free-draining colloids) and the Levich boundary layer of
//! diffusing point colloids at three Peclet numbers (Monte Carlo).

use super::{Check, Effort, Report};
use crate::flow::Collector;
use crate::plot::{Axes, Series, Style};
use crate::study::filtration::{run, Filtration};
use crate::study::StudyFile;
use nalgebra::Vector3;
use std::path::Path;

/// Happel's cell of porosity 0.4 around a 0.1 mm grain at 0.1 mm/s, free-draining colloids, overdamped.
fn study(dt: f64, radius: f64, density: f64, temperature: f64, extra: &str) -> Filtration {
    let text = format!(
        "[fluid]\nviscosity = 1e-3\ndensity = 1000\ntemperature = {temperature:e}\n\
         [gravity]\nacceleration = [0, 0, -9.81]\n\
         [flow]\nkind = \"happel\"\nradius = 1e-4\nporosity = 0.4\nvelocity = [0, 0, -1e-4]\n\
         [hydrodynamics]\nmodel = \"free-draining\"\n[integrator]\nscheme = \"overdamped\"\ndt = {dt:e}\nsteps = 1\n\
         [[particles]]\nposition = [0, 0, 1.1e-4]\nradius = {radius:e}\ndensity = {density:e}\n{extra}"
    );
    run(&StudyFile::parse(&text, "filtration_limits", &[]).expect("the study file"), false).expect("the study runs")
}

pub fn filtration_limits(effort: Effort, out: Option<&Path>) -> Report {
    let mut rep = Report::new("filtration_limits");
    interception_and_gravity(&mut rep, effort);
    levich(&mut rep, effort, out);
    rep
}

/// Free-draining colloids of radius 2 um (`N_R = 0.02`) settling along the flow at `u_s = N_G U`: the
/// colloid's velocity `u + u_s e` is divergence-free, so the captured flux is its inflow through the sphere
/// `a_c + a_p`, `eta_0 = (f(1 + N_R) + N_G (1 + N_R)^2) / (1 + N_G)` with Happel's `f`. Euler's first-order
/// error is extrapolated away from two steps; the rest is bounded by half the change and the bisection's 1e-4.
fn interception_and_gravity(rep: &mut Report, effort: Effort) {
    let c = Collector::happel(Vector3::zeros(), 1e-4, 0.4, Vector3::new(0.0, 0.0, -1e-4));
    let f = 2.0 * c.stream_function(&Vector3::new(1.02e-4, 0.0, 0.0)) / (1e-4 * 1e-8);
    let numbers: &[f64] = match effort {
        Effort::Quick => &[0.02],
        Effort::Full => &[0.0, 0.02, 0.2],
    };
    for &n_g in numbers {
        let density = 1000.0 + 9.0 * 1e-3 * n_g * 1e-4 / (2.0 * 4e-12 * 9.81);
        let (coarse, fine) = (study(1e-3, 2e-6, density, 0.0, ""), study(0.5e-3, 2e-6, density, 0.0, ""));
        let extrapolated = 2.0 * fine.efficiency - coarse.efficiency;
        let want = (f + n_g * 1.02f64.powi(2)) / (1.0 + n_g);
        let bound = 0.5 * (fine.efficiency - coarse.efficiency).abs() / want + 2e-4;
        rep.checks.push(Check::new(
            format!("interception, N_R = 0.02, gravity N_G = {n_g}: eta_0 (dt -> 0)"),
            want,
            extrapolated,
            bound,
            "half the first-order change of halving dt, and the bisections' 1e-4",
        ));
        rep.notes.push(format!(
            "N_G = {n_g}: eta_0 {:.6} (dt = 1 ms), {:.6} (0.5 ms), extrapolated {extrapolated:.6}, exact {want:.6}",
            coarse.efficiency, fine.efficiency
        ));
    }
}

/// Diffusing point colloids (radius 1 nm, `N_R = 1e-5`, no forces or gravity) at `N_Pe = 2 U a_c / D` set by
/// the temperature, against `3.966 A_s^(1/3) N_Pe^(-2/3)`. The tolerance: 3 standard errors of the capture
/// fraction; the asymptotic formula's own error, relative `O(N_Pe^(-1/3))`, allowed with unit coefficient;
/// and the discretisation's, both lowering the count: Euler's drift off the curved streamlines (40 U dt / a_c,
/// the coefficient measured on the interception limit) and the crossings of the capture surface missed
/// within a step (0.58 sigma / delta, sigma = sqrt(2 D dt), delta the boundary layer's thickness at the
/// equator, `levich::thickness`).
fn levich(rep: &mut Report, effort: Effort, out: Option<&Path>) {
    let runs: &[(f64, f64, usize)] = match effort {
        Effort::Quick => &[(1e4, 7e-5, 3000)],
        Effort::Full => &[(1e4, 7e-5, 16000), (1e5, 4e-5, 16000), (1e6, 2.4e-5, 40000)],
    };
    let (dt, a, mu, ac, u) = (1.95e-4, 1e-9, 1e-3, 1e-4, 1e-4);
    let (mut measured, mut theory, mut bars) = (Vec::new(), Vec::new(), Vec::new());
    for &(pe, release, n) in runs {
        let d = 2.0 * u * ac / pe;
        let temperature = d * 6.0 * std::f64::consts::PI * mu * a / crate::system::K_B;
        let extra = format!("[study]\ntrajectories = {n}\nrelease_radius = {release:e}\nseed = 17\n");
        let r = study(dt, a, 1000.0, temperature, &extra);
        let want = r.levich.expect("Brownian");
        let p = r.captured as f64 / n as f64;
        let se = r.efficiency * ((1.0 - p) / (n as f64 * p)).sqrt();
        let delta = crate::study::filtration::levich::thickness(std::f64::consts::FRAC_PI_2, r.a_s, u, ac, d);
        let discretisation = 40.0 * u * dt / ac + 0.58 * (2.0 * d * dt).sqrt() / delta;
        let tolerance = 3.0 * se / want + pe.powf(-1.0 / 3.0) + discretisation;
        rep.checks.push(Check::new(
            format!("Levich, N_Pe = {pe:.0e}: eta_0 of diffusing point colloids"),
            want,
            r.efficiency,
            tolerance,
            format!(
                "3 SE ({} of {n} captured) + N_Pe^-1/3 (the asymptote's order) + discretisation {discretisation:.1e}",
                r.captured
            ),
        ));
        rep.notes.push(format!(
            "N_Pe = {pe:.0e}: eta_0 = {:.4e} (Wilson 95 % {:.4e} .. {:.4e}), Levich {want:.4e}, ratio {:.3}",
            r.efficiency,
            r.ci_low,
            r.ci_high,
            r.efficiency / want
        ));
        measured.push((pe, r.efficiency));
        bars.push((r.ci_low, r.ci_high));
        theory.push((pe, want));
    }
    if let (Some(dir), Effort::Full) = (out, effort) {
        let axes = Axes {
            title: "Diffusing point colloids in Happel's cell (porosity 0.4)".into(),
            x_label: "Peclet number 2 U a_c / D".into(),
            y_label: "eta_0".into(),
            log_x: true,
            log_y: true,
        };
        let series = [
            Series::new("dhd study filtration (95 % interval)", measured, Style::Points).with_y_intervals(bars),
            Series::new("Levich 3.966 A_s^(1/3) Pe^(-2/3)", theory, Style::Line),
        ];
        rep.plot(dir, "filtration_levich.png", &axes, &series);
    }
}
