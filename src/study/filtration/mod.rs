//! `dhd study filtration`: the single-collector contact efficiency `eta_0` of a granular filter grain
//! (docs/studies.md; Rajagopalan & Tien 1976, Tufenkji & Elimelech 2004). The scene's flow is the collector's
//! (`[flow] kind = "happel"` or `"sphere"`); its first `[[particles]]` entry is the colloid, released alone
//! on each trajectory (its position ignored), with the scene's hydrodynamics, Brownian motion, gravity and
//! colloidal forces.
//!
//! Release: on the upstream part of the release surface (Happel's cell surface; for an isolated sphere the
//! sphere of `release_distance` collector radii), uniformly in the stream function `psi` up to
//! `U R_rel^2 / 2` and in the azimuth, which is uniform in the flux. `R_rel` is the radius the released stream
//! tube has far upstream (`release_radius`), so the captured flux is `p U pi R_rel^2` for a capture fraction `p`,
//! and `eta_0 = p R_rel^2 / a_c^2` (collector-area basis; `efficiency_cell = p R_rel^2 / b^2`, the cell basis).
//! A trajectory ends captured (gap to the collector below the floor: the van der Waals `minimum_gap`, else the
//! roughness times the colloid's radius), escaped (out through the downstream half of the release surface;
//! one that crosses its upstream half is followed on, in the approach stream beyond it) or timed out.
//!
//! Without Brownian motion every trajectory is deterministic: the study then bisects on the release radius for
//! the limiting stream tube `R_c` (`eta_0 = R_c^2 / a_c^2`), with gravity along the flow or none (axisymmetric).
//! With Brownian motion it releases `trajectories` colloids, each with its own seed, in parallel, and reports
//! `p` with Wilson's 95 % interval.

mod attachment;
pub mod levich;
mod output;

pub use attachment::Attachment;
pub use output::{sweep, write};

use super::correlations::Filter;
use super::StudyFile;
use crate::flow::Collector;
use crate::forces::van_der_waals::Partner;
use crate::scene::FlowSpec;
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

/// How a trajectory ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Fate {
    Captured,
    Escaped,
    TimedOut,
    /// Timed out held in the secondary minimum of an unfavourable double layer (between the barrier and the
    /// well's outer edge, where the energy is back above -1 kT).
    Retained,
}

/// One colloid: where it was released (far-upstream radius of its stream tube, m), how it ended, when, and
/// for a capture the polar angle on the collector from the front stagnation point (degrees).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Release {
    pub tube_radius: f64,
    pub fate: Fate,
    pub time: f64,
    pub angle: Option<f64>,
}

/// The study's result (`efficiency.json`).
#[derive(Clone, Debug, Serialize)]
pub struct Filtration {
    /// `eta_0`, collector-area basis (captured flux over `U pi a_c^2`).
    pub efficiency: f64,
    /// The same over the cell's `U pi b^2` (Happel only).
    pub efficiency_cell: Option<f64>,
    /// Wilson's 95 % interval of `eta_0` (the bisection's bracket without Brownian motion).
    pub ci_low: f64,
    pub ci_high: f64,
    pub method: &'static str,
    pub release_radius: f64,
    pub released: usize,
    pub captured: usize,
    pub escaped: usize,
    pub timed_out: usize,
    /// Held in the secondary minimum at the end (`Fate::Retained`), and their flux on the collector-area basis.
    pub retained: usize,
    pub efficiency_secondary: f64,
    /// The colloid-collector energy profile: barrier and secondary minimum (kT, gap in m), if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<crate::runner::dlvo::Profile>,
    /// With a barrier (unfavourable deposition): the same study without the double layer, from the same seeds,
    /// and the attachment efficiency `alpha = eta_0 / eta_0(favourable)` with its 95 % interval.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attachment: Option<Attachment>,
    pub particle_radius: f64,
    pub collector_radius: f64,
    pub cell_radius: Option<f64>,
    /// Happel's `A_s` (1 for an isolated sphere), the approach speed (m/s) and the colloid's Stokes-Einstein
    /// diffusivity (m^2/s; 0 without Brownian motion).
    pub a_s: f64,
    pub speed: f64,
    pub diffusivity: f64,
    /// The Levich boundary-layer limit `C A_s^(1/3) N_Pe^(-2/3)` ([`levich::efficiency`]): diffusion alone of
    /// point colloids at high Peclet number (with Brownian motion).
    pub levich: Option<f64>,
    /// The published correlations' `eta_0` for this colloid and collector (`correlations.rs`; name, value),
    /// empty where they do not apply, and then why.
    pub correlations: Vec<(String, f64)>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub correlations_skipped: Option<String>,
    pub releases: Vec<Release>,
}

