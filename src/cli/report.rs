//! `dhd validate` and `dhd chart`: the validation cases and the speed-accuracy chart (docs/validation.md).

use dhd::validation;
use std::io::IsTerminal;
use std::path::Path;

pub fn validate(names: &[String], out: &Path, quick: bool) -> Result<(), String> {
    let effort = if quick { validation::Effort::Quick } else { validation::Effort::Full };
    let progress = std::io::stderr().is_terminal();
    let reports = validation::run_cases(names, effort, Some(out), progress)?;
    let table = validation::markdown(&reports);
    println!("{table}");
    dhd::io::write_text(&out.join("validation.md"), &table).map_err(|e| e.to_string())?;
    let failed: Vec<_> = reports.iter().filter(|r| !r.passed()).map(|r| r.name.clone()).collect();
    eprintln!("report: {}", out.join("validation.md").display());
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!("validation failed: {}", failed.join(", ")))
    }
}

pub fn chart(out: &Path, quick: bool) -> Result<(), String> {
    dhd::io::prepare_dir(out).map_err(|e| e.to_string())?;
    let points = dhd::chart::run(true, quick);
    let mut files = dhd::chart::write(&points, out)?;
    for p in &points {
        println!(
            "{:14} dt/tau = {:7.0e}  {:38} error {:9.2e}  cost {:9.2e} s/s  {}",
            p.scheme, p.ratio, p.quantity, p.error, p.cost, p.status
        );
    }
    eprintln!("chart: hydrodynamic models ...");
    let models = dhd::chart::models::run();
    files.extend(dhd::chart::models::write(&models, out)?);
    for p in &models {
        println!(
            "{:30} {:16} settling {:10.4e} m/s  error {:9.2e}  cost {:9.2e} s/step",
            p.cluster, p.model, p.velocity, p.error, p.cost
        );
    }
    eprintln!("chart: rigid bodies' own friction ...");
    let bodies = dhd::chart::bodies::run();
    files.extend(dhd::chart::bodies::write(&bodies, out)?);
    for p in &bodies {
        println!(
            "{:20} {:32} drag per sphere {:.5}  error {:9.2e}  cost {:9.2e} s/step  set-up {:.2e} s",
            p.cluster, p.alternative, p.drag, p.error, p.cost, p.setup
        );
    }
    eprintln!("chart: distance joints ...");
    let joints = dhd::chart::joints::run();
    files.extend(dhd::chart::joints::write(&joints, out)?);
    for p in &joints {
        println!(
            "{:6} {:14} {:14} dt/tau = {:7.0e}  settling velocity error {:9.2e}  cost {:9.2e} s/s  {}",
            p.solver, p.model, p.scheme, p.ratio, p.error, p.cost, p.status
        );
    }
    eprintln!("wrote {} in {}", files.join(", "), out.display());
    Ok(())
}
