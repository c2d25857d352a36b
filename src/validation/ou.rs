//! `ou_process` and `stokes_einstein`: free Brownian spheres against the Ornstein-Uhlenbeck process
//! (Uhlenbeck & Ornstein 1930; Chandrasekhar 1943; docs/physics.md §1) and Stokes-Einstein.
//!
//! Discrete-time results for drag-implicit Euler (§5.2) at fixed friction `zeta`, per Cartesian
//! component, with `r = dt / tau`: the velocity obeys the AR(1) recursion `u' = a u + b xi` with
//! `a = 1 / (1 + r)` and `b^2 = 2 kT zeta dt / (m + zeta dt)^2`. Hence
//! - stationary variance `b^2 / (1 - a^2) = (kT / m) / (1 + r / 2)` (the kinetic-temperature bias);
//! - velocity autocorrelation `<u_n u_0> = Var a^n` (continuous: `(kT/m) exp(-t/tau)`);
//! - with `x_n - x_0 = dt sum_{k=1..n} u_k`, `MSD_n = dt^2 Var [n + 2 a (n (1 - a) - (1 - a^n)) / (1 - a)^2]`,
//!   whose slope is `2 dt^2 Var (1 + a) / (2 (1 - a)) = 2 (kT / zeta) dt`: long-time diffusion is exact.
//!
//! Every sphere of the free-draining ensemble is an independent sample: standard errors come from the
//! spread of per-sphere time averages.

use super::{scene, simulation, Check, Effort, Report};
use crate::hydro::stokes;
use crate::integrate::Scheme;
use crate::plot::{xy_chart, Axes, Series, Style};
use crate::problems::stats::{mean_se, Ring};
use crate::simulation::Simulation;
use crate::system::K_B;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;
use std::path::Path;

const A: f64 = 1e-6;
const RHO: f64 = 1050.0;
const MU: f64 = 1e-3;
const TEMP: f64 = 298.15;

/// Per-component stationary variance of drag-implicit, in units of kT/m.
pub fn variance_ratio(r: f64) -> f64 {
    1.0 / (1.0 + 0.5 * r)
}

/// Discrete MSD per component after `n` steps, in units of (kT/m) tau^2.
pub fn msd_discrete(r: f64, n: usize) -> f64 {
    let a = 1.0 / (1.0 + r);
    let nf = n as f64;
    r * r * variance_ratio(r) * (nf + 2.0 * a * (nf * (1.0 - a) - (1.0 - a.powi(n as i32))) / (1.0 - a).powi(2))
}

/// Continuous MSD per component at time `t = s tau`, in units of (kT/m) tau^2: `2 D [t - tau (1 - e^-s)]`.
pub fn msd_continuous(s: f64) -> f64 {
    2.0 * (s - (1.0 - (-s).exp()))
}

struct Ensemble {
    sim: Simulation,
    n: usize,
    m: f64,
    j: f64,
    kt: f64,
    tau: f64,
    tau_r: f64,
}

fn ensemble(effort: Effort, dt: f64, seed: u64) -> Ensemble {
    let count = if effort == Effort::Quick { "[6, 6, 6]" } else { "[10, 10, 10]" };
    let sc = scene(
        "ensemble",
        &[format!("integrator.dt={dt:e}"), format!("lattice.0.count={count}"), format!("integrator.seed={seed}")],
    );
    let sim = simulation(&sc);
    let n = sim.system.len();
    let m = 4.0 / 3.0 * PI * A.powi(3) * RHO;
    let j = 0.4 * m * A * A;
    Ensemble { sim, n, m, j, kt: K_B * TEMP, tau: m / stokes::drag(MU, A), tau_r: j / stokes::rotational_drag(MU, A) }
}

impl Ensemble {
    fn step(&mut self) {
        self.sim.step().expect("free-draining step");
    }
}

