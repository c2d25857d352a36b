//! Contact validation (docs/physics.md §6, §6.1): Hertz impacts, viscoelastic restitution, friction regimes,
//! invisibility of sub-stepping, and Newton's third law. Dry spheres (`hydrodynamics.model = "none"`).

use super::{Check, Effort, Report};
use crate::scene::Scene;
use crate::simulation::Simulation;
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::path::Path;

const A: f64 = 1e-3;
const RHO: f64 = 2750.0;
const Y: f64 = 4.0e7;
const NU: f64 = 0.4;

fn mass() -> f64 {
    4.0 / 3.0 * PI * A.powi(3) * RHO
}

/// E* of two identical materials, `Y / (2 (1 - nu^2))` (§6).
fn e_star() -> f64 {
    Y / (2.0 * (1.0 - NU * NU))
}

/// Hertz maximum overlap and duration of a head-on elastic impact (§6), with `t_c = 2.943275 xi_max / v`.
pub fn hertz(m_eff: f64, r_eff: f64, e_star: f64, v: f64) -> (f64, f64) {
    let xi = (15.0 * m_eff * v * v / (16.0 * e_star * r_eff.sqrt())).powf(0.4);
    (xi, 2.943275 * xi / v)
}

/// Restitution of `xi'' = -rho (xi^3/2 + A xi^1/2 xi')`, force clamped at zero (§6.1), by RK4 with
/// `t_c / 20000` steps until the force vanishes after maximum compression: the independent reference.
pub fn restitution_ode(rho: f64, damping: f64, v: f64, t_c: f64) -> f64 {
    let acc = |x: f64, u: f64| if x <= 0.0 { 0.0 } else { -(rho * (x.powf(1.5) + damping * x.sqrt() * u)).max(0.0) };
    let h = t_c / 20000.0;
    let (mut x, mut u) = (0.0f64, v);
    for _ in 0..1_000_000 {
        let (k1x, k1u) = (u, acc(x, u));
        let (k2x, k2u) = (u + 0.5 * h * k1u, acc(x + 0.5 * h * k1x, u + 0.5 * h * k1u));
        let (k3x, k3u) = (u + 0.5 * h * k2u, acc(x + 0.5 * h * k2x, u + 0.5 * h * k2u));
        let (k4x, k4u) = (u + h * k3u, acc(x + h * k3x, u + h * k3u));
        x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        u += h / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u);
        if u < 0.0 && (x <= 0.0 || x.powf(1.5) + damping * x.sqrt() * u <= 0.0) {
            return -u / v;
        }
    }
    f64::NAN
}

fn v3s(v: Vector3<f64>) -> String {
    format!("[{:e}, {:e}, {:e}]", v.x, v.y, v.z)
}

/// A dry scene: `bodies` = (position, velocity, angular velocity); a floor at z = 0 if `wall`.
fn scene(
    bodies: &[(Vector3<f64>, Vector3<f64>, Vector3<f64>)],
    damping: f64,
    friction: f64,
    gamma_t: f64,
    wall: bool,
    dt: f64,
) -> Simulation {
    let mut text = format!(
        "[hydrodynamics]\nmodel = \"none\"\n[integrator]\ndt = {dt:e}\nsteps = 1\n\
         [materials.grain]\nyoung = {Y:e}\npoisson = {NU}\ndamping = {damping:e}\nfriction = {friction}\ntangential_damping = {gamma_t:e}\n"
    );
    if wall {
        text.push_str("[[walls]]\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nmaterial = \"grain\"\n");
    }
    for (x, v, w) in bodies {
        text.push_str(&format!(
            "[[particles]]\nposition = {}\nradius = {A:e}\ndensity = {RHO}\nvelocity = {}\nangular_velocity = {}\nmaterial = \"grain\"\n",
            v3s(*x),
            v3s(*v),
            v3s(*w)
        ));
    }
    Scene::parse(&text, "validation/contact", &[]).expect("contact scene").simulation()
}

/// What a collision did, sampled every main step.
struct Outcome {
    duration: f64,
    max_overlap: f64,
    final_state: crate::system::State,
    momentum_drift: f64,
}

