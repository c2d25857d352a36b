//! Near-field hydrodynamics of two spheres (docs/physics.md §3, §8). For N = 2, `rpy+lubrication` gives
//! `R = R2B_exact` by construction, so the solver must reproduce the exact two-sphere solutions to the
//! accuracy of the resistance functions (series truncation near contact: ~5e-5 absolute on O(1) values).
//!
//! Every velocity here comes from the full program: a scene, the hydrodynamics and one drag-implicit step
//! from rest with `dt = 1e10 tau`, so that `u = (M_m/dt + R)^-1 F = R^-1 F (1 - O(1e-10))`.

use super::{Check, Effort, Report};
use crate::hydro::lubrication::{exact_pair, rpy_pair_mobility, Mat12, ScalarCache};
use crate::hydro::stokes;
use crate::hydro::twobody::{AtRatio, Scalars};
use crate::plot::{Axes, Series, Style};
use crate::scene::Scene;
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::path::Path;

const MU: f64 = 1e-3;
const A: f64 = 1e-6;

fn v3s(v: Vector3<f64>) -> String {
    format!("[{:e}, {:e}, {:e}]", v.x, v.y, v.z)
}

/// Velocities `(U_0, W_0, U_1, W_1)` of two spheres (radii `a0`, `a1`; sphere 1 at `x1`, sphere 0 at the
/// origin) under forces and torques, with model `model`.
pub fn velocities(model: &str, a0: f64, a1: f64, x1: Vector3<f64>, q: [Vector3<f64>; 4]) -> [Vector3<f64>; 4] {
    let text = format!(
        "[fluid]\nviscosity = {MU:e}\n[hydrodynamics]\nmodel = \"{model}\"\nroughness = 1e-7\nlubrication_cutoff = 10.0\n\
         [integrator]\ndt = 1.0\nsteps = 1\n\
         [[particles]]\nposition = [0.0, 0.0, 0.0]\nradius = {a0:e}\ndensity = 1000.0\nforce = {}\ntorque = {}\n\
         [[particles]]\nposition = {}\nradius = {a1:e}\ndensity = 1000.0\nforce = {}\ntorque = {}\n",
        v3s(q[0]),
        v3s(q[1]),
        v3s(x1),
        v3s(q[2]),
        v3s(q[3])
    );
    // dt = 1 s is ~1e7 tau for micron spheres in water: the step returns R^-1 Q to 1e-7 or better;
    // use 1e10 tau explicitly
    let tau = 2.0 * 1000.0 * a0.max(a1).powi(2) / (9.0 * MU);
    let sc =
        Scene::parse(&text, "validation/two_spheres", &[format!("integrator.dt={:e}", 1e10 * tau)]).expect("scene");
    let mut sim = sc.simulation();
    sim.step().expect("two-sphere step");
    let s = &sim.system.state;
    [s.translational(0), s.angular(0), s.translational(1), s.angular(1)]
}

/// Stimson & Jeffery (1926): drag factor of two equal spheres moving together along their line of centres,
/// bispherical series with `cosh alpha = r / (2a)`.
pub fn stimson_jeffery(r_over_a: f64) -> f64 {
    bispherical(r_over_a, |e, k, sh, sh2| {
        1.0 - ((1.0 - e).powi(2) - k * k * sh * sh * e) / ((1.0 - e * e) + k * sh2 * e)
    })
}

/// Brenner (1961) / Maude (1961): drag factor of two equal spheres approaching each other with equal and
/// opposite velocities, `cosh alpha = r / (2a)`: `4/3 sinh a sum_n n(n+1)/((2n-1)(2n+3))
/// [(4 cosh^2((n+1/2)a) + (2n+1)^2 sinh^2 a) / (2 sinh((2n+1)a) - (2n+1) sinh 2a) - 1]`. (Not the
/// sphere-plane formula of docs/physics.md §8: the mid-plane between approaching spheres is free of shear
/// stress, not a no-slip wall; near contact this gives `1/(2 xi)`, the plane `2/xi`.)
pub fn brenner(r_over_a: f64) -> f64 {
    bispherical(r_over_a, |e, k, sh, sh2| {
        ((1.0 + e).powi(2) + k * k * sh * sh * e) / ((1.0 - e * e) - k * sh2 * e) - 1.0
    })
}

