//! The outputs a scene asks for (`output.format`, docs/outputs.md), opened fresh or resumed, and the
//! figures drawn at the end of a run: the force network of a run with contacts, the clusters of sticky
//! aggregation and the member snapshots of a small body ([`super::snapshots`]).

use super::paths::PathPlot;
use super::snapshots::{AtEnd, MemberPlot, MAX_MEMBERS};
use super::RunError;
use crate::contact::{Contact, ContactRecord};
use crate::io::bodies::BodiesWriter;
use crate::io::checkpoint::Checkpoint;
use crate::io::clusters::ClustersWriter;
use crate::io::contacts::ContactsWriter;
use crate::io::events::EventsWriter;
use crate::io::observables::{ObservablesWriter, StressColumns};
use crate::io::xyz::XyzWriter;
use crate::io::{Frame, Output, Result};
use crate::scene::Scene;
use crate::simulation::Simulation;
use crate::system::System;
use std::path::{Path, PathBuf};

/// Opens the outputs of `scene` in `dir`: created, or continued from the lengths `ck` recorded. `resolved`
/// is the resolved scene's text (H5MD stores it).
pub fn open(
    scene: &Scene,
    sim: &Simulation,
    dir: &Path,
    resolved: &str,
    ck: Option<&Checkpoint>,
) -> std::result::Result<Vec<Box<dyn Output>>, RunError> {
    let wants = |f: &str| scene.output.format.iter().any(|x| x == f);
    let len_of = |name: &str| ck.and_then(|c| c.file_lengths.iter().find(|f| f.0 == name).map(|f| f.1)).unwrap_or(0);
    let mut outputs: Vec<Box<dyn Output>> = Vec::new();
    let path = |name: &str| dir.join(name);
    // bodies now, or made by sticky merges later
    let bodies = sim.system.kinematics.has_bodies() || sim.force::<Contact>().is_some_and(|c| c.has_sticky());
    if wants("xyz") {
        let p = path("trajectory.xyz");
        outputs.push(Box::new(match ck {
            Some(_) => XyzWriter::resume(&p, len_of("trajectory.xyz"))?,
            None => XyzWriter::create(&p)?,
        }));
    }
    if wants("csv") {
        let p = path("observables.csv");
        let columns = StressColumns {
            stresslets: sim.hydro.has_stresslets(),
            volume: scene.output.volume,
            brownian: sim.hydro.has_stresslets() && sim.system.fluid.kt() > 0.0,
            contacts: sim.force::<Contact>().is_some(),
        };
        outputs.push(Box::new(match ck {
            Some(_) => ObservablesWriter::resume(&p, len_of("observables.csv"), columns)?,
            None => ObservablesWriter::create(&p, columns)?,
        }));
        if sim.force::<Contact>().is_some_and(|c| c.has_sticky()) {
            let p = path("events.csv");
            outputs.push(Box::new(match ck {
                Some(_) => EventsWriter::resume(&p, len_of("events.csv"))?,
                None => EventsWriter::create(&p)?,
            }));
            let p = path("clusters.csv");
            outputs.push(Box::new(match ck {
                Some(_) => ClustersWriter::resume(&p, len_of("clusters.csv"))?,
                None => ClustersWriter::create(&p)?,
            }));
            outputs.push(Box::new(ClusterPlot { csv: p, png: path("clusters.png") }));
        }
        if bodies {
            let p = path("bodies.csv");
            outputs.push(Box::new(match ck {
                Some(_) => BodiesWriter::resume(&p, len_of("bodies.csv"))?,
                None => BodiesWriter::create(&p)?,
            }));
        }
        if sim.force::<Contact>().is_some() {
            let p = path("contacts.csv");
            outputs.push(Box::new(match ck {
                Some(_) => ContactsWriter::resume(&p, len_of("contacts.csv"))?,
                None => ContactsWriter::create(&p)?,
            }));
        }
    }
    #[cfg(feature = "hdf5")]
    if wants("h5md") {
        use crate::io::h5md::H5mdWriter;
        let p = path("trajectory.h5");
        let writer = match ck {
            Some(c) => H5mdWriter::resume(&p, c.frames as usize),
            None => {
                let spec = &scene.integrator;
                let parameters = [
                    ("dt", spec.dt.to_string()),
                    ("steps", spec.steps.to_string()),
                    ("seed", spec.seed.to_string()),
                    ("scheme", spec.scheme.to_string()),
                    ("model", scene.hydrodynamics.model.to_string()),
                    ("viscosity", scene.fluid.viscosity.to_string()),
                    ("temperature", scene.fluid.temperature.to_string()),
                    ("fluid_density", scene.fluid.density.to_string()),
                ];
                let (contacts, stresslets) = (sim.force::<Contact>().is_some(), sim.hydro.has_stresslets());
                H5mdWriter::create(&p, &sim.system, resolved, &parameters, contacts, stresslets, bodies)
            }
        };
        outputs.push(Box::new(writer.map_err(RunError::Hdf5)?));
    }
    #[cfg(not(feature = "hdf5"))]
    let _ = resolved;
    if sim.force::<Contact>().is_some() {
        outputs.push(Box::new(ForceNetwork::new(path("force_network.png"), scene.output.network_time)));
    }
    let collector = scene.flow.as_ref().and_then(crate::scene::FlowSpec::collector);
    if let (true, Some((c, radius, cell, u))) = (wants("xyz"), collector) {
        let plot = PathPlot {
            xyz: path("trajectory.xyz"),
            png: path("paths.png"),
            centre: nalgebra::Vector3::new(c[0], c[1], c[2]),
            axis: nalgebra::Vector3::new(u[0], u[1], u[2]).normalize(),
            radius,
            cell,
        };
        outputs.push(Box::new(AtEnd { what: "collector paths", png: plot.png.clone(), draw: move || plot.draw() }));
    }
    let small_body = sim.system.kinematics.bodies().next().is_some_and(|(_, b)| b.members.len() <= MAX_MEMBERS);
    if wants("xyz") && small_body {
        let plot = MemberPlot {
            xyz: path("trajectory.xyz"),
            png: path("members.png"),
            masses: sim.system.particles.iter().map(|p| p.mass()).collect(),
            gravity: sim.system.gravity,
        };
        outputs.push(Box::new(AtEnd { what: "member snapshots", png: plot.png.clone(), draw: move || plot.draw() }));
    }
    Ok(outputs)
}