pub fn ou_process(effort: Effort, out: Option<&Path>) -> Report {
    let mut rep = Report::new("ou_process");
    let k = 3.5;
    rep.notes.push(format!(
        "statistical checks at {k} SE: about 30 of them, so the family-wise false-alarm rate is ~1.4 % (3 SE would be ~8 %)"
    ));
    let (window_tau, min_steps) = if effort == Effort::Quick { (300.0, 3000.0) } else { (2000.0, 20000.0) };
    let mut equi = (Vec::new(), Vec::new());
    let mut msd_series = Vec::new();
    for (idx, ratio) in [0.01, 0.1, 1.0, 10.0, 100.0].into_iter().enumerate() {
        let tau = 2.0 * RHO * A * A / (9.0 * MU);
        let mut e = ensemble(effort, ratio * tau, 200 + idx as u64);
        let dt = e.sim.dt;
        let ratio_r = dt / e.tau_r;
        let burn = ((20.0 / ratio).ceil() as usize).max(20);
        for _ in 0..burn {
            e.step();
        }
        let steps = (window_tau / ratio).max(min_steps) as usize;
        let lag_v = ((1.0 / ratio).round() as usize).max(1);
        let mut lags: Vec<usize> = [1.0, 10.0, 100.0].iter().map(|t| ((t / ratio).round() as usize).max(1)).collect();
        if *lags.last().expect("lags") < 10 {
            lags.push(10);
        }
        lags.dedup();
        let stride = lags[0];
        let mut vel: Ring<Vec<Vector3<f64>>> = Ring::new(lag_v + 1);
        let mut pos: Ring<Vec<Vector3<f64>>> = Ring::new(lags.last().expect("lags") / stride + 1);
        let n = e.n;
        let (mut et, mut er) = (vec![0.0; n], vec![0.0; n]);
        let mut vacf = (vec![0.0; n], 0usize);
        let mut msd = vec![(vec![0.0; n], 0usize); lags.len()];
        for step in 0..steps {
            e.step();
            let s = &e.sim.system.state;
            let u: Vec<Vector3<f64>> = (0..n).map(|i| s.translational(i)).collect();
            for i in 0..n {
                et[i] += e.m * u[i].norm_squared() / (3.0 * e.kt);
                er[i] += e.j * s.angular(i).norm_squared() / (3.0 * e.kt);
            }
            vel.push(u);
            if let Some(old) = vel.back(lag_v) {
                let new = vel.back(0).expect("newest");
                for i in 0..n {
                    vacf.0[i] += e.m * old[i].dot(&new[i]) / (3.0 * e.kt);
                }
                vacf.1 += 1;
            }
            if step % stride == 0 {
                pos.push(s.positions.clone());
                let new = pos.back(0).expect("newest").clone();
                for (l, lag) in lags.iter().enumerate() {
                    if let Some(old) = pos.back(lag / stride) {
                        for i in 0..n {
                            msd[l].0[i] += (new[i] - old[i]).norm_squared() / 3.0;
                        }
                        msd[l].1 += 1;
                    }
                }
            }
        }
        let label = format!("{n} spheres x {steps} steps");
        let per = |v: &[f64], c: usize| v.iter().map(|x| x / c as f64).collect::<Vec<_>>();
        let (mt, set) = mean_se(&per(&et, steps));
        let (mr, ser) = mean_se(&per(&er, steps));
        rep.checks.push(Check::within_se(
            format!("dt/tau = {ratio}: T_trans / T (discrete 1/(1 + dt/2tau))"),
            variance_ratio(ratio),
            mt,
            set,
            k,
            &label,
        ));
        rep.checks.push(Check::within_se(
            format!("dt/tau = {ratio}: T_rot / T (discrete 1/(1 + dt/2tau_r))"),
            variance_ratio(ratio_r),
            mr,
            ser,
            k,
            &label,
        ));
        equi.0.push((ratio, mt));
        equi.1.push((ratio, mr));
        let (mv, sev) = mean_se(&per(&vacf.0, vacf.1));
        let a = 1.0 / (1.0 + ratio);
        let t_v = lag_v as f64 * ratio;
        rep.checks.push(Check::within_se(
            format!("dt/tau = {ratio}: <U(t)U(0)> m/kT at t = {t_v} tau (continuous {:.4})", (-t_v).exp()),
            variance_ratio(ratio) * a.powi(lag_v as i32),
            mv,
            sev,
            k,
            &label,
        ));
        let unit = e.kt / e.m * e.tau * e.tau;
        let mut pts = Vec::new();
        for (l, lag) in lags.iter().enumerate() {
            let (mm, sem) = mean_se(&per(&msd[l].0, msd[l].1));
            let t = *lag as f64 * ratio;
            rep.checks.push(Check::within_se(
                format!("dt/tau = {ratio}: MSD/axis at t = {t} tau, m^2 (continuous {:.4e})", msd_continuous(t) * unit),
                msd_discrete(ratio, *lag) * unit,
                mm,
                sem,
                k,
                &label,
            ));
            pts.push((t, mm / unit));
        }
        msd_series.push(Series::new(format!("dt/tau = {ratio}"), pts, Style::Points));
    }
    if let Some(dir) = out {
        let xs: Vec<f64> = (0..=60).map(|i| 10f64.powf(-2.5 + i as f64 * 0.08)).collect();
        let series = vec![
            Series::new("T_trans/T, drag-implicit", equi.0.clone(), Style::Points),
            Series::new("T_rot/T, drag-implicit", equi.1.clone(), Style::Points),
            Series::new(
                "discrete exact 1/(1 + dt/2tau)",
                xs.iter().map(|&x| (x, variance_ratio(x))).collect(),
                Style::Line,
            ),
            Series::new(
                "discrete exact, rotation (tau_r = 0.3 tau)",
                xs.iter().map(|&x| (x, variance_ratio(x / 0.3))).collect(),
                Style::Dashed,
            ),
            Series::new("continuous: 1", xs.iter().map(|&x| (x, 1.0)).collect(), Style::Dashed),
        ];
        let axes = Axes {
            title: "Equipartition of drag-implicit Euler".into(),
            x_label: "dt / tau".into(),
            y_label: "kinetic temperature / T".into(),
            log_x: true,
            log_y: false,
        };
        plot(&mut rep, dir, "ou_equipartition.png", &axes, &series);
        let ts: Vec<f64> = (0..=80).map(|i| 10f64.powf(-2.0 + i as f64 * 0.08)).collect();
        let mut series = vec![
            Series::new(
                "continuous OU: 2 [t - tau (1 - exp(-t/tau))]",
                ts.iter().map(|&s| (s, msd_continuous(s))).collect(),
                Style::Line,
            ),
            Series::new(
                "ballistic (kT/m) t^2",
                ts.iter().filter(|&&s| s < 3.0).map(|&s| (s, s * s)).collect(),
                Style::Dashed,
            ),
        ];
        series.extend(msd_series);
        let axes = Axes {
            title: "Ballistic-to-diffusive MSD per axis".into(),
            x_label: "t / tau".into(),
            y_label: "MSD / ((kT/m) tau^2)".into(),
            log_x: true,
            log_y: true,
        };
        plot(&mut rep, dir, "ou_msd.png", &axes, &series);
    }
    rep
}

