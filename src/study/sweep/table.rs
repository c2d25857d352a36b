//! A sweep's summary: each run's frame averages read back from its files, each point's mean over its
//! ensemble with the standard error, and the tables and figures written from them.

use super::Run;
use crate::plot::{Axes, Series, Style};
use crate::problems::stats::mean_se;
use std::path::Path;

/// One point of the grid: its axes' values and its runs (one per seed).
#[derive(Clone, Debug)]
pub struct Point {
    pub values: Vec<toml::Value>,
    pub runs: Vec<Run>,
}

impl Point {
    /// The mean of `column`'s run averages over the completed runs, and its standard error over them (with
    /// two or more: the runs are independent, the frames of one run are not).
    pub fn stat(&self, column: &str) -> Option<(f64, Option<f64>)> {
        let x: Vec<f64> = self.runs.iter().filter(|r| r.completed()).filter_map(|r| r.mean(column)).collect();
        match x.len() {
            0 => None,
            1 => Some((x[0], None)),
            _ => {
                let (mean, se) = mean_se(&x);
                Some((mean, Some(se)))
            }
        }
    }
}

/// A sweep's result: the axes, the points, every column any run wrote, and those the report shows.
#[derive(Clone, Debug)]
pub struct Sweep {
    pub keys: Vec<String>,
    pub points: Vec<Point>,
    pub columns: Vec<String>,
    pub shown: Vec<String>,
    pub from: f64,
}

impl Sweep {
    /// The result of `points`; the report shows `chosen`, or up to four columns that differ between points.
    pub fn new(keys: Vec<String>, points: Vec<Point>, chosen: Option<Vec<String>>, from: f64) -> Sweep {
        let mut columns: Vec<String> = Vec::new();
        for c in points.iter().flat_map(|p| p.runs.iter().flat_map(|r| r.columns.iter())) {
            if !columns.contains(c) {
                columns.push(c.clone());
            }
        }
        let varies = |c: &String| {
            let m: Vec<f64> = points.iter().filter_map(|p| p.stat(c)).map(|s| s.0).collect();
            m.iter().any(|x| x.is_finite() && *x != m[0])
        };
        let shown = chosen.unwrap_or_else(|| {
            let varying: Vec<String> = columns.iter().filter(|c| varies(c)).take(4).cloned().collect();
            if varying.is_empty() {
                columns.iter().take(4).cloned().collect()
            } else {
                varying
            }
        });
        Sweep { keys, points, columns, shown, from }
    }

    /// `sweep.csv` (a row per point), `runs.csv` (a row per run) and a figure per shown column against the
    /// first axis where it is numeric (`sweep-COLUMN.png`).
    pub fn write(&self, out: &Path) -> Result<(), String> {
        crate::io::prepare_dir(out).map_err(|e| e.to_string())?;
        let keys: String = self.keys.iter().map(|k| format!("{},", quote(k))).collect();
        let mut csv = format!("point,{keys}runs,failed");
        for c in &self.columns {
            csv.push_str(&format!(",{c},{c}_err"));
        }
        csv.push('\n');
        let mut runs = format!("point,{keys}seed,status,frames,averaged");
        for c in &self.columns {
            runs.push_str(&format!(",{c}"));
        }
        runs.push('\n');
        for (k, p) in self.points.iter().enumerate() {
            let labels: String = p.values.iter().map(|v| format!("{},", quote(&label(v)))).collect();
            let failed = p.runs.iter().filter(|r| !r.completed()).count();
            csv.push_str(&format!("{k},{labels}{},{failed}", p.runs.len()));
            for c in &self.columns {
                match p.stat(c) {
                    Some((m, e)) => csv.push_str(&format!(",{m:e},{}", e.map_or(String::new(), |e| format!("{e:e}")))),
                    None => csv.push_str(",,"),
                }
            }
            csv.push('\n');
            for r in &p.runs {
                runs.push_str(&format!("{k},{labels}{},{},{},{}", r.seed, quote(&r.status), r.frames, r.averaged));
                for c in &self.columns {
                    runs.push_str(&r.mean(c).map_or(",".into(), |m| format!(",{m:e}")));
                }
                runs.push('\n');
            }
        }
        let text = |name: &str, body: &str| crate::io::write_text(&out.join(name), body).map_err(|e| e.to_string());
        text("sweep.csv", &csv)?;
        text("runs.csv", &runs)?;
        self.figures(out)
    }

