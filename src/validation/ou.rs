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
use crate::plot::{Axes, Series, Style};
use crate::problems::stats::{mean_se, Ring};
use crate::simulation::Simulation;
use crate::system::K_B;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;
use std::path::Path;

pub(super) const A: f64 = 1e-6;
pub(super) const RHO: f64 = 1050.0;
pub(super) const MU: f64 = 1e-3;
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

/// A free-draining lattice of Brownian spheres, each an independent sample.
pub(super) struct Ensemble {
    pub(super) sim: Simulation,
    pub(super) n: usize,
    pub(super) m: f64,
    pub(super) j: f64,
    pub(super) kt: f64,
    pub(super) tau: f64,
    pub(super) tau_r: f64,
}

pub(super) fn ensemble(effort: Effort, dt: f64, seed: u64) -> Ensemble {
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
    pub(super) fn step(&mut self) {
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
        rep.plot(dir, "ou_equipartition.png", &axes, &series);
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
        rep.plot(dir, "ou_msd.png", &axes, &series);
    }
    rep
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