fn plot(rep: &mut Report, dir: &Path, file: &str, axes: &Axes, series: &[Series]) {
    match xy_chart(&dir.join(file), axes, series) {
        Ok(()) => rep.plots.push(file.into()),
        Err(err) => rep.notes.push(format!("plot {file} failed: {err}")),
    }
}

/// Rotation matrix of a unit quaternion's rotation.
fn rot(q: &nalgebra::UnitQuaternion<f64>) -> Matrix3<f64> {
    q.to_rotation_matrix().into_inner()
}

pub fn stokes_einstein(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("stokes_einstein");
    let dt = 1e-3;
    let steps = if effort == Effort::Quick { 3000 } else { 10000 };
    let mut e = ensemble(effort, dt, 5);
    let n = e.n;
    let (l1, l2, lr) = (50usize, 500usize, 1000usize);
    let mut pos: Ring<Vec<Vector3<f64>>> = Ring::new(l2 / l1 + 1);
    let mut ori: Ring<Vec<Matrix3<f64>>> = Ring::new(lr / l1 + 1);
    let mut d = (vec![0.0; n], vec![0.0; n], 0usize, 0usize);
    let mut c = (vec![0.0; n], 0usize);
    for _ in 0..20 {
        e.step();
    }
    for step in 0..steps {
        e.step();
        if step % l1 != 0 {
            continue;
        }
        let s = &e.sim.system.state;
        pos.push(s.positions.clone());
        ori.push(s.orientations.iter().map(rot).collect());
        let (pn, on) = (pos.back(0).expect("new"), ori.back(0).expect("new"));
        if let Some(p1) = pos.back(1) {
            for i in 0..n {
                d.0[i] += (pn[i] - p1[i]).norm_squared() / 3.0;
            }
            d.2 += 1;
        }
        if let Some(p2) = pos.back(l2 / l1) {
            for i in 0..n {
                d.1[i] += (pn[i] - p2[i]).norm_squared() / 3.0;
            }
            d.3 += 1;
        }
        if let Some(o) = ori.back(lr / l1) {
            // mean over the three body axes of n(t).n(0) = trace(R(0)^T R(t)) / 3
            for i in 0..n {
                c.0[i] += (o[i].transpose() * on[i]).trace() / 3.0;
            }
            c.1 += 1;
        }
    }
    let label = format!("{n} spheres x {steps} steps of dt = {dt} s ({:.0} tau)", dt / e.tau);
    let (t1, t2, tr) = (l1 as f64 * dt, l2 as f64 * dt, lr as f64 * dt);
    let dest: Vec<f64> = (0..n).map(|i| (d.1[i] / d.3 as f64 - d.0[i] / d.2 as f64) / (2.0 * (t2 - t1))).collect();
    let (dm, dse) = mean_se(&dest);
    let zeta = stokes::drag(MU, A);
    rep.checks.push(Check::within_se(
        format!("D = [MSD({t2} s) - MSD({t1} s)] / (2 dt) vs kT/(6 pi mu a), m^2/s"),
        e.kt / zeta,
        dm,
        dse,
        3.0,
        &label,
    ));
    let cs: Vec<f64> = c.0.iter().map(|v| v / c.1 as f64).collect();
    let (cm, cse) = mean_se(&cs);
    let dr_ref = e.kt / stokes::rotational_drag(MU, A);
    // <n(t).n(0)> = exp(-2 D_r (t - tau_r)) for t >> tau_r (§1); D_r by the delta method
    let t_eff = tr - e.tau_r;
    rep.checks.push(Check::within_se(
        format!("D_r = -ln<n(t).n(0)> / (2 t) at t = {tr} s vs kT/(8 pi mu a^3), 1/s"),
        dr_ref,
        -cm.ln() / (2.0 * t_eff),
        cse / (cm * 2.0 * t_eff),
        3.0,
        &label,
    ));
    rep
}

