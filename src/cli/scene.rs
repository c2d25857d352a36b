//! `dhd run`, `dhd check`, `dhd plan`: one scene.

use dhd::{runner, scene::Scene};
use std::io::IsTerminal;
use std::path::Path;

fn load(path: &Path, sets: &[String]) -> Result<Scene, String> {
    Scene::load(path, sets).map_err(|e| e.to_string())
}

pub fn run(path: &Path, out: &Path, sets: &[String], resume: bool) -> Result<(), String> {
    let scene = load(path, sets)?;
    runner::check_memory(&scene)?;
    dhd::io::prepare_dir(out).map_err(|e| format!("cannot write output: {e}"))?;
    for w in scene.warnings() {
        eprintln!("warning: {w}");
    }
    for line in runner::plan(&scene) {
        eprintln!("dhd: {line}");
    }
    let progress = std::io::stderr().is_terminal();
    let _ = ctrlc::set_handler(|| runner::INTERRUPTED.store(true, std::sync::atomic::Ordering::SeqCst));
    let s = runner::run(&scene, path, out, progress, resume).map_err(|e| e.to_string())?;
    eprintln!(
        "dhd: {} steps, {} frames in {:.2} s ({:.1} steps/s) -> {}",
        s.steps,
        s.frames,
        s.wall_seconds,
        s.steps as f64 / s.wall_seconds.max(1e-12),
        out.display()
    );
    Ok(())
}

/// The scene of a scene file, or of a study or sweep file (a scene with a `[study]` table or `[[sweep]]` axes).
fn scene_of(path: &Path, sets: &[String]) -> Result<Scene, String> {
    let study = std::fs::read_to_string(path)
        .is_ok_and(|t| t.lines().any(|l| l.trim() == "[study]" || l.trim() == "[[sweep]]"));
    match study {
        true => Ok(dhd::study::StudyFile::load(path, sets)?.scene),
        false => load(path, sets),
    }
}

pub fn check(path: &Path, sets: &[String]) -> Result<(), String> {
    let scene = scene_of(path, sets)?;
    runner::check_memory(&scene)?;
    for w in scene.warnings() {
        println!("warning: {w}");
    }
    for line in runner::plan(&scene) {
        println!("{line}");
    }
    println!("{}: ok", path.display());
    Ok(())
}

pub fn plan(path: &Path, sets: &[String]) -> Result<(), String> {
    let read = |sets: &[String]| scene_of(path, sets);
    let scene = read(sets)?;
    // `auto`: the numbers are the reference's (the plan may have dropped the noise); otherwise the plan is advice
    let (reference, plan) = match &scene.plan {
        Some(plan) => {
            let mut all = sets.to_vec();
            all.push(format!("hydrodynamics.model=\"{}\"", plan.reference));
            all.push(format!("integrator.scheme=\"{}\"", plan.reference_scheme));
            (read(&all)?, plan.clone())
        }
        None => (scene.clone(), dhd::planner::plan(&scene)),
    };
    let numbers = dhd::planner::numbers::numbers(&reference);
    for line in dhd::planner::numbers::table(&reference, &numbers).into_iter().chain(plan.table()) {
        println!("{line}");
    }
    Ok(())
}