/// Runs until the bodies have separated; overlap is `overlap(state)`; contact times interpolated linearly.
fn collide(mut sim: Simulation, overlap: impl Fn(&crate::system::State) -> f64, max_steps: usize) -> Outcome {
    let p0 = momentum(&sim);
    let (mut start, mut end, mut max) = (None, None, 0.0f64);
    let mut prev = (sim.system.state.time, overlap(&sim.system.state));
    for _ in 0..max_steps {
        sim.step().expect("contact step");
        let now = (sim.system.state.time, overlap(&sim.system.state));
        max = max.max(now.1);
        if prev.1 <= 0.0 && now.1 > 0.0 && start.is_none() {
            start = Some(prev.0 + (now.0 - prev.0) * (-prev.1) / (now.1 - prev.1));
        }
        if prev.1 > 0.0 && now.1 <= 0.0 && start.is_some() {
            end = Some(prev.0 + (now.0 - prev.0) * prev.1 / (prev.1 - now.1));
            break;
        }
        prev = now;
    }
    let drift = (momentum(&sim) - p0).norm() / p0.norm().max(1e-300);
    Outcome {
        duration: end.unwrap_or(f64::NAN) - start.unwrap_or(f64::NAN),
        max_overlap: max,
        final_state: sim.system.state.clone(),
        momentum_drift: drift,
    }
}

fn momentum(sim: &Simulation) -> Vector3<f64> {
    (0..sim.system.len()).map(|i| sim.system.state.translational(i) * sim.system.particles[i].mass()).sum()
}

fn head_on(v: f64, damping: f64, dt: f64) -> Outcome {
    let gap = 0.05 * A;
    let bodies = [
        (Vector3::zeros(), Vector3::new(0.5 * v, 0.0, 0.0), Vector3::zeros()),
        (Vector3::new(2.0 * A + gap, 0.0, 0.0), Vector3::new(-0.5 * v, 0.0, 0.0), Vector3::zeros()),
    ];
    let sim = scene(&bodies, damping, 0.0, 0.0, false, dt);
    let steps = (200.0 * gap / v / dt) as usize + 2_000_000usize.min((1e4 * gap / v / dt) as usize + 100_000);
    collide(sim, |s| 2.0 * A - (s.positions[1] - s.positions[0]).norm(), steps)
}