/// `force_network.png`: the contact forces of one frame as segments between the spheres (x-z projection),
/// from the frame nearest `output.network_time`, or else the one with the strongest contact.
pub struct ForceNetwork {
    path: PathBuf,
    time: Option<f64>,
    best: Option<(f64, System, Vec<ContactRecord>)>,
}

impl ForceNetwork {
    pub fn new(path: PathBuf, time: Option<f64>) -> Self {
        ForceNetwork { path, time, best: None }
    }
}

impl Output for ForceNetwork {
    fn write(&mut self, f: &Frame) -> Result<()> {
        let strongest = f.contacts.iter().map(|c| c.normal).fold(0.0, f64::max);
        // score: closeness to the requested time, else the strength of the strongest contact
        let score = match self.time {
            Some(t) => -(f.system.state.time - t).abs(),
            None => strongest,
        };
        if self.best.as_ref().is_none_or(|b| score > b.0) {
            self.best = Some((score, f.system.clone(), f.contacts.to_vec()));
        }
        Ok(())
    }

    /// Draws the figure; a failure to draw is a warning, not a failed run (the data is in contacts.csv).
    fn finish(&mut self) -> Result<()> {
        let Some((_, system, records)) = &self.best else { return Ok(()) };
        let fmax = records.iter().map(|r| r.normal).fold(0.0, f64::max);
        let segments: Vec<_> = records
            .iter()
            .map(|r| {
                let (a, b) = r.ends(system);
                ((a.x, a.z), (b.x, b.z), r.normal)
            })
            .collect();
        let discs: Vec<_> = (0..system.len())
            .map(|i| (system.state.positions[i].x, system.state.positions[i].z, system.particles[i].radius))
            .collect();
        let title = format!(
            "Contact force network at t = {:.4e} s (strongest normal force {fmax:.3e} N), x-z projection",
            system.state.time
        );
        if let Err(e) = crate::plot::force_network(&self.path, &title, &discs, &segments) {
            eprintln!("warning: force network plot failed: {e}");
        }
        Ok(())
    }
}

/// `clusters.png`: the number of clusters and their weight-average size against time, drawn at the end from
/// `clusters.csv` (so a resumed run draws the whole run).
pub struct ClusterPlot {
    csv: PathBuf,
    png: PathBuf,
}

impl Output for ClusterPlot {
    fn write(&mut self, _: &Frame) -> Result<()> {
        Ok(())
    }

    /// A failure to draw is a warning, not a failed run (the data is in clusters.csv).
    fn finish(&mut self) -> Result<()> {
        use crate::plot::{xy_chart, Axes, Series, Style};
        let text = std::fs::read_to_string(&self.csv).unwrap_or_default();
        let rows: Vec<Vec<f64>> =
            text.lines().skip(1).map(|l| l.split(',').filter_map(|v| v.parse().ok()).collect()).collect();
        let column = |c: usize| rows.iter().filter(|r| r.len() == 6).map(|r| (r[1], r[c])).collect::<Vec<_>>();
        let axes = Axes {
            title: "Sticky aggregation: clusters and their weight-average size".into(),
            x_label: "time (s)".into(),
            y_label: "clusters; weight-average size (spheres)".into(),
            log_x: false,
            log_y: true,
        };
        let series = [
            Series::new("clusters", column(2), Style::Line),
            Series::new("weight-average size", column(5), Style::Dashed),
        ];
        if let Err(e) = xy_chart(&self.png, &axes, &series) {
            eprintln!("warning: cluster plot failed: {e}");
        }
        Ok(())
    }
}