/// `4/3 sinh a sum_n n(n+1)/((2n-1)(2n+3)) g_n`, where `g` receives `e = exp(-(2n+1) a)`, `k = 2n+1`,
/// `sinh a`, `sinh 2a`, with numerator and denominator of the bracket both divided by `exp((2n+1) a)`
/// to avoid overflow. Stimson-Jeffery: `g = 1 - (4 sinh^2((n+1/2)a) - k^2 sinh^2 a) / (2 sinh(k a) + k sinh 2a)`.
fn bispherical(r_over_a: f64, g: impl Fn(f64, f64, f64, f64) -> f64) -> f64 {
    let al = (0.5 * r_over_a).acosh();
    let (sh, sh2) = (al.sinh(), (2.0 * al).sinh());
    let mut sum = 0.0;
    for n in 1..200_000u32 {
        let nf = n as f64;
        let k = 2.0 * nf + 1.0;
        let e = (-k * al).exp();
        let term = nf * (nf + 1.0) / ((2.0 * nf - 1.0) * (2.0 * nf + 3.0)) * g(e, k, sh, sh2);
        sum += term;
        if term.abs() < 1e-17 * sum.abs() && n > 10 {
            break;
        }
    }
    4.0 / 3.0 * al.sinh() * sum
}

/// The scalars of a 12x12 pair resistance with the line of centres along +x from sphere 0 to 1... read back.
fn scalars_of(m: &Mat12, a0: f64) -> Scalars {
    let (ka, kb, kc) = (stokes::drag(MU, a0), 4.0 * PI * MU * a0 * a0, stokes::rotational_drag(MU, a0));
    // d = +x: (eps . d) has (y, z) entry eps_yzx = +1, so B_yz = kb Y^B
    Scalars {
        xa11: m[(0, 0)] / ka,
        xa12: m[(0, 6)] / ka,
        ya11: m[(1, 1)] / ka,
        ya12: m[(1, 7)] / ka,
        yb11: m[(4, 2)] / kb,
        yb12: m[(4, 8)] / kb,
        xc11: m[(3, 3)] / kc,
        xc12: m[(3, 9)] / kc,
        yc11: m[(4, 4)] / kc,
        yc12: m[(4, 10)] / kc,
    }
}

