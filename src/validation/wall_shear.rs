//! Flows that meet a no-slip surface (docs/physics.md §10.2, §10.5): the strain coupling of a wall and of the
//! collector, every motion through the whole program.
//! - The held sphere's loads the program uses (tabulated from its own blob-shell solution) against Goldman,
//!   Cox & Brenner's (1967b) table; the stagnation load's far field against Faxen's law.
//! - A free sphere in a shear along a wall: its lag and spin against their held loads turned into motion by
//!   the exact resistance, the reflection limit `1 - (5/16) x^3` far away and the lubrication limit near.
//! - A particle a thousandth of the collector's size beside it (Stokes flow past the collector): at the
//!   equator it lags as in a shear along a wall; on the upstream axis it approaches as a sphere in the
//!   stagnation flow towards a wall does, `G* / X^A` of the flow at its centre.

use super::{Check, Effort, Report};
use crate::hydro::wall::near::exact_resistance;
use crate::hydro::wall::shear::{held, GOLDMAN_COX_BRENNER as GCB};
use crate::hydro::wall::sphere_plane::exact;
use crate::plot::{Axes, Series, Style};
use crate::scene::Scene;
use nalgebra::{Matrix6, Vector6};
use std::f64::consts::PI;
use std::path::Path;

const MU: f64 = 1e-3;
const A: f64 = 1e-6;

/// Velocity and spin of a free sphere one drag-implicit step from rest (`dt = 1e10 tau`) in `flow`, with
/// `walls` (TOML) and the particle at `x`. The near field reaches 10 radii, where the wall's table ends (with
/// the default 4 the far field's `O(x^4)` mobility error, 1.4e-4 at `h = 6 a`, adds to the lag beyond).
fn free_motion(flow: &str, walls: &str, x: [f64; 3]) -> Vector6<f64> {
    let tau = 2.0 * 1000.0 * A * A / (9.0 * MU);
    let text = format!(
        "[fluid]\nviscosity = {MU:e}\n[hydrodynamics]\nmodel = \"rpy+lubrication\"\nroughness = 1e-6\nlubrication_cutoff = 10.0\n\
         [integrator]\nscheme = \"drag-implicit\"\ndt = {:e}\nsteps = 1\n[flow]\n{flow}{walls}\
         [[particles]]\nposition = [{:e}, {:e}, {:e}]\nradius = {A:e}\ndensity = 1000\n",
        1e10 * tau,
        x[0],
        x[1],
        x[2]
    );
    let mut sim = Scene::parse(&text, "validation/wall_shear", &[]).expect("wall-shear scene").simulation();
    sim.step().expect("wall-shear step");
    Vector6::from_column_slice(&sim.system.state.velocity[0..6])
}

/// `(U / (gamma h), W / (gamma / 2))` of a free sphere at `h = ha a` above a floor in the shear `gamma z e_x`.
fn in_wall_shear(ha: f64) -> (f64, f64) {
    let rate = 100.0;
    let flow =
        format!("kind = \"shear\"\nrate = {rate}\nvelocity_direction = [1, 0, 0]\ngradient_direction = [0, 0, 1]\n");
    let walls = "[[walls]]\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nhydrodynamic = true\n";
    let v = free_motion(&flow, walls, [0.0, 0.0, ha * A]);
    (v[0] / (rate * ha * A), v[4] / (rate / 2.0))
}

/// What the exact resistance makes of held loads `(F*, T*)` at `h = ha a`: the free sphere's
/// `(U / (gamma h), W / (gamma / 2))` (unit radius, viscosity and shear rate).
fn wall_answer(ha: f64, f_star: f64, t_star: f64) -> (f64, f64) {
    let r: Matrix6<f64> = exact_resistance(&exact(ha - 1.0), 1.0, 1.0);
    let held = Vector6::new(6.0 * PI * ha * f_star, 0.0, 0.0, 0.0, 4.0 * PI * t_star, 0.0);
    let v = r.try_inverse().expect("positive definite") * held;
    (v[0] / ha, v[4] / 0.5)
}