    /// One chart per shown column against the first axis (if its values are numbers), a line per value of
    /// the other axes, error bars where there is an ensemble.
    fn figures(&self, out: &Path) -> Result<(), String> {
        let x: Vec<Option<f64>> = self.points.iter().map(|p| p.values.first().and_then(number)).collect();
        if self.points.len() < 2 || x.iter().any(Option::is_none) {
            return Ok(());
        }
        let xs: Vec<f64> = x.into_iter().flatten().collect();
        // the points of each line: the same values on the other axes
        let mut lines: Vec<(String, Vec<usize>)> = Vec::new();
        for (k, p) in self.points.iter().enumerate() {
            let rest: Vec<String> =
                self.keys.iter().zip(&p.values).skip(1).map(|(key, v)| format!("{key} = {}", label(v))).collect();
            let name = if rest.is_empty() { "dhd sweep".to_string() } else { rest.join(", ") };
            match lines.iter_mut().find(|l| l.0 == name) {
                Some(l) => l.1.push(k),
                None => lines.push((name, vec![k])),
            }
        }
        for c in &self.shown {
            let series: Vec<Series> = lines
                .iter()
                .map(|(name, ks)| {
                    let at: Vec<(usize, (f64, Option<f64>))> =
                        ks.iter().filter_map(|&k| self.points[k].stat(c).map(|s| (k, s))).collect();
                    let points = at.iter().map(|(k, s)| (xs[*k], s.0)).collect();
                    let errors = at.iter().map(|(_, s)| s.1.unwrap_or(0.0)).collect();
                    Series::new(name.clone(), points, Style::Line).with_y_errors(errors)
                })
                .collect();
            let axes = Axes {
                title: format!("{c}, mean over the last {:.0} % of each run", 100.0 * (1.0 - self.from)),
                x_label: self.keys[0].clone(),
                y_label: c.clone(),
                log_x: super::super::log_axis(&xs),
                log_y: false,
            };
            crate::plot::xy_chart(&out.join(format!("sweep-{c}.png")), &axes, &series)?;
        }
        Ok(())
    }

    /// A table of the points with the shown columns (mean +- standard error over the ensemble).
    pub fn report(&self) -> String {
        let mut rows = vec![[vec!["point".to_string()], self.keys.clone(), self.shown.clone()].concat()];
        for (k, p) in self.points.iter().enumerate() {
            let mut row = vec![k.to_string()];
            row.extend(p.values.iter().map(label));
            for c in &self.shown {
                row.push(match p.stat(c) {
                    None => "-".into(),
                    Some((m, None)) => format!("{m:.5e}"),
                    Some((m, Some(e))) => format!("{m:.5e} +- {e:.1e}"),
                });
            }
            let failed = p.runs.iter().filter(|r| !r.completed()).count();
            if failed > 0 {
                row.push(format!("({failed} of {} runs failed: runs.csv)", p.runs.len()));
            }
            rows.push(row);
        }
        let width = |j: usize| rows.iter().filter_map(|r| r.get(j)).map(|s| s.len()).max().unwrap_or(0);
        let widths: Vec<usize> = (0..rows[0].len()).map(width).collect();
        let mut text = String::new();
        for r in &rows {
            let cells: Vec<String> =
                r.iter().enumerate().map(|(j, s)| format!("{s:w$}", w = widths.get(j).copied().unwrap_or(0))).collect();
            text.push_str(cells.join("  ").trim_end());
            text.push('\n');
        }
        text.push_str(&format!("(each run averaged from {:.0} % of its time on)", 100.0 * self.from));
        text
    }
}