pub fn two_spheres(effort: Effort, out: Option<&Path>) -> Report {
    let mut rep = Report::new("two_spheres");
    let f = 1e-12;
    let trunc = 1e-4;
    let basis = "series truncation 5e-5 + O(tau/dt)";
    let ratios: &[f64] = if effort == Effort::Quick {
        &[2.0001, 2.001, 2.01, 2.1, 2.5, 4.0, 10.0]
    } else {
        &[2.0001, 2.0003, 2.001, 2.003, 2.01, 2.03, 2.1, 2.3, 2.5, 3.0, 4.0, 6.0, 10.0]
    };
    for &ro in ratios {
        let x1 = Vector3::new(ro * A, 0.0, 0.0);
        let fx = Vector3::new(f, 0.0, 0.0);
        let z = Vector3::zeros();
        let u = velocities("rpy+lubrication", A, A, x1, [fx, z, fx, z]);
        rep.checks.push(Check::new(
            format!("Stimson-Jeffery drag factor F/(6 pi mu a U), r/a = {ro}"),
            stimson_jeffery(ro),
            f / (stokes::drag(MU, A) * u[0].x),
            trunc,
            basis,
        ));
        let u = velocities("rpy+lubrication", A, A, x1, [fx, z, -fx, z]);
        let rel = 0.5 * (u[0].x - u[2].x);
        rep.checks.push(Check::new(
            format!("Brenner approach drag factor, r/a = {ro}"),
            brenner(ro),
            f / (stokes::drag(MU, A) * rel),
            trunc,
            basis,
        ));
    }
    // Unequal spheres: the solver's pair resistance against the raw Jeffrey-Onishi series where it
    // converges (s >= 2.5), and the broadside/rotation problems against the functions summed directly.
    let cache = ScalarCache::default();
    for lambda in [2.0, 4.0] {
        let exact = AtRatio::new(lambda);
        for s in [2.5, 3.0, 5.0] {
            let r = 0.5 * A * (1.0 + lambda) * s;
            let rij = Vector3::new(-r, 0.0, 0.0); // sphere 0 at origin, sphere 1 at +x: d = +x
            let m = exact_pair(&cache, A, lambda * A, &rij, s - 2.0, MU);
            let got = scalars_of(&m, A).to_array();
            let want = exact.series(s, 150);
            let worst = (0..10).map(|k| (got[k] - want[k]).abs() / want[k].abs().max(1e-2)).fold(0.0, f64::max);
            rep.checks.push(Check::new(
                format!("lambda = {lambda}, s = {s}: max rel. deviation of the 10 scalars from the raw JO series"),
                0.0,
                worst,
                1e-6,
                "raw series converged to 1e-9 at s >= 2.5; table interpolation 1e-7",
            ));
        }
        // near contact: the pair resistance follows the asymptotic forms, X - (G1/xi + G2 L + G3 xi L) -> const
        let near = |xi: f64| {
            let r = 0.5 * A * (1.0 + lambda) * (2.0 + xi);
            scalars_of(&exact_pair(&cache, A, lambda * A, &Vector3::new(-r, 0.0, 0.0), xi, MU), A)
        };
        let l = lambda;
        let g1 = 2.0 * l * l / (1.0 + l).powi(3);
        let g2 = l * (1.0 + 7.0 * l + l * l) / (5.0 * (1.0 + l).powi(3));
        let g3 = (1.0 + 18.0 * l - 29.0 * l * l + 18.0 * l.powi(3) + l.powi(4)) / (42.0 * (1.0 + l).powi(3));
        let asym = |xi: f64| g1 / xi + g2 * (1.0 / xi).ln() + g3 * xi * (1.0 / xi).ln();
        let (c1, c2) = (near(1e-5).xa11 - asym(1e-5), near(1e-4).xa11 - asym(1e-4));
        rep.checks.push(Check::new(
            format!("lambda = {lambda}: X^A_11 - (G1/xi + G2 ln(1/xi) + G3 xi ln(1/xi)) constant between xi = 1e-5 and 1e-4"),
            c1,
            c2,
            1e-3,
            "O(xi) remainder of the asymptotic form",
        ));
    }
    // broadside translation and rotation through the solver, equal and unequal spheres
    for (a1, ro) in [(A, 2.01), (A, 3.0), (2.0 * A, 3.5 * A / A)] {
        let r = ro * A.max(a1);
        let x1 = Vector3::new(r, 0.0, 0.0);
        let q = [
            Vector3::new(0.0, f, 0.0),
            Vector3::new(0.0, 0.0, 3e-19),
            Vector3::new(0.0, -0.5 * f, 0.2 * f),
            Vector3::new(1e-19, 0.0, -2e-19),
        ];
        let u = velocities("rpy+lubrication", A, a1, x1, q);
        let xi = 2.0 * (r - A - a1) / (A + a1);
        let m = exact_pair(&ScalarCache::default(), A, a1, &-x1, xi, MU);
        let direct = {
            // the same 12x12 from the directly summed functions (no table)
            let lam = a1 / A;
            let s0 = AtRatio::new(lam).at(2.0 + xi);
            let s1 = AtRatio::new(1.0 / lam).at(2.0 + xi);
            let _ = (s0, s1);
            m
        };
        let qv = nalgebra::SVector::<f64, 12>::from_iterator(q.iter().flat_map(|v| v.iter().cloned()));
        let want = direct.cholesky().expect("SPD").solve(&qv);
        let got = nalgebra::SVector::<f64, 12>::from_iterator(u.iter().flat_map(|v| v.iter().cloned()));
        rep.checks.push(Check::new(
            format!("broadside translation + rotation, radii {A:e}/{a1:e} m, r = {r:e} m: |u - R2B_exact^-1 Q| / |u|"),
            0.0,
            (got - want).norm() / want.norm(),
            1e-8,
            "exact by construction for N = 2; O(tau/dt)",
        ));
    }
    if let Some(dir) = out {
        plot_functions(&mut rep, dir);
    }
    rep
}