/// The geometry and limits of one study.
struct Setup {
    collector: Collector,
    /// Release (and exit) distance from the collector's centre, m.
    reach: f64,
    /// `f(r)` of the stream function at the release distance: `psi = (U a_c^2 / 2) sin^2(theta) f`.
    f_release: f64,
    floor: f64,
    max_time: f64,
    /// The secondary minimum's well (from the barrier's gap to its outer edge, m), if there is one.
    well: Option<(f64, f64)>,
}

impl Setup {
    /// The release point of the stream tube of far-upstream radius `rho` at azimuth `phi`.
    fn release(&self, rho: f64, phi: f64) -> Vector3<f64> {
        let c = &self.collector;
        let e = c.velocity.normalize();
        let helper = if e.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
        let e1 = (helper - e * e.dot(&helper)).normalize();
        let e2 = e.cross(&e1);
        let sin2 = (rho * rho / (c.radius * c.radius * self.f_release)).min(1.0);
        let (s, co) = (sin2.sqrt(), -(1.0 - sin2).sqrt());
        c.centre + (e * co + (e1 * phi.cos() + e2 * phi.sin()) * s) * self.reach
    }
}

/// Runs the study of `study`'s scene (with a progress bar of the released colloids on stderr if `progress`).
pub fn run(study: &StudyFile, progress: bool) -> Result<Filtration, String> {
    super::work::alone::<Prepared>(study, progress)
}

/// A study ready to run: its geometry, what its result holds before any release, and how it releases.
pub struct Prepared {
    study: StudyFile,
    setup: Setup,
    base: Filtration,
    release: Method,
}

enum Method {
    /// Without Brownian motion: one unit, the bisection.
    Bisection,
    /// `trajectories` colloids from seeds drawn from `seed`; with a barrier, each also without the double
    /// layer (the favourable twin, `attachment.rs`).
    MonteCarlo { trajectories: usize, seed: u64, twin: Option<Box<Prepared>> },
}

/// One unit of the study: a Brownian colloid (and its favourable twin's), or the whole bisection.
#[derive(Serialize, Deserialize)]
pub enum Unit {
    Colloid { release: Release, favourable: Option<Release> },
    Bisection { bracket: (f64, f64), releases: Vec<Release> },
}