/// A value as a table cell: strings bare, numbers short.
fn label(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Float(x) if x.abs() >= 1e-3 && x.abs() < 1e6 || *x == 0.0 => format!("{x}"),
        toml::Value::Float(x) => format!("{x:e}"),
        other => other.to_string(),
    }
}

fn number(v: &toml::Value) -> Option<f64> {
    v.as_float().or(v.as_integer().map(|i| i as f64))
}

/// A CSV field, quoted where it holds a comma or a quote.
fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The frames a run wrote: the columns of `observables.csv` after step and time, and those of `clusters.csv`
/// where it has a row per frame; each frame's time and values.
pub struct Frames {
    pub columns: Vec<String>,
    pub times: Vec<f64>,
    pub rows: Vec<Vec<f64>>,
}

impl Frames {
    /// The frames of the run in `dir`.
    pub fn read(dir: &Path) -> Result<Frames, String> {
        let mut frames = Frames::csv(&dir.join("observables.csv"))?;
        let clusters = dir.join("clusters.csv");
        if clusters.exists() {
            let more = Frames::csv(&clusters)?;
            if more.times == frames.times {
                frames.columns.extend(more.columns);
                frames.rows.iter_mut().zip(more.rows).for_each(|(row, more)| row.extend(more));
            }
        }
        Ok(frames)
    }

    /// A per-frame CSV of `dhd run` (`step,time,...`).
    fn csv(path: &Path) -> Result<Frames, String> {
        let name = path.display();
        let text = std::fs::read_to_string(path).map_err(|e| format!("{name}: cannot read: {e}"))?;
        let mut lines = text.lines();
        let header: Vec<String> = lines.next().unwrap_or("").split(',').map(String::from).collect();
        if header.len() < 2 || header[0] != "step" || header[1] != "time" {
            return Err(format!("{name}: not a per-frame table of dhd run (its header starts step,time)"));
        }
        let (mut times, mut rows) = (Vec::new(), Vec::new());
        for (k, line) in lines.enumerate() {
            let values: Result<Vec<f64>, _> = line.split(',').map(str::parse::<f64>).collect();
            match values {
                Ok(v) if v.len() == header.len() => {
                    times.push(v[1]);
                    rows.push(v[2..].to_vec());
                }
                _ => return Err(format!("{name}: line {}: not {} numbers", k + 2, header.len())),
            }
        }
        Ok(Frames { columns: header[2..].to_vec(), times, rows })
    }

    /// The frames' count, how many are averaged (those from `from` of the run's span on), and each column's
    /// mean over them.
    pub fn averages(&self, from: f64) -> (usize, usize, Vec<f64>) {
        let (Some(&first), Some(&last)) = (self.times.first(), self.times.last()) else { return (0, 0, Vec::new()) };
        let cut = first + from * (last - first);
        let kept: Vec<&Vec<f64>> = self.times.iter().zip(&self.rows).filter(|(t, _)| **t >= cut).map(|r| r.1).collect();
        let means = (0..self.columns.len()).map(|j| kept.iter().map(|r| r[j]).sum::<f64>() / kept.len() as f64);
        (self.times.len(), kept.len(), means.collect())
    }
}

/// `run` with only the `chosen` columns; one it does not have is an error naming those it has.
pub fn select(run: Run, chosen: &[String], file: &str) -> Result<Run, String> {
    let mut means = Vec::new();
    for c in chosen {
        match run.mean(c) {
            Some(m) => means.push(m),
            None => {
                return Err(format!(
                    "{file}: study.columns: {c:?} is not a column this scene writes; it has {}",
                    run.columns.join(", ")
                ))
            }
        }
    }
    Ok(Run { columns: chosen.to_vec(), means, ..run })
}