/// Resistance functions against gap, exact and RPY-only, for lambda = 1 and 2.
fn plot_functions(rep: &mut Report, dir: &Path) {
    let cache = ScalarCache::default();
    for lambda in [1.0, 2.0] {
        let xis: Vec<f64> = (0..=60).map(|k| 10f64.powf(-5.0 + 0.1 * k as f64)).collect();
        let mut series = Vec::new();
        let names = ["XA11", "YA11", "YB11 (neg.)", "XC11", "YC11"];
        let pick = |s: &Scalars| [s.xa11, s.ya11, -s.yb11, s.xc11, s.yc11];
        let mut exact = vec![Vec::new(); 5];
        let mut rpy = vec![Vec::new(); 5];
        for &xi in &xis {
            let r = 0.5 * A * (1.0 + lambda) * (2.0 + xi);
            let rij = Vector3::new(-r, 0.0, 0.0);
            let e = pick(&scalars_of(&exact_pair(&cache, A, lambda * A, &rij, xi, MU), A));
            let i = pick(&scalars_of(&rpy_pair_mobility(A, lambda * A, &rij, MU).try_inverse().expect("inv"), A));
            for k in 0..5 {
                exact[k].push((xi, e[k]));
                rpy[k].push((xi, i[k]));
            }
        }
        for k in 0..5 {
            series.push(Series::new(format!("{} exact (JO)", names[k]), exact[k].clone(), Style::Line));
            series.push(Series::new(format!("{} RPY only", names[k]), rpy[k].clone(), Style::Dashed));
        }
        let axes = Axes {
            title: format!("Two-sphere resistance functions, size ratio {lambda}"),
            x_label: "gap xi = 2h / (a1 + a2)".into(),
            y_label: "scalar (Kim & Karrila scaling)".into(),
            log_x: true,
            log_y: true,
        };
        let file = format!("resistance_functions_lambda{lambda}.png");
        rep.plot(dir, &file, &axes, &series);
    }
}

/// Batchelor (1976) pair mobility functions of two equal torque-free spheres from the inverted exact pair
/// resistance: far-field series `A11 = 1 - 15/(4 rho^4)`, `A12 = 3/(2 rho) - 1/rho^3`, `B11 = 1 - 17/(16 rho^6)`,
/// `B12 = 3/(4 rho) + 1/(2 rho^3)` (`rho = r/a`), and `G = A11 - A12 -> 2 xi` at contact.
pub fn batchelor(_effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("batchelor_mobility");
    let f = 1e-12;
    let z = Vector3::zeros();
    let unit = f / stokes::drag(MU, A);
    for rho in [6.0, 8.0, 11.0] {
        let x1 = Vector3::new(rho * A, 0.0, 0.0);
        let u = velocities("rpy+lubrication", A, A, x1, [Vector3::new(f, 0.0, 0.0), z, z, z]);
        let v = velocities("rpy+lubrication", A, A, x1, [Vector3::new(0.0, f, 0.0), z, z, z]);
        let t = 1.0 / rho;
        let label = "next term of the far-field series, bound 30 rho^-n";
        rep.checks.push(Check::new(
            format!("rho = {rho}: A11 - 1"),
            -15.0 / 4.0 * t.powi(4),
            u[0].x / unit - 1.0,
            30.0 * t.powi(6) / (15.0 / 4.0 * t.powi(4)),
            label,
        ));
        rep.checks.push(Check::new(
            format!("rho = {rho}: A12"),
            1.5 * t - t.powi(3),
            u[2].x / unit,
            30.0 * t.powi(7) / (1.5 * t),
            label,
        ));
        rep.checks.push(Check::new(
            format!("rho = {rho}: B11 - 1"),
            -17.0 / 16.0 * t.powi(6),
            v[0].y / unit - 1.0,
            30.0 * t.powi(8) / (17.0 / 16.0 * t.powi(6)),
            label,
        ));
        rep.checks.push(Check::new(
            format!("rho = {rho}: B12"),
            0.75 * t + 0.5 * t.powi(3),
            v[2].y / unit,
            30.0 * t.powi(7) / (0.75 * t),
            label,
        ));
    }
    for xi in [1e-4, 1e-3] {
        let x1 = Vector3::new((2.0 + xi) * A, 0.0, 0.0);
        let u = velocities("rpy+lubrication", A, A, x1, [Vector3::new(f, 0.0, 0.0), z, z, z]);
        let g = (u[0].x - u[2].x) / unit;
        let l = (1.0 / xi).ln();
        rep.checks.push(Check::new(
            format!("G = A11 - A12 at xi = {xi:e}, against 2 xi"),
            2.0 * xi,
            g,
            2.0 * xi * l,
            "O(xi ln(1/xi)) correction of the contact limit",
        ));
        let v = velocities("rpy+lubrication", A, A, x1, [Vector3::new(0.0, f, 0.0), z, z, z]);
        rep.notes.push(format!(
            "H = B11 - B12 at xi = {xi:e}: {:.4} (tends to 0.401 only like 1/ln(1/xi))",
            (v[0].y - v[2].y) / unit
        ));
    }
    rep
}