fn prepare(study: &StudyFile) -> Result<Prepared, String> {
    study.known(&["trajectories", "seed", "max_time", "release_radius", "release_distance"])?;
    let (s, file) = (&study.scene, &study.file);
    let collector = match &s.flow {
        Some(FlowSpec::Happel { centre, radius, porosity, velocity, .. }) => {
            Collector::happel(Vector3::from(*centre), *radius, *porosity, Vector3::from(*velocity))
        }
        Some(FlowSpec::Sphere { centre, radius, velocity, .. }) => {
            Collector::sphere(Vector3::from(*centre), *radius, Vector3::from(*velocity))
        }
        _ => {
            return Err(format!(
                "{file}: flow.kind: the filtration study needs a collector flow (\"happel\" or \"sphere\")"
            ))
        }
    };
    let ac = collector.radius;
    let happel = collector.gamma > 0.0;
    let reach = if happel {
        collector.cell_radius() * (1.0 - 1e-9)
    } else {
        study.positive("release_distance", 10.0, "collector radii")? * ac
    };
    if !happel && study.study.contains_key("release_distance") && reach <= 2.0 * ac {
        return Err(format!("{file}: study.release_distance: release at least 2 collector radii away"));
    }
    let speed = collector.velocity.norm();
    let probe =
        collector.centre + collector.velocity.normalize().cross(&Vector3::new(0.3, 0.5, 0.7)).normalize() * reach;
    let f_release = 2.0 * collector.stream_function(&probe) / (speed * ac * ac);
    let largest = ac * f_release.sqrt();
    let a = s.particles[0].radius;
    let floor = match s.van_der_waals() {
        Some(v) => v.floor(a, Partner::Ball(ac)),
        None => s.hydrodynamics.roughness * a,
    };
    let passage = 2.0 * reach / speed;
    let max_time = study.positive("max_time", 20.0 * passage, "s")?;
    let filter = filter(study, &collector);
    let diffusivity = filter.kt / (6.0 * std::f64::consts::PI * filter.viscosity * a);
    let levich = (diffusivity > 0.0).then(|| levich::efficiency(filter.a_s, speed, ac, diffusivity));
    // Brownian default: three times the capture tube that diffusion, interception and settling would make
    // alone (the Levich limit, Happel's stream function at a_c + a_p and u_s / U at that radius), so that about
    // a tenth of the colloids are captured; without noise the bisection starts from the whole surface
    let side = collector.centre + (probe - collector.centre).normalize() * (ac + a);
    let interception = 2.0 * collector.stream_function(&side) / (speed * ac * ac);
    let settling = filter.buoyant_weight_density.max(0.0) * 2.0 * a * a / (9.0 * filter.viscosity * speed);
    let guess = levich.unwrap_or(0.0) + interception + settling * ((ac + a) / ac).powi(2);
    let default = if diffusivity > 0.0 { largest.min(3.0 * guess.sqrt() * ac) } else { largest };
    let release_radius = study.positive("release_radius", default, "m")?;
    if release_radius > largest * (1.0 + 1e-12) {
        return Err(format!(
            "{file}: study.release_radius = {release_radius:e}: at most {largest:e} m, the stream tube the release surface holds"
        ));
    }
    let profile = crate::runner::dlvo::collector_profile(s);
    let well = profile.and_then(|p| Some((p.barrier?.1, p.well_edge?)));
    let (correlations, correlations_skipped) = match filter.groups() {
        Ok(g) => (g.all().into_iter().map(|c| (c.name.to_string(), c.eta)).collect(), None),
        Err(why) => (Vec::new(), Some(why.to_string())),
    };
    let base = Filtration {
        efficiency: 0.0,
        efficiency_cell: None,
        ci_low: 0.0,
        ci_high: 0.0,
        method: "",
        release_radius,
        released: 0,
        captured: 0,
        escaped: 0,
        timed_out: 0,
        retained: 0,
        efficiency_secondary: 0.0,
        profile,
        attachment: None,
        particle_radius: a,
        collector_radius: ac,
        cell_radius: happel.then(|| collector.cell_radius()),
        a_s: filter.a_s,
        speed,
        diffusivity,
        levich,
        correlations,
        correlations_skipped,
        releases: Vec::new(),
    };
    let setup = Setup { collector, reach, f_release, floor, max_time, well };
    let release = if s.fluid.temperature == 0.0 {
        let g = Vector3::from(s.gravity.acceleration);
        if g.norm() > 0.0 && g.normalize().cross(&setup.collector.velocity.normalize()).norm() > 1e-9 {
            return Err(format!(
                "{file}: gravity.acceleration: without Brownian motion the study bisects on an axisymmetric capture \
                 tube; give gravity along the flow, or a temperature"
            ));
        }
        Method::Bisection
    } else {
        let trajectories = study.positive("trajectories", 200.0, "a count")?.round() as usize;
        if trajectories == 0 {
            return Err(format!("{file}: study.trajectories: release at least one colloid, e.g. trajectories = 200"));
        }
        let seed = study.positive("seed", s.integrator.seed.max(1) as f64, "an integer")? as u64;
        let twin = match base.profile.and_then(|p| p.barrier) {
            Some(_) if s.double_layer.is_some() => {
                let mut twin = study.clone();
                twin.scene.double_layer = None;
                Some(Box::new(prepare(&twin)?))
            }
            _ => None,
        };
        Method::MonteCarlo { trajectories, seed, twin }
    };
    Ok(Prepared { study: study.clone(), setup, base, release })
}

impl super::work::Work for Prepared {
    type Unit = Unit;
    type Output = Filtration;
    const KIND: &'static str = "filtration";

    fn prepare(study: &StudyFile, _out: &std::path::Path, _progress: bool) -> Result<Prepared, String> {
        prepare(study)
    }