/// Kinetic temperature a scheme should give for a free sphere at `r = dt/tau` (§5; derivations in the
/// schemes' docs): drag-implicit `1/(1 + r/2)`, explicit `1/(1 - r/2)` (r < 2), exponential 1.
pub fn temperature_ratio(scheme: Scheme, r: f64) -> Option<f64> {
    match scheme {
        Scheme::DragImplicit => Some(1.0 / (1.0 + 0.5 * r)),
        Scheme::Explicit => Some(1.0 / (1.0 - 0.5 * r)),
        Scheme::Exponential => Some(1.0),
        _ => None,
    }
}

/// `schemes`: every scheme on free Brownian spheres: kinetic temperature against its exact discrete value,
/// long-time diffusion against `kT/zeta`, explicit refused beyond its bound, overdamped missing the
/// ballistic regime by the expected factor.
pub fn schemes(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("schemes");
    let tau = 2.0 * RHO * A * A / (9.0 * MU);
    let k = 3.5;
    let window = if effort == Effort::Quick { 2000 } else { 10000 };
    for (si, scheme) in Scheme::ALL.into_iter().enumerate() {
        // explicit: the rotational relaxation (tau_r = 0.3 tau) sets its bound, dt < 0.6 tau
        let ratios: &[f64] = if scheme == Scheme::Explicit { &[0.1, 0.5] } else { &[0.1, 1.0, 10.0] };
        for (ri, &ratio) in ratios.iter().enumerate() {
            let mut e = ensemble(effort, ratio * tau, 300 + (10 * si + ri) as u64);
            e.sim.integrator = scheme.build();
            e.sim.integrator.setup(&e.sim.system, &mut e.sim.hydro);
            let n = e.n;
            for _ in 0..((30.0 / ratio) as usize).max(30) {
                e.step();
            }
            let lag = ((20.0 / ratio).ceil() as usize).max(5);
            let mut ring: Ring<Vec<Vector3<f64>>> = Ring::new(2);
            let (mut temp, mut msd, mut count) = (vec![0.0; n], vec![0.0; n], 0usize);
            for step in 0..window {
                e.step();
                let s = &e.sim.system.state;
                for i in 0..n {
                    temp[i] += e.m * s.translational(i).norm_squared() / (3.0 * e.kt);
                }
                if step % lag == 0 {
                    ring.push(s.positions.clone());
                    if let (Some(new), Some(old)) = (ring.back(0), ring.back(1)) {
                        for i in 0..n {
                            msd[i] += (new[i] - old[i]).norm_squared() / 3.0;
                        }
                        count += 1;
                    }
                }
            }
            let label = format!("{n} spheres x {window} steps");
            if let Some(want) = temperature_ratio(scheme, ratio) {
                let (m, se) = mean_se(&temp.iter().map(|t| t / window as f64).collect::<Vec<_>>());
                rep.checks.push(Check::within_se(
                    format!("{scheme}, dt/tau = {ratio}: T_trans / T"),
                    want,
                    m,
                    se,
                    k,
                    &label,
                ));
            }
            // MSD over a lag of >= 20 tau: 2 D (t - tau) for inertial schemes (offset from the OU formula,
            // exact discrete offsets differ by O(dt)); overdamped: 2 D t.
            let t = lag as f64 * ratio * tau;
            let d = e.kt / stokes::drag(MU, A);
            let offset = if scheme == Scheme::Overdamped { 0.0 } else { tau };
            let (m, se) = mean_se(&msd.iter().map(|v| v / count as f64).collect::<Vec<_>>());
            let want = 2.0 * d * (t - offset);
            let tol_offset = if scheme == Scheme::Overdamped { 0.0 } else { 2.0 * d * ratio * tau };
            rep.checks.push(Check::new(
                format!("{scheme}, dt/tau = {ratio}: MSD/axis over {t:.2e} s, m^2 (long-time diffusion kT/zeta)"),
                want,
                m,
                (k * se + tol_offset) / want,
                format!("{k} SE + discrete O(dt) offset of the ballistic start, SE = {se:.2e}, {label}"),
            ));
        }
    }
    // explicit beyond its bound: the run is refused with the stability error
    let mut e = ensemble(Effort::Quick, 3.0 * tau, 9);
    e.sim.integrator = crate::integrate::Scheme::Explicit.build();
    e.sim.integrator.setup(&e.sim.system, &mut e.sim.hydro);
    let refused = matches!(e.sim.step(), Err(f) if matches!(f.kind, crate::simulation::FailureKind::Scheme(crate::integrate::SchemeError::Unstable { .. })));
    rep.checks.push(Check::new(
        "explicit at dt = 3 tau: refused with the stability error (1 = yes)",
        1.0,
        f64::from(u8::from(refused)),
        0.0,
        "dt lambda_max = 3 > 2",
    ));
    // overdamped misses the ballistic regime: MSD over one step of 0.1 tau is 2 D t instead of 2 D (t - tau (1 - e^-t/tau))
    let mut e = ensemble(Effort::Quick, 0.1 * tau, 11);
    e.sim.integrator = crate::integrate::Scheme::Overdamped.build();
    e.sim.integrator.setup(&e.sim.system, &mut e.sim.hydro);
    let x0 = e.sim.system.state.positions.clone();
    e.step();
    let n = e.n;
    let msd: Vec<f64> = (0..n).map(|i| (e.sim.system.state.positions[i] - x0[i]).norm_squared() / 3.0).collect();
    let (m, se) = mean_se(&msd);
    let d = e.kt / stokes::drag(MU, A);
    let t = 0.1 * tau;
    let exact = 2.0 * d * (t - tau * (1.0 - (-t / tau).exp()));
    rep.checks.push(Check::within_se(
        format!("overdamped MSD at t = 0.1 tau over the exact OU value (expected factor {:.2})", 2.0 * d * t / exact),
        2.0 * d * t / exact,
        m / exact,
        se / exact,
        3.0,
        &format!("{n} spheres, one step"),
    ));
    rep
}