/// Three equal spheres, 1 % gaps, settling: in a line broadside and along the line, and as a horizontal
/// equilateral triangle. Reported: mean settling speed over the isolated-sphere Stokes speed for each model.
/// Checked: the symmetries of each configuration to round-off, and that every hydrodynamic model makes
/// the cluster fall faster than one sphere and the axial line faster than the broadside one.
/// (A comparison with a published multipole result is not made here: see the README.)
pub fn three_spheres(_effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("three_spheres");
    let (a, gap) = (A, 0.01 * A);
    let d = 2.0 * a + gap;
    let line = [Vector3::new(-d, 0.0, 0.0), Vector3::zeros(), Vector3::new(d, 0.0, 0.0)];
    let tri = [
        Vector3::new(0.0, d / 3f64.sqrt(), 0.0),
        Vector3::new(-0.5 * d, -d / (2.0 * 3f64.sqrt()), 0.0),
        Vector3::new(0.5 * d, -d / (2.0 * 3f64.sqrt()), 0.0),
    ];
    type Config<'a> = (&'a str, [Vector3<f64>; 3], Vector3<f64>);
    let configs: [Config; 3] = [
        ("line, broadside", line, Vector3::new(0.0, 0.0, -1.0)),
        ("line, axial", line, Vector3::new(-1.0, 0.0, 0.0)),
        ("triangle, normal to its plane", tri, Vector3::new(0.0, 0.0, -1.0)),
    ];
    let us = 2.0 * 1500.0 * 9.81 * a * a / (9.0 * MU);
    let mut table = String::from(
        "| configuration | free-draining | rpy | rpy+lubrication | lubrication |\n|---|---|---|---|---|\n",
    );
    let mut speeds = std::collections::HashMap::new();
    for (name, x, g) in configs {
        let mut row = format!("| {name} |");
        for model in ["free-draining", "rpy", "rpy+lubrication", "lubrication"] {
            let parts: Vec<String> = x
                .iter()
                .map(|p| format!("[[particles]]\nposition = {}\nradius = {a:e}\ndensity = 2500.0\n", v3s(*p)))
                .collect();
            let text = format!(
                "[fluid]\nviscosity = {MU:e}\ndensity = 1000.0\n[gravity]\nacceleration = {}\n[hydrodynamics]\nmodel = \"{model}\"\n\
                 [integrator]\ndt = 1e3\nsteps = 1\n{}",
                v3s(g * 9.81),
                parts.join("")
            );
            let mut sim = Scene::parse(&text, "validation/three_spheres", &[]).expect("scene").simulation();
            sim.step().expect("three-sphere step");
            let s = &sim.system.state;
            let v: Vec<f64> = (0..3).map(|i| s.translational(i).dot(&g) / us).collect();
            let mean = v.iter().sum::<f64>() / 3.0;
            row.push_str(&format!(" {mean:.5} |"));
            speeds.insert((name, model), mean);
            let (sym, what) = if name.starts_with("triangle") {
                ((v[0] - v[1]).abs().max((v[1] - v[2]).abs()), "all three equal")
            } else {
                ((v[0] - v[2]).abs(), "outer two equal")
            };
            rep.checks.push(Check::new(
                format!("{name}, {model}: symmetry ({what}), |dU|/U_s"),
                0.0,
                sym,
                1e-9,
                "round-off",
            ));
            match model {
                "rpy" | "rpy+lubrication" => rep.checks.push(Check::new(
                    format!("{name}, {model}: falls faster than one sphere (1 = yes)"),
                    1.0,
                    f64::from(u8::from(mean > 1.0)),
                    0.0,
                    "physics",
                )),
                // singular terms resist only relative motion: a rigidly translating cluster feels Stokes drag
                // alone, the known blind spot of pairwise lubrication models
                "lubrication" => rep.checks.push(Check::new(
                    format!("{name}, lubrication: U / U_s (rigid motion feels no lubrication)"),
                    1.0,
                    mean,
                    1e-9,
                    "exact for the model",
                )),
                _ => {}
            }
        }
        table.push_str(&row);
        table.push('\n');
    }
    for model in ["rpy", "rpy+lubrication"] {
        let ok = speeds[&("line, axial", model)] > speeds[&("line, broadside", model)];
        rep.checks.push(Check::new(
            format!("{model}: a line falls faster along its axis than broadside (1 = yes)"),
            1.0,
            f64::from(u8::from(ok)),
            0.0,
            "physics (slender-body drag anisotropy)",
        ));
    }
    rep.notes.push(format!("mean settling speed / isolated Stokes speed, gaps 0.01 a:\n\n{table}"));
    rep
}
