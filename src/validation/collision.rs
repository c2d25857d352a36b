//! `collision_efficiency`: `dhd study collision` against the independent integration of Batchelor's relative
//! trajectory equation (`problems::settling_pair`), for spheres of radii 1 and 0.5 um with van der Waals
//! attraction at three attraction numbers (docs/studies.md, docs/validation.md).

use super::{Check, Effort, Report};
use crate::forces::van_der_waals::VanDerWaals;
use crate::plot::{Axes, Series, Style};
use crate::problems::settling_pair::SettlingPair;
use crate::study::collision::{run, Efficiency};
use crate::study::StudyFile;
use std::path::Path;

const STUDY: &str = include_str!("../../configs/collision_pair.toml");

fn study(hamaker: f64, start: f64, dt: f64) -> Efficiency {
    let text = STUDY
        .replace("hamaker = 1.0e-20", &format!("hamaker = {hamaker:e}"))
        .replace("start_distance = 100.0", &format!("start_distance = {start:e}"))
        .replace("dt = 0.005 ", &format!("dt = {dt:e} "));
    let s = StudyFile::parse(&text, "configs/collision_pair.toml", &[]).expect("the study file");
    run(&s, false).expect("the study runs")
}

fn reference(hamaker: f64) -> SettlingPair {
    // the study file's default cutoff: four times the larger radius
    let vdw = VanDerWaals::new(hamaker, 0.0, 4e-6, None, 1e-3, vec![]);
    SettlingPair::new([1e-6, 0.5e-6], [2500.0, 2500.0], Some(vdw))
}

/// The study's efficiency from `start` contact distances, at the step `dt` and half of it, extrapolated to
/// `dt -> 0` (Euler's error is first order, measured: halving `dt` halves the change), against Batchelor's
/// from the same start; and the study's far-upstream extrapolation against Batchelor's from 1000 and 2000.
pub fn collision_efficiency(effort: Effort, out: Option<&Path>) -> Report {
    let mut rep = Report::new("collision_efficiency");
    let (hamakers, start, dt, tol) = match effort {
        Effort::Quick => (vec![1e-20], 10.0, 0.02, 1e-4),
        Effort::Full => (vec![1e-21, 1e-20, 1e-19], 100.0, 0.005, 1e-4),
    };
    let (mut far_study, mut far_reference) = (Vec::new(), Vec::new());
    for a in hamakers {
        let (coarse, fine) = (study(a, start, dt), study(a, start, 0.5 * dt));
        let q = fine.attraction_number.expect("with van der Waals");
        let (e1, e2) = (coarse.at_start[1].efficiency, fine.at_start[1].efficiency);
        let extrapolated = 2.0 * e2 - e1;
        let pair = reference(a);
        let want = pair.efficiency(start, tol);
        // bisection: a third of the study's tolerance, twice (Richardson), and the reference's; the O(dt^2)
        // rest, bounded by half the first-order change
        let bound = fine.tolerance + tol + 0.5 * (e2 - e1).abs() / want;
        rep.checks.push(Check::new(
            format!("Q = {q:.3}: efficiency from {start} contact distances, extrapolated to dt -> 0"),
            want,
            extrapolated,
            bound,
            "bisection tolerances and half the first-order change of halving dt",
        ));
        let far = 2.0 * pair.efficiency(2000.0, tol) - pair.efficiency(1000.0, tol);
        let far_fine = fine.efficiency + (fine.efficiency - coarse.efficiency);
        let bound = fine.extrapolation_error / far
            + fine.tolerance
            + 2.0 * tol
            + 0.5 * (fine.efficiency - coarse.efficiency).abs() / far;
        rep.checks.push(Check::new(
            format!("Q = {q:.3}: efficiency far upstream (study's 1/d extrapolation, dt -> 0)"),
            far,
            far_fine,
            bound,
            "the study's extrapolation error, bisection tolerances, half the first-order change in dt",
        ));
        rep.notes.push(format!(
            "Q = {q:.4}: from {start} contact distances {e1:.6} (dt = {dt} s), {e2:.6} (dt/2), extrapolated {extrapolated:.6}, \
             Batchelor {want:.6}; far upstream: study {:.6} at dt/2 (+- {:.1e}), Batchelor {far:.6}",
            fine.efficiency, fine.extrapolation_error
        ));
        far_study.push((q, far_fine));
        far_reference.push((q, far));
    }
    if let Some(dir) = out {
        let axes = Axes {
            title: "Collision efficiency of spheres 1 and 0.5 um (exact two-sphere hydrodynamics, van der Waals)"
                .into(),
            x_label: "attraction number Q".into(),
            y_label: "collision efficiency".into(),
            log_x: true,
            log_y: true,
        };
        let series = [
            Series::new("dhd study collision (dt -> 0)", far_study, Style::Points),
            Series::new("Batchelor's relative trajectory", far_reference, Style::Line),
        ];
        rep.plot(dir, "collision_efficiency.png", &axes, &series);
    }
    rep
}