pub fn impacts(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("contact");
    let m = mass();
    let es = e_star();
    // 1. elastic head-on: two spheres, and a sphere on a wall
    let v = 0.1;
    let (xi_pair, tc_pair) = hertz(0.5 * m, 0.5 * A, es, v);
    let o = head_on(v, 0.0, tc_pair / 400.0);
    rep.checks.push(Check::new(
        "elastic pair: contact duration, s",
        tc_pair,
        o.duration,
        0.01,
        "1 % (Hertz closed form, issue)",
    ));
    rep.checks.push(Check::new("elastic pair: maximum overlap, m", xi_pair, o.max_overlap, 0.01, "1 %"));
    let ke =
        |s: &crate::system::State| 0.5 * m * (s.translational(0).norm_squared() + s.translational(1).norm_squared());
    let ke0 = 0.5 * m * 2.0 * (0.5 * v).powi(2);
    rep.checks.push(Check::new("elastic pair: kinetic energy recovered", ke0, ke(&o.final_state), 1e-4, "1e-4"));
    rep.checks.push(Check::new(
        "pair: total momentum drift (Newton's third law)",
        0.0,
        o.momentum_drift,
        1e-13,
        "round-off",
    ));
    let (xi_w, tc_w) = hertz(m, A, es, v);
    let gap = 0.05 * A;
    let sim = scene(
        &[(Vector3::new(0.0, 0.0, A + gap), Vector3::new(0.0, 0.0, -v), Vector3::zeros())],
        0.0,
        0.0,
        0.0,
        true,
        tc_w / 400.0,
    );
    let o = collide(sim, |s| A - s.positions[0].z, 1_000_000);
    rep.checks.push(Check::new("elastic sphere on wall: contact duration, s", tc_w, o.duration, 0.01, "1 %"));
    rep.checks.push(Check::new("elastic sphere on wall: maximum overlap, m", xi_w, o.max_overlap, 0.01, "1 %"));
    rep.checks.push(Check::new(
        "elastic sphere on wall: rebound speed / impact speed",
        1.0,
        o.final_state.translational(0).z / v,
        1e-4,
        "1e-4 (energy)",
    ));
    // 2. viscoelastic restitution at four speeds over two decades, against the ODE
    let damping = 2.5e-5;
    let rho = 4.0 / 3.0 * es * (0.5 * A).sqrt() / (0.5 * m);
    let speeds: &[f64] = if effort == Effort::Quick { &[1e-3, 1e-2, 1e-1] } else { &[1e-3, 5e-3, 3e-2, 1e-1] };
    let mut last = f64::INFINITY;
    for &v in speeds {
        let (_, tc) = hertz(0.5 * m, 0.5 * A, es, v);
        let o = head_on(v, damping, tc / 400.0);
        let eps = (o.final_state.translational(1).x - o.final_state.translational(0).x) / v;
        let reference = restitution_ode(rho, damping, v, tc);
        let kappa = damping * rho.powf(0.4) * v.powf(0.2);
        rep.checks.push(Check::new(
            format!(
                "restitution at v = {v} m/s (kappa = {kappa:.3}; series 1 - C1 kappa + C2 kappa^2 = {:.4})",
                1.0 - 1.153449 * kappa + 0.798267 * kappa * kappa
            ),
            reference,
            eps,
            0.01,
            "1 % of the RK4 solution of the same clamped ODE",
        ));
        rep.checks.push(Check::new(
            format!("restitution decreases with speed up to v = {v} (1 = yes)"),
            1.0,
            f64::from(u8::from(eps < last)),
            0.0,
            "Ramirez et al. 1999",
        ));
        last = eps;
    }
    // 4. sub-stepping is invisible: main dt = 1, 10, 100 t_c
    let v = 0.03;
    let (_, tc) = hertz(0.5 * m, 0.5 * A, es, v);
    let base = restitution_ode(rho, damping, v, tc);
    for k in [1.0, 10.0, 100.0] {
        let o = head_on(v, damping, k * tc);
        let eps = (o.final_state.translational(1).x - o.final_state.translational(0).x) / v;
        rep.checks.push(Check::new(
            format!("restitution with main dt = {k} t_c (sub-stepped)"),
            base,
            eps,
            0.005,
            "0.5 % (issue)",
        ));
    }
    // 3. oblique impact on a wall with friction: sliding throughout, or rolling reached (short contact)
    let (vn, vt) = (0.05, 0.2);
    let (_, tcw) = hertz(m, A, es, vn);
    for (mu_f, regime) in [(0.05, "sliding"), (0.8, "rolling")] {
        let sim = scene(
            &[(Vector3::new(0.0, 0.0, A + gap), Vector3::new(vt, 0.0, -vn), Vector3::zeros())],
            damping,
            mu_f,
            10.0,
            true,
            tcw / 400.0,
        );
        let o = collide(sim, |s| A - s.positions[0].z, 1_000_000);
        let s = &o.final_state;
        let en = s.translational(0).z / vn;
        let (want_v, want_w) = if mu_f * (1.0 + en) * vn < 2.0 / 7.0 * vt {
            (vt - mu_f * (1.0 + en) * vn, 2.5 * mu_f * (1.0 + en) * vn / A)
        } else {
            (5.0 / 7.0 * vt, 5.0 / 7.0 * vt / A)
        };
        rep.checks.push(Check::new(
            format!("oblique, {regime} (friction {mu_f}): tangential velocity after, m/s"),
            want_v,
            s.translational(0).x,
            0.01,
            "1 % (seed eqs. 55-58, short contact)",
        ));
        rep.checks.push(Check::new(
            format!("oblique, {regime} (friction {mu_f}): spin after, rad/s"),
            want_w,
            s.angular(0).y,
            0.01,
            "1 %",
        ));
    }
    rep
}
