//! What the filtration study writes: `efficiency.json`, `captures.csv`, the deposition map, and the sweep's
//! table and figure beside the published correlations (docs/studies.md).

use super::{levich, wilson, Fate, Filtration};
use std::path::Path;

/// Writes `efficiency.json`, `captures.csv` (polar angle from the front stagnation point, time) and, for a
/// Monte Carlo release, `deposition.png`: the deposition flux against the polar angle.
pub fn write(result: &Filtration, out: &Path) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let json = serde_json::to_string_pretty(result).map_err(|e| e.to_string())?;
    crate::io::write_text(&out.join("efficiency.json"), &json).map_err(|e| e.to_string())?;
    let mut csv = String::from("tube_radius,angle_deg,time\n");
    for r in result.releases.iter().filter(|r| r.fate == Fate::Captured) {
        csv.push_str(&format!("{:e},{:.4},{:e}\n", r.tube_radius, r.angle.unwrap_or(f64::NAN), r.time));
    }
    crate::io::write_text(&out.join("captures.csv"), &csv).map_err(|e| e.to_string())?;
    if result.diffusivity > 0.0 {
        deposition_map(result, &out.join("deposition.png"))?;
    }
    Ok(())
}

/// The local deposition flux `j(theta) / (U C_0)` in 10-degree bands of the collector (captures per band over
/// the band's area, scaled by the released flux `U C_0 pi R_rel^2`), beside the Levich boundary layer's
/// ([`levich::local_flux`]: point colloids, diffusion alone).
fn deposition_map(r: &Filtration, path: &Path) -> Result<(), String> {
    use crate::plot::{Axes, Series, Style};
    let (bands, ac) = (18, r.collector_radius);
    let mut counts = vec![0usize; bands];
    for a in r.releases.iter().filter_map(|x| x.angle) {
        counts[((a / 180.0 * bands as f64) as usize).min(bands - 1)] += 1;
    }
    let width = std::f64::consts::PI / bands as f64;
    let scale = r.release_radius.powi(2) / (2.0 * ac * ac * r.released as f64);
    let band = |k: usize| ((k as f64 * width).cos() - ((k + 1) as f64 * width).cos(), (k as f64 + 0.5) * width);
    let measured: Vec<(f64, f64)> =
        (0..bands).map(|k| (band(k).1.to_degrees(), counts[k] as f64 * scale / band(k).0)).collect();
    let n = r.released as f64;
    let bars = (0..bands)
        .map(|k| {
            let (lo, hi) = wilson(counts[k], r.released);
            (lo * n * scale / band(k).0, hi * n * scale / band(k).0)
        })
        .collect();
    let levich: Vec<(f64, f64)> = (1..=90)
        .map(|k| k as f64 * std::f64::consts::PI / 90.0 - 1e-3)
        .map(|t| (t.to_degrees(), levich::local_flux(t, r.a_s, r.speed, ac, r.diffusivity)))
        .collect();
    let axes = Axes {
        title: format!("Deposition on the collector: {} of {} colloids", r.captured, r.released),
        x_label: "polar angle from the front stagnation point (degrees)".into(),
        y_label: "deposition flux / (U C0)".into(),
        log_x: false,
        log_y: false,
    };
    let series = [
        Series::new("dhd (10-degree bands, 95 % interval)", measured, Style::Points).with_y_intervals(bars),
        Series::new("Levich boundary layer (point colloids, diffusion alone)", levich, Style::Dashed),
    ];
    crate::plot::xy_chart(path, &axes, &series)
}