/// Duration of the doublet runs, in units of the larger sphere's tau.
const DOUBLET_TAUS: f64 = 400.0;

/// Final position of the small sphere of a settling unequal doublet (glass spheres of 10 and 6 um, RPY,
/// kT = 0; the large one overtakes the small one, so the configuration and `R` change) after
/// `DOUBLET_TAUS` tau, with `scheme` at `dt = tau / per_tau`.
fn doublet_end(scheme: Scheme, per_tau: f64) -> Vector3<f64> {
    let (scene, steps, _) = crate::problems::doublet::doublet_scene(scheme, per_tau, DOUBLET_TAUS);
    let mut sim = scene.simulation();
    for _ in 0..steps {
        sim.step().expect("doublet step");
    }
    sim.system.state.positions[1]
}

/// `deterministic_limit`: at kT = 0 every inertial scheme converges to the same settling trajectory of an
/// unequal doublet as dt -> 0; the observed order of convergence is measured from dt = tau/8 .. tau/64
/// against a Richardson-extrapolated reference (drag-implicit at tau/512 and tau/1024). (For a constant
/// `R` and force, drag-implicit and exponential positions are exact after a few tau: the error measured
/// here comes from the configuration dependence of `R`.) Overdamped converges to the inertia-free
/// trajectory, which lags the inertial one by about U_s tau.
pub fn deterministic_limit(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("deterministic_limit");
    let fine = if effort == Effort::Quick { 256.0 } else { 1024.0 };
    let r1 = doublet_end(Scheme::DragImplicit, fine / 2.0);
    let r2 = doublet_end(Scheme::DragImplicit, fine);
    let reference = r2 * 2.0 - r1; // first-order Richardson
    let (a, rho) = (1e-5, 2500.0);
    let us = 2.0 * (rho - 1000.0) * 9.81 * a * a / (9.0 * MU);
    let tau = 2.0 * rho * a * a / (9.0 * MU);
    let travelled = 0.36 * us * DOUBLET_TAUS * tau;
    let schemes: &[Scheme] = if effort == Effort::Quick {
        &[Scheme::DragImplicit, Scheme::Explicit]
    } else {
        &[Scheme::DragImplicit, Scheme::Explicit, Scheme::Exponential]
    };
    for &scheme in schemes {
        let errs: Vec<f64> =
            [8.0, 16.0, 32.0, 64.0].iter().map(|&p| (doublet_end(scheme, p) - reference).norm() / travelled).collect();
        let order = (errs[2] / errs[3]).log2();
        rep.checks.push(Check::new(
            format!("{scheme}: position error at dt = tau/64, over the distance settled"),
            0.0,
            errs[3],
            0.01,
            "converging: below 1 % at tau/64",
        ));
        rep.checks.push(Check::new(
            format!(
                "{scheme}: observed order between dt = tau/32 and tau/64 (errors {:.2e} ... {:.2e})",
                errs[0], errs[3]
            ),
            1.0,
            order,
            0.25,
            "first-order schemes",
        ));
    }
    let od = doublet_end(Scheme::Overdamped, 8.0);
    rep.notes.push(format!(
        "overdamped at dt = tau/8 ends {:.3e} m from the inertial reference ({:.3} U_s tau; the inertial lag is ~U_s tau)",
        (od - reference).norm(),
        (od - reference).norm() / (us * tau)
    ));
    rep
}