    fn units(&self) -> usize {
        match self.release {
            Method::Bisection => 1,
            Method::MonteCarlo { trajectories, .. } => trajectories,
        }
    }

    fn unit(&self, k: usize) -> Result<Unit, String> {
        match &self.release {
            Method::Bisection => {
                let (bracket, releases) = bisection(&self.study, &self.setup, self.base.release_radius)?;
                Ok(Unit::Bisection { bracket, releases })
            }
            Method::MonteCarlo { twin, .. } => Ok(Unit::Colloid {
                release: self.colloid(k)?,
                favourable: twin.as_ref().map(|t| t.colloid(k)).transpose()?,
            }),
        }
    }

    fn finish(&self, units: Vec<Unit>) -> Result<Filtration, String> {
        let base = self.base.clone();
        let ac = base.collector_radius;
        let (mut releases, mut favourable) = (Vec::new(), Vec::new());
        for unit in units {
            match unit {
                Unit::Bisection { bracket: (lo, hi), releases } => {
                    let bracket = ((lo / ac).powi(2), (hi / ac).powi(2));
                    let eta = (0.5 * (lo + hi) / ac).powi(2);
                    return Ok(base.with(eta, bracket, "bisection on the release radius (deterministic)", releases));
                }
                Unit::Colloid { release, favourable: f } => {
                    releases.push(release);
                    favourable.extend(f);
                }
            }
        }
        self.outer_tenth(&releases)?;
        let n = releases.len();
        let captured = releases.iter().filter(|r| r.fate == Fate::Captured).count();
        let scale = (base.release_radius / ac).powi(2);
        let (lo, hi) = wilson(captured, n);
        let attachment = match &self.release {
            Method::MonteCarlo { twin: Some(twin), .. } => {
                twin.outer_tenth(&favourable)?;
                Some(attachment::attachment(&releases, &favourable, scale))
            }
            _ => None,
        };
        let eta = scale * captured as f64 / n as f64;
        let method = "Monte Carlo over the release tube (Brownian)";
        Ok(Filtration { attachment, ..base.with(eta, (lo * scale, hi * scale), method, releases) })
    }

    fn write(output: &Filtration, out: &std::path::Path) -> Result<(), String> {
        output::write(output, out)
    }

    fn write_sweep(key: &str, values: &[f64], outputs: &[Filtration], out: &std::path::Path) -> Result<(), String> {
        output::sweep(key, values, outputs, out)
    }

    fn report(r: &Filtration) -> String {
        output::report(r)
    }

    fn line(r: &Filtration) -> String {
        output::line(r)
    }
}

impl Filtration {
    /// `self` with the outcome: `eta_0` and its interval (collector-area basis), and the releases counted.
    fn with(self, eta: f64, (lo, hi): (f64, f64), method: &'static str, releases: Vec<Release>) -> Filtration {
        let count = |f: Fate| releases.iter().filter(|r| r.fate == f).count();
        let cell = |eta: f64| self.cell_radius.map(|b| eta * (self.collector_radius / b).powi(2));
        let scale = (self.release_radius / self.collector_radius).powi(2);
        Filtration {
            efficiency: eta,
            efficiency_cell: cell(eta),
            ci_low: lo,
            ci_high: hi,
            method,
            released: releases.len(),
            captured: count(Fate::Captured),
            escaped: count(Fate::Escaped),
            timed_out: count(Fate::TimedOut),
            retained: count(Fate::Retained),
            efficiency_secondary: scale * count(Fate::Retained) as f64 / releases.len() as f64,
            releases,
            ..self
        }
    }
}

impl Prepared {
    /// Brownian colloid `k`: its release point and noise from its own seed.
    fn colloid(&self, k: usize) -> Result<Release, String> {
        let Method::MonteCarlo { seed, .. } = self.release else { unreachable!("colloids are Monte Carlo units") };
        let mut rng =
            rand_chacha::ChaCha8Rng::seed_from_u64(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(k as u64));
        let (u, phi) = (rng.random::<f64>(), rng.random::<f64>() * std::f64::consts::TAU);
        trajectory(&self.study, &self.setup, self.base.release_radius * u.sqrt(), phi, rng.random::<u64>())
    }