pub fn wall_shear(effort: Effort, out: Option<&Path>) -> Report {
    let mut rep = Report::new("wall_shear");
    let rows: Vec<_> = if effort == Effort::Quick { vec![GCB[1], GCB[4], GCB[7]] } else { GCB.to_vec() };
    for &(ha, f_star, t_star) in &rows {
        let h = held(ha - 1.0).expect("inside the table");
        let t_tol = if ha < 1.1 { 3.5e-3 } else { 1e-3 };
        rep.checks.push(Check::new(
            format!("h = {ha} a: held sphere's F* against Goldman, Cox & Brenner"),
            f_star,
            h.shear_force,
            1e-3,
            "the blob shells' stated accuracy (physics.md §10.2)",
        ));
        rep.checks.push(Check::new(
            format!("h = {ha} a: held sphere's T* against Goldman, Cox & Brenner"),
            t_star,
            h.shear_torque,
            t_tol,
            "the 2562-blob shell's stated accuracy (physics.md §10.2)",
        ));
    }
    // the stagnation load far away: Faxen's law with the wall's reflections of the force (Brenner's X^A),
    // error the stresslet's reflection, O(x^3) (coefficient -2.1 measured at 30 a)
    for ha in [10.0, 5.0] {
        let x: f64 = 1.0 / ha;
        let want = (1.0 + x * x / 3.0) * exact(ha - 1.0).xa;
        rep.checks.push(Check::new(
            format!("h = {ha} a: held sphere's stagnation load against Faxen's (1 + x^2/3) X^A(h)"),
            want,
            held(ha - 1.0).expect("inside the table").stagnation_force,
            3.0 * x.powi(3) / want,
            "the stresslet's reflection, O(x^3)",
        ));
    }
    // a free sphere: the program against GCB's loads turned into motion by the exact resistance
    // (gap, U, W of dhd, and of GCB's loads)
    let mut lag = Vec::new();
    for &(ha, f_star, t_star) in rows.iter().filter(|r| r.0 > 1.0) {
        let (u, w) = in_wall_shear(ha);
        let (u_want, w_want) = wall_answer(ha, f_star, t_star);
        lag.push((ha - 1.0, u, w, u_want, w_want));
        for (name, got, want) in [("U / (gamma h)", u, u_want), ("W / (gamma / 2)", w, w_want)] {
            rep.checks.push(Check::new(
                format!("h = {ha} a: free sphere's {name} against GCB's loads and the exact resistance"),
                want,
                got,
                4e-3 / want,
                "the table's accuracy carried through R^-1 (4e-3 of gamma h, gamma / 2)",
            ));
        }
    }
    for ha in [6.0, 10.0] {
        let x: f64 = 1.0 / ha;
        rep.checks.push(Check::new(
            format!("h = {ha} a: free sphere's lag against the reflections' 1 - (5/16) x^3"),
            1.0 - 5.0 / 16.0 * x.powi(3),
            in_wall_shear(ha).0,
            x.powi(5),
            "O(x^5)",
        ));
    }
    for xi in [1e-5, 1e-4] {
        let l = -f64::ln(xi);
        rep.checks.push(Check::new(
            format!("gap {xi:e} a: free sphere's lag against the lubrication limit 0.7431 / (0.4939 - 0.2 ln xi)"),
            0.7431 / (0.4939 + 0.2 * l),
            in_wall_shear(1.0 + xi).0,
            0.2 / (l * l) + 5e-4,
            "the asymptote's next order 0.2 / ln(xi)^2 and the table",
        ));
    }
    collector_checks(&mut rep);
    if let Some(dir) = out {
        let curve: Vec<(f64, (f64, f64))> =
            (0..=40).map(|k| 10f64.powf(-4.0 + 5.0 * k as f64 / 40.0)).map(|g| (g, in_wall_shear(1.0 + g))).collect();
        let series = [
            Series::new("U / (gamma h), dhd", curve.iter().map(|c| (c.0, c.1 .0)).collect(), Style::Line),
            Series::new("W / (gamma / 2), dhd", curve.iter().map(|c| (c.0, c.1 .1)).collect(), Style::Dashed),
            Series::new("U / (gamma h), GCB's held loads", lag.iter().map(|r| (r.0, r.3)).collect(), Style::Points),
            Series::new("W / (gamma / 2), GCB's held loads", lag.iter().map(|r| (r.0, r.4)).collect(), Style::Points),
        ];
        let axes = Axes {
            title: "A free sphere in a shear along a wall (rpy+lubrication)".into(),
            x_label: "gap / a".into(),
            y_label: "motion / the flow's at the centre".into(),
            log_x: true,
            log_y: false,
        };
        rep.plot(dir, "wall_shear.png", &axes, &series);
    }
    rep
}

/// A particle of radius `a` beside a collector 1000 times larger in Stokes flow past it (speed 1 mm/s along
/// `-z`): at the equator against the wall's shear answer, on the upstream axis against the wall's stagnation
/// answer `G* / X^A`; tolerance the table's and the curvature's `O(a / a_c)`.
fn collector_checks(rep: &mut Report) {
    let (ac, u0) = (1e3 * A, 1e-3);
    let flow = format!("kind = \"sphere\"\nradius = {ac:e}\nvelocity = [0, 0, {:e}]\n", -u0);
    // Stokes flow past a sphere: u_theta = -U sin(theta) B(r), u_r = U cos(theta) A(r)
    let b = |r: f64| 1.0 - 0.75 / r - 0.25 / r.powi(3);
    let a_r = |r: f64| 1.0 - 1.5 / r + 0.5 / r.powi(3);
    for (ha, f_star, t_star) in [GCB[5], GCB[3]] {
        let x = ac + A * ha;
        let v = free_motion(&flow, "", [x, 0.0, 0.0]);
        let (want, _) = wall_answer(ha, f_star, t_star);
        rep.checks.push(Check::new(
            format!("collector 1000 a, equator, h = {ha} a: lag against the wall's in shear"),
            want,
            v[2] / (-u0 * b(x / ac)),
            (4e-3 + 3e-3) / want,
            "the table's 4e-3 and the curvature's 3 a / a_c",
        ));
    }
    for xi in [0.01, 0.1, 0.5] {
        let z = ac + A * (1.0 + xi);
        let v = free_motion(&flow, "", [0.0, 0.0, z]);
        // upstream of the collector the flow comes down the axis: u_z = -U A(r)
        let approach = v[2] / (-u0 * a_r(z / ac));
        let want = held(xi).expect("inside the table").stagnation_force / exact(xi).xa;
        rep.checks.push(Check::new(
            format!("collector 1000 a, upstream axis, gap {xi} a: approach against the wall's G* / X^A"),
            want,
            approach,
            3.5e-3,
            "the curvature's 3 a / a_c and the curved wall's 0.2 a / a_c (physics.md §10.5); G* is the program's",
        ));
    }
}