/// A sweep's table and figure (`--sweep`; each point's outputs are in `out/K/`): `out/sweep.csv` (the swept
/// value, the colloid's diameter, `eta_0` with its interval, the cell basis, the counts, the Levich limit and the
/// correlations) and `out/sweep.png`: `eta_0` against the swept value with the correlations beside it.
pub fn sweep(key: &str, numbers: &[f64], results: &[Filtration], out: &Path) -> Result<(), String> {
    let names: Vec<String> = results[0].correlations.iter().map(|c| c.0.clone()).collect();
    let mut csv = format!(
        "{key},particle_diameter,efficiency,ci_low,ci_high,efficiency_cell,released,captured,levich{}\n",
        names.iter().map(|n| format!(",{n}")).collect::<String>()
    );
    let optional = |x: Option<f64>| x.map_or(String::new(), |x| format!("{x:e}"));
    for (x, r) in numbers.iter().zip(results) {
        csv.push_str(&format!(
            "{x:e},{:e},{:e},{:e},{:e},{},{},{},{}{}\n",
            2.0 * r.particle_radius,
            r.efficiency,
            r.ci_low,
            r.ci_high,
            optional(r.efficiency_cell),
            r.released,
            r.captured,
            optional(r.levich),
            r.correlations.iter().map(|c| format!(",{:e}", c.1)).collect::<String>()
        ));
    }
    crate::io::write_text(&out.join("sweep.csv"), &csv).map_err(|e| e.to_string())?;
    use crate::plot::{Axes, Series, Style};
    let measured: Vec<(f64, f64)> = numbers.iter().zip(results).map(|(&x, r)| (x, r.efficiency)).collect();
    let bars = results.iter().map(|r| (r.ci_low, r.ci_high)).collect();
    let mut series =
        vec![Series::new("dhd study filtration (95 % interval)", measured, Style::Points).with_y_intervals(bars)];
    for (k, name) in names.iter().enumerate() {
        let curve = numbers.iter().zip(results).filter_map(|(&x, r)| r.correlations.get(k).map(|c| (x, c.1)));
        series.push(Series::new(name.clone(), curve.collect(), Style::Line));
    }
    let all_positive = results.iter().all(|r| r.ci_low > 0.0 && r.correlations.iter().all(|c| c.1 > 0.0));
    let axes = Axes {
        title: "Single-collector contact efficiency (collector-area basis)".into(),
        x_label: key.to_string(),
        y_label: "eta_0".into(),
        log_x: crate::study::log_axis(numbers),
        log_y: all_positive,
    };
    crate::plot::xy_chart(&out.join("sweep.png"), &axes, &series)
}

/// What `dhd study filtration` prints: `eta_0` with its interval and counts, and the limits beside it.
pub fn report(r: &Filtration) -> String {
    let mut text = format!(
        "single-collector efficiency eta_0 = {:.5e} (95 % interval {:.5e} .. {:.5e}; {}; {} released, {} captured, {} escaped, {} timed out)",
        r.efficiency, r.ci_low, r.ci_high, r.method, r.released, r.captured, r.escaped, r.timed_out
    );
    if let Some(a) = &r.attachment {
        text.push_str(&format!(
            "\n  attachment efficiency alpha = {:.4} (95 % {:.4} .. {:.4}): {} captured, {} in the favourable twin (eta_0 {:.4e})",
            a.alpha, a.ci_low, a.ci_high, r.captured, a.favourable_captured, a.favourable_efficiency
        ));
    }
    if r.retained > 0 {
        text.push_str(&format!(
            "\n  held in the secondary minimum at the end: {} (flux {:.4e})",
            r.retained, r.efficiency_secondary
        ));
    }
    if let Some(l) = r.levich {
        text.push_str(&format!("\n  Levich limit (point colloids, diffusion alone): {l:.4e}"));
    }
    for (name, eta) in &r.correlations {
        text.push_str(&format!("\n  {name}: {eta:.4e}"));
    }
    if let Some(why) = &r.correlations_skipped {
        text.push_str(&format!("\n  correlations not drawn: {why}"));
    }
    text
}

/// One point of a sweep: `eta_0`, its interval and counts, and the correlations.
pub fn line(r: &Filtration) -> String {
    format!(
        "eta_0 = {:.4e} ({:.4e} .. {:.4e}; {} of {} captured){}",
        r.efficiency,
        r.ci_low,
        r.ci_high,
        r.captured,
        r.released,
        r.correlations.iter().map(|c| format!("; {} {:.3e}", c.0, c.1)).collect::<String>()
    )
}