    /// A capture from the outer tenth of the release tube means the tube is too narrow to hold the captures.
    fn outer_tenth(&self, releases: &[Release]) -> Result<(), String> {
        let rim = self.base.release_radius;
        let captured = releases.iter().filter(|r| r.fate == Fate::Captured).map(|r| r.tube_radius);
        match captured.reduce(f64::max) {
            Some(r) if r > 0.9 * rim => Err(format!(
                "{}: study.release_radius: a colloid from the outer tenth of the release tube ({r:e} of {rim:e} m) \
                 was captured; release over a wider tube",
                self.study.file
            )),
            _ => Ok(()),
        }
    }
}

/// Without Brownian motion: bisection on the release radius for the limiting stream tube (module docs); the
/// bracket of the limiting radius (m) and the releases followed.
fn bisection(study: &StudyFile, setup: &Setup, rim: f64) -> Result<((f64, f64), Vec<Release>), String> {
    let mut releases = Vec::new();
    let mut follow = |rho: f64| -> Result<bool, String> {
        let r = trajectory(study, setup, rho, 0.0, study.scene.integrator.seed)?;
        let captured = r.fate == Fate::Captured;
        releases.push(r);
        Ok(captured)
    };
    if follow(rim)? {
        return Err(format!(
            "{}: study.release_radius: a colloid released at its rim ({rim:e} m) is captured; release over a wider tube",
            study.file
        ));
    }
    let bracket = super::bisect(0.0, rim, 1e-4, follow)?;
    Ok((bracket, releases))
}

/// The numbers the correlations are made of, from the study's scene and collector.
fn filter(study: &StudyFile, collector: &Collector) -> Filter {
    let s = &study.scene;
    let p = &s.particles[0];
    let e = collector.velocity.normalize();
    Filter {
        particle_radius: p.radius,
        collector_radius: collector.radius,
        a_s: collector.a_s(),
        gamma: collector.gamma,
        speed: collector.velocity.norm(),
        viscosity: s.fluid.viscosity,
        kt: crate::system::K_B * s.fluid.temperature,
        hamaker: s.van_der_waals.as_ref().map_or(0.0, |v| v.hamaker),
        buoyant_weight_density: (p.density - s.fluid.density) * Vector3::from(s.gravity.acceleration).dot(&e),
    }
}

/// Wilson's 95 % score interval of a binomial proportion `k / n`.
pub fn wilson(k: usize, n: usize) -> (f64, f64) {
    let (z, n) = (1.959_963_984_540_054, n as f64);
    let p = k as f64 / n;
    let d = 1.0 + z * z / n;
    let centre = (p + z * z / (2.0 * n)) / d;
    let half = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / d;
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// One colloid released on the stream tube of far-upstream radius `rho` at azimuth `phi`, with noise `seed`.
fn trajectory(study: &StudyFile, setup: &Setup, rho: f64, phi: f64, seed: u64) -> Result<Release, String> {
    let mut scene = study.scene.clone();
    scene.particles.truncate(1);
    let x0 = setup.release(rho, phi);
    scene.particles[0].position = [x0.x, x0.y, x0.z];
    scene.integrator.seed = seed;
    let mut sim = scene.simulation();
    let (c, ac, a) = (&setup.collector, setup.collector.radius, scene.particles[0].radius);
    let e = c.velocity.normalize();
    loop {
        sim.step().map_err(|err| format!("{}: the colloid from tube radius {rho:e} m failed: {err}", study.file))?;
        let d = sim.system.state.positions[0] - c.centre;
        let t = sim.system.state.time;
        let fate = if d.norm() - ac - a < setup.floor {
            Fate::Captured
        } else if d.norm() > setup.reach && d.dot(&e) > 0.0 {
            // out of the downstream half only: a Brownian colloid released on the surface crosses it back
            // and forth at once, and one that wanders out upstream is carried back by the approach stream
            Fate::Escaped
        } else if t > setup.max_time {
            let gap = d.norm() - ac - a;
            match setup.well {
                Some((inner, outer)) if gap > inner && gap < outer => Fate::Retained,
                _ => Fate::TimedOut,
            }
        } else {
            continue;
        };
        let angle = (fate == Fate::Captured).then(|| (-d.normalize().dot(&e)).clamp(-1.0, 1.0).acos().to_degrees());
        return Ok(Release { tube_radius: rho, fate, time: t, angle });
    }
}
