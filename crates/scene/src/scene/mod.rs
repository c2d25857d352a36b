//! Scenes: TOML files in SI units, their defaults, `--set` overrides and every check on them.
//!
//! The key names are the public contract documented in docs/scenes.md. Reading goes
//! text -> TOML table -> overrides -> typed [`Scene`] (with defaults filled) -> checks -> [`System`].

mod checks;
pub mod error;
mod generate;
mod overrides;
mod parse;
mod reader;
pub mod solver;
#[cfg(test)]
mod tests;

pub use error::SceneError;

use dhd_core::flow::{Collector, Shear, Uniform};
use dhd_core::geometry::Surface;
use dhd_core::hydro::lubrication::LubricationParams;
use dhd_core::hydro::stokes;
use dhd_core::hydro::twobody::table::XI_MAX;
use dhd_core::hydro::Model;
use dhd_core::integrate::Scheme;
use dhd_core::system::{Fluid, Particle, State, System};
use nalgebra::{UnitQuaternion, Vector3};
use reader::{Origin, Tab};
use serde::Serialize;
use std::path::Path;

/// `[fluid]`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct FluidSpec {
    /// Pa s, required.
    pub viscosity: f64,
    /// kg/m^3, default 0.
    pub density: f64,
    /// K, default 0 (non-Brownian).
    pub temperature: f64,
    /// m/s, default 0.
    pub velocity: [f64; 3],
}

/// `[flow]`: the undisturbed flow (`fluid.velocity` is the short form of a uniform one).
#[derive(Clone, Debug, Serialize, PartialEq)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum FlowSpec {
    /// `u_inf = velocity` (m/s).
    Uniform { velocity: [f64; 3] },
    /// `u_inf = rate ((x - origin) . gradient_direction) velocity_direction` (1/s, unit vectors, m).
    Shear { rate: f64, velocity_direction: [f64; 3], gradient_direction: [f64; 3], origin: [f64; 3] },
    /// Happel's (1958) sphere-in-cell flow past a collector of `radius` at `centre` in a bed of `porosity`,
    /// approach (superficial) `velocity` (m, m, -, m/s; docs/physics.md §10). The collector is a fixed sphere
    /// that the hydrodynamics sees (`rpy`, `rpy+lubrication`) and, with `collector_material`, that particles
    /// touch.
    Happel {
        centre: [f64; 3],
        radius: f64,
        porosity: f64,
        velocity: [f64; 3],
        #[serde(skip_serializing_if = "Option::is_none")]
        collector_material: Option<String>,
    },
    /// Stokes flow past an isolated fixed sphere (Happel's at porosity 1), the same collector.
    Sphere {
        centre: [f64; 3],
        radius: f64,
        velocity: [f64; 3],
        #[serde(skip_serializing_if = "Option::is_none")]
        collector_material: Option<String>,
    },
}

impl FlowSpec {
    /// A collector flow's `(centre, radius, cell radius, approach velocity)` (infinite cell for `sphere`).
    pub fn collector(&self) -> Option<([f64; 3], f64, f64, [f64; 3])> {
        match self {
            FlowSpec::Happel { centre, radius, porosity, velocity, .. } => {
                Some((*centre, *radius, radius / (1.0 - porosity).cbrt(), *velocity))
            }
            FlowSpec::Sphere { centre, radius, velocity, .. } => Some((*centre, *radius, f64::INFINITY, *velocity)),
            _ => None,
        }
    }

    /// The collector as a fixed sphere, if the flow has one.
    pub fn ball(&self) -> Option<dhd_core::geometry::Ball> {
        let (c, radius, _, _) = self.collector()?;
        Some(dhd_core::geometry::Ball { centre: Vector3::new(c[0], c[1], c[2]), radius })
    }

    /// The collector's contact material (`collector_material`), if any.
    pub fn collector_material(&self) -> Option<&str> {
        match self {
            FlowSpec::Happel { collector_material, .. } | FlowSpec::Sphere { collector_material, .. } => {
                collector_material.as_deref()
            }
            _ => None,
        }
    }
}

/// One `[[forces]]` entry: a force field acting on every particle.
#[derive(Clone, Debug, Serialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ForceSpec {
    /// `F_i = -stiffness (x_i - centre)` (N/m, m): an optical trap.
    HarmonicTrap { centre: [f64; 3], stiffness: f64 },
}

/// `[gravity]`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct GravitySpec {
    /// m/s^2, default 0.
    pub acceleration: [f64; 3],
}

/// `[hydrodynamics]`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct HydroSpec {
    /// Default [`Model::Rpy`].
    pub model: Model,
    /// Smallest relative gap `2 h / (a_i + a_j)` seen by lubrication (surface roughness), default 1e-3.
    pub roughness: f64,
    /// Largest relative gap at which pairs get near-field corrections, default 4.
    pub lubrication_cutoff: f64,
    /// Keep the hydrodynamic matrices and their factors across steps until a particle has moved this
    /// fraction of its radius, default 0 (recompute every step). The error is first order in the
    /// distance (README, "Performance").
    pub reuse_distance: f64,
    /// Spheres closer than this relative gap to another of a group are one group; far-apart groups get dense
    /// hydrodynamics of their own, coupled through the far field ([`dhd_core::hydro::blocks`]). Default 0 (one
    /// dense block).
    pub block_gap: f64,
    /// Dense matrices or none (`iterative`: `rpy` without a matrix; docs/methods.md, "Large N"); default
    /// `auto`, resolved when the scene is read ([`solver::choose`]).
    pub solver: solver::Solver,
    /// Why the solver was chosen, for `dhd check`.
    #[serde(skip)]
    pub solver_reason: solver::Reason,
    /// The iterative solver's relative residual of the solves (CG), default 1e-6.
    pub tolerance: f64,
    /// The iterative solver's relative change at which the Brownian square root (Lanczos) stops, default 1e-3.
    pub noise_tolerance: f64,
    /// Blobs per sphere of `model = "multiblob"` (42, 162 or 642; default 42); the model holds the shell,
    /// this keeps it in the resolved scene.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub blobs_per_sphere: Option<u64>,
}

/// `[plan]`: what `hydrodynamics.model = "auto"` and `integrator.scheme = "auto"` plan by (docs/planner.md).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct PlanSpec {
    /// Relative error budget on the velocities and the observables, default 0.01.
    pub tolerance: f64,
    /// The model the answer must agree with; default `rpy+lubrication`, or `stokesian` where close clusters
    /// of three or more spheres make the pairwise near field over-count (docs/planner.md).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference: Option<Model>,
    /// `hydrodynamics.model = "auto"` (a resolved scene names the chosen model instead).
    #[serde(skip)]
    pub auto_model: bool,
    /// `integrator.scheme = "auto"`.
    #[serde(skip)]
    pub auto_scheme: bool,
}

impl PlanSpec {
    /// The models a plan can take as its reference.
    pub const REFERENCES: [&'static str; 4] = ["stokesian", "rpy+lubrication", "rpy", "free-draining"];
}

impl Default for PlanSpec {
    fn default() -> Self {
        PlanSpec { tolerance: 0.01, reference: None, auto_model: false, auto_scheme: false }
    }
}

/// `[integrator]`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct IntegratorSpec {
    /// Default [`Scheme::DragImplicit`].
    pub scheme: Scheme,
    /// s, required.
    pub dt: f64,
    /// required.
    pub steps: u64,
    /// default 1.
    pub seed: u64,
    /// Sub-steps per Hertz collision time while contacts are active or imminent, default 50 (at least 50).
    pub substeps_per_collision: f64,
    /// Fraction of its radius a particle may move during sub-steps before hydrodynamics is recomputed, default 0.1.
    pub hydro_refresh: f64,
    /// Keep `kT div M` when `dt >> tau` (docs/physics.md §5.5; `integrate::drift`), default true. `false` only
    /// to see the error it prevents.
    pub drift_correction: bool,
}

/// `[materials.NAME]`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct MaterialSpec {
    /// Young's modulus, Pa.
    pub young: f64,
    pub poisson: f64,
    /// Viscoelastic dissipative constant A, s; default 0.
    pub damping: f64,
    /// Coulomb friction coefficient; default 0.
    pub friction: f64,
    /// Viscous tangential coefficient gamma_t, N s/m; default 0.
    pub tangential_damping: f64,
    /// Free spheres of sticky materials merge into one rigid body when they touch; default false.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub sticky: bool,
    /// Surface potential for the double layer (`[double_layer]`), V; none: uncharged.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub surface_potential: Option<f64>,
}

/// `[double_layer]`: the electrolyte of the double-layer repulsion (docs/physics.md §11.1).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct DoubleLayerSpec {
    /// Debye length, m (from `ionic_strength` if that is given instead).
    pub debye_length: f64,
    /// Relative permittivity of the fluid; default 78.5 (water at 25 C).
    pub relative_permittivity: f64,
    /// Valence of the symmetric electrolyte's ions; default 1.
    pub valence: f64,
    /// Temperature of the ions, K; default the fluid's.
    pub temperature: f64,
    /// `"linear_superposition"` (default, any potential) or `"constant_potential"` (Hogg, Healy & Fuerstenau;
    /// low potentials).
    pub model: String,
}

/// `[van_der_waals]`: attraction between every pair of spheres, and between spheres and every wall and the
/// collector (docs/physics.md §11.2).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct VanDerWaalsSpec {
    /// Hamaker constant, J (required; negative for a repulsive medium).
    pub hamaker: f64,
    /// Gregory's (1981) retardation wavelength, m; default 0 (unretarded, Hamaker's full expressions).
    pub retardation_wavelength: f64,
    /// Surface gap beyond which pairs are skipped, m; default four times the largest particle radius.
    pub cutoff: f64,
    /// Born-like floor of the gaps, m; default `hydrodynamics.roughness` times the pair's mean radius.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub minimum_gap: Option<f64>,
}

/// `[[walls]]`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct WallSpec {
    pub point: [f64; 3],
    /// Unit normal pointing into the particles' region (normalised on reading).
    pub normal: [f64; 3],
    /// The material particles collide with; none: the wall is not a contact wall.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// A no-slip plane that the hydrodynamics sees (docs/physics.md §10); default false.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub hydrodynamic: bool,
}

impl WallSpec {
    pub fn plane(&self) -> dhd_core::geometry::Plane {
        dhd_core::geometry::Plane { point: Vector3::from(self.point), normal: Vector3::from(self.normal) }
    }
}

/// `[output]`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct OutputSpec {
    /// Steps between frames, default 100 (frame 0 is always written).
    pub every: u64,
    /// Output formats: any of "xyz", "csv", "h5md" (the last needs the `hdf5` build feature); default xyz, csv.
    pub format: Vec<String>,
    /// Steps between checkpoints (`checkpoint.json`), default 1000; 0 writes none (an interrupt still does).
    pub checkpoint_every: u64,
    /// Time (s) of the frame drawn in `force_network.png`; default: the frame with the strongest contact force.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub network_time: Option<f64>,
    /// Volume of suspension the particles fill, m^3 (`stokesian`): `observables.csv` then gives the relative
    /// viscosity `1 + sum_i S_i : E_inf / (2 mu E_inf : E_inf V)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub volume: Option<f64>,
}

/// One `[[particles]]` entry (generators expand into these).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct ParticleSpec {
    pub position: [f64; 3],
    pub radius: f64,
    pub density: f64,
    pub velocity: [f64; 3],
    pub angular_velocity: [f64; 3],
    pub force: [f64; 3],
    pub torque: [f64; 3],
    /// Orientation quaternion (x, y, z, w), default identity.
    pub orientation: [f64; 4],
    /// Contact material name; without one the particle has no contact forces.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// A fixed sphere has no degrees of freedom: it stays put, but takes part in hydrodynamics and contact.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub fixed: bool,
    /// The `[bodies.NAME]` this sphere is a member of.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub body: Option<String>,
}

/// `[bodies.NAME]`: a rigid body of the particles with `body = "NAME"` (docs/physics.md §9).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct BodySpec {
    /// `"rigid"`: the members are glued, one rigid body; `"distance"`: every centre distance fixed, each
    /// member spinning freely.
    pub joint: String,
    /// How a distance joint is held: `"frame"` (the default: frame coordinates and free spins, exact at any
    /// step) or `"seed"` (the seed's HydroRattle iteration on free spheres, for comparison).
    pub joint_solver: String,
    /// A rigid body's own friction: `"model"` (the default: `K^T R K` of the scene's model every step) or
    /// `"converged"` (computed once for the body alone with `multiblob` and turned with it; the model's
    /// couples it to the rest: docs/physics.md §9).
    pub friction: String,
    /// Velocity of the centre of mass, m/s.
    pub velocity: [f64; 3],
    /// Angular velocity, rad/s.
    pub angular_velocity: [f64; 3],
}

/// A fully resolved scene: every default filled in, every generator expanded.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Scene {
    /// `[plan]`: the error budget of `auto` (docs/planner.md).
    #[serde(rename = "plan")]
    pub budget: PlanSpec,
    /// What `auto` chose and why, when the scene asked for it (not a key: `run.json` records it).
    #[serde(skip)]
    pub plan: Option<crate::plan::Plan>,
    pub fluid: FluidSpec,
    pub gravity: GravitySpec,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flow: Option<FlowSpec>,
    pub hydrodynamics: HydroSpec,
    pub integrator: IntegratorSpec,
    pub output: OutputSpec,
    pub materials: std::collections::BTreeMap<String, MaterialSpec>,
    pub walls: Vec<WallSpec>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub forces: Vec<ForceSpec>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub double_layer: Option<DoubleLayerSpec>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub van_der_waals: Option<VanDerWaalsSpec>,
    pub particles: Vec<ParticleSpec>,
    #[serde(skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub bodies: std::collections::BTreeMap<String, BodySpec>,
}

/// Largest initial overlap accepted, as a fraction of the smaller radius.
pub const MAX_INITIAL_OVERLAP: f64 = 1e-3;

impl Scene {
    /// Reads a scene file and applies `--set KEY=VALUE` overrides.
    pub fn load(path: &Path, sets: &[String]) -> Result<Scene, SceneError> {
        let file = path.display().to_string();
        let bytes = std::fs::read(path)
            .map_err(|e| SceneError::new(&file, "", None, format!("cannot read the scene file: {e}")))?;
        let text = String::from_utf8(bytes).map_err(|e| {
            SceneError::new(
                &file,
                "",
                None,
                format!(
                    "not UTF-8 text (invalid byte at offset {}); save the scene as UTF-8",
                    e.utf8_error().valid_up_to()
                ),
            )
        })?;
        Scene::parse(&text, &file, sets)
    }

    /// Parses scene text; `file` names it in errors.
    pub fn parse(text: &str, file: &str, sets: &[String]) -> Result<Scene, SceneError> {
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
            let msg = e.message().replace('\n', " ");
            let line = e.span().map(|s| 1 + text[..s.start.min(text.len())].matches('\n').count());
            let at = line.map(|l| format!(" at line {l}")).unwrap_or_default();
            SceneError::new(file, "", None, format!("TOML syntax error{at}: {msg}"))
        })?;
        Scene::from_table(table, file, sets)
    }

    /// Reads a scene from its parsed table (the Python package's `Scene(dict)`): the same keys, defaults
    /// and errors as a file; `file` names it in errors.
    pub fn from_table(table: toml::Table, file: &str, sets: &[String]) -> Result<Scene, SceneError> {
        // read again (`auto`) with the plan's choices after the user's sets
        let read = |extra: &[String]| {
            let mut table = table.clone();
            let all: Vec<String> = sets.iter().chain(extra).cloned().collect();
            let overridden = overrides::apply(&mut table, &all)?;
            let origin = Origin { file: file.to_string(), overridden };
            let scene = parse::read(&Tab::root(&origin, &table))?;
            scene.check_geometry(file)?;
            Ok(scene)
        };
        let scene = read(&[])?;
        if !(scene.budget.auto_model || scene.budget.auto_scheme) {
            return Ok(scene);
        }
        crate::plan::resolve(scene, &read)
    }

    pub fn model(&self) -> Model {
        self.hydrodynamics.model
    }

    pub fn lubrication(&self) -> LubricationParams {
        LubricationParams { roughness: self.hydrodynamics.roughness, cutoff: self.hydrodynamics.lubrication_cutoff }
    }

    /// The contact model, if any particle has a material.
    pub fn contact(&self) -> Option<dhd_core::contact::Contact> {
        use dhd_core::contact::{Contact, Material, Wall};
        let mat = |name: &str| {
            let m = &self.materials[name];
            Material {
                young: m.young,
                poisson: m.poisson,
                damping: m.damping,
                friction: m.friction,
                tangential_damping: m.tangential_damping,
                sticky: m.sticky,
            }
        };
        let materials: Vec<Option<Material>> = self.particles.iter().map(|p| p.material.as_deref().map(mat)).collect();
        if materials.iter().all(|m| m.is_none()) {
            return None;
        }
        let mut walls: Vec<Wall> = self
            .walls
            .iter()
            .filter_map(|w| {
                w.material.as_deref().map(|m| Wall { surface: Surface::Plane(w.plane()), material: mat(m) })
            })
            .collect();
        // the collector is the last contact surface (its index in contacts.csv is the number of contact walls)
        if let Some(flow) = &self.flow {
            if let (Some(ball), Some(m)) = (flow.ball(), flow.collector_material()) {
                walls.push(Wall { surface: Surface::Ball(ball), material: mat(m) });
            }
        }
        Some(Contact::new(materials, walls, self.integrator.substeps_per_collision))
    }

    /// The van der Waals force of `[van_der_waals]`, if any: every sphere pair, every wall and the collector.
    pub fn van_der_waals(&self) -> Option<dhd_core::forces::van_der_waals::VanDerWaals> {
        let v = self.van_der_waals.as_ref()?;
        let mut surfaces: Vec<Surface> = self.walls.iter().map(|w| Surface::Plane(w.plane())).collect();
        surfaces.extend(self.flow.as_ref().and_then(FlowSpec::ball).map(Surface::Ball));
        Some(dhd_core::forces::van_der_waals::VanDerWaals::new(
            v.hamaker,
            v.retardation_wavelength,
            v.cutoff,
            v.minimum_gap,
            self.hydrodynamics.roughness,
            surfaces,
        ))
    }

    /// The double-layer force of `[double_layer]` between the charged materials, if any.
    pub fn double_layer(&self) -> Option<dhd_core::forces::double_layer::DoubleLayer> {
        let d = self.double_layer.as_ref()?;
        let psi = |m: &Option<String>| m.as_ref().and_then(|m| self.materials[m].surface_potential);
        let potentials = self.particles.iter().map(|p| psi(&p.material)).collect();
        let mut walls: Vec<(Surface, f64)> =
            self.walls.iter().filter_map(|w| psi(&w.material).map(|v| (Surface::Plane(w.plane()), v))).collect();
        if let Some(flow) = &self.flow {
            let collector = flow.collector_material().map(|m| Some(m.to_string()));
            if let (Some(ball), Some(v)) = (flow.ball(), collector.as_ref().and_then(psi)) {
                walls.push((Surface::Ball(ball), v));
            }
        }
        let mut force = dhd_core::forces::double_layer::DoubleLayer::new(
            d.debye_length,
            d.relative_permittivity,
            d.valence,
            d.temperature,
            potentials,
            walls,
        );
        if d.model == "constant_potential" {
            force.model = dhd_core::forces::double_layer::Potential::Constant;
        }
        Some(force)
    }

    /// The simulation this scene describes, at time 0.
    pub fn simulation(&self) -> dhd_core::simulation::Simulation {
        let mut system = self.system();
        self.converge_own_frictions(&mut system);
        let mut forces = dhd_core::forces::for_system(&system);
        for f in &self.forces {
            match f {
                ForceSpec::HarmonicTrap { centre, stiffness } => {
                    forces.push(Box::new(dhd_core::forces::HarmonicTrap {
                        centre: Vector3::from(*centre),
                        stiffness: *stiffness,
                    }))
                }
            }
        }
        if let Some(d) = self.double_layer() {
            forces.push(Box::new(d));
        }
        if let Some(v) = self.van_der_waals() {
            forces.push(Box::new(v));
        }
        if let Some(c) = self.contact() {
            forces.push(Box::new(c));
        }
        let mut scheme = self.integrator.scheme.build();
        scheme.set_drift_correction(self.integrator.drift_correction);
        use dhd_core::simulation::Simulation;
        let factor_r = Simulation::factors_resistance(&system, &*scheme);
        let gap = self.hydrodynamics.block_gap;
        let hydro = match self.hydrodynamics.solver {
            solver::Solver::Iterative => dhd_core::hydro::Hydrodynamics::matrix_free(
                &system,
                factor_r,
                (self.hydrodynamics.tolerance, self.hydrodynamics.noise_tolerance),
                (self.model() == Model::RpyLubrication).then(|| self.lubrication()),
            ),
            _ => dhd_core::hydro::Hydrodynamics::in_blocks(self.model(), &system, factor_r, self.lubrication(), gap),
        };
        let mut sim =
            Simulation::with_hydrodynamics(system, hydro, forces, scheme, self.integrator.dt, self.integrator.seed);
        sim.refresh = self.integrator.hydro_refresh;
        sim.reuse = self.hydrodynamics.reuse_distance;
        let seed: Vec<Vec<usize>> =
            self.bodies.iter().filter(|(_, b)| b.joint_solver == "seed").map(|(name, _)| self.members(name)).collect();
        if !seed.is_empty() {
            let s = &sim.system;
            sim.rattle = Some(dhd_core::rattle::Rattle::new(&seed, &s.particles, &s.state.positions));
        }
        sim
    }

    /// Gives the rigid bodies with `friction = "converged"` their own friction ([`dhd_core::hydro::own_friction`]);
    /// a body whose computation fails keeps the model's, with a warning.
    fn converge_own_frictions(&self, system: &mut System) {
        let framed = self.bodies.values().filter(|b| b.joint_solver != "seed");
        let converged: Vec<bool> = framed.map(|b| b.friction == "converged").collect();
        if !converged.contains(&true) {
            return;
        }
        let mut bodies: Vec<_> = system.kinematics.bodies().map(|(_, b)| b.clone()).collect();
        for (body, _) in bodies.iter_mut().zip(&converged).filter(|(_, &c)| c) {
            if body.members.len() > 10 {
                eprintln!(
                    "dhd: computing the own friction of a body of {} spheres with multiblob ...",
                    body.members.len()
                );
            }
            let at = dhd_core::hydro::own_friction::set_converged(system, body, self.model(), self.lubrication());
            if let Err(e) = at {
                eprintln!("warning: a body keeps the model's own friction: {e}");
            }
        }
        let fixed: Vec<bool> = (0..system.len()).map(|i| system.kinematics.is_fixed(i)).collect();
        system.kinematics = std::sync::Arc::new(dhd_core::kinematics::Kinematics::with_bodies(&fixed, bodies));
    }

    /// The particles with `body = name`, in order.
    fn members(&self, name: &str) -> Vec<usize> {
        (0..self.particles.len()).filter(|&i| self.particles[i].body.as_deref() == Some(name)).collect()
    }

    /// The resolved scene as TOML: loading it gives the same scene.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a resolved scene always serialises")
    }

    /// The system at time 0.
    pub fn system(&self) -> System {
        let v3 = |a: [f64; 3]| Vector3::new(a[0], a[1], a[2]);
        let f = &self.fluid;
        let fluid = Fluid { viscosity: f.viscosity, density: f.density, temperature: f.temperature };
        let flow: std::sync::Arc<dyn dhd_core::flow::Flow> = match &self.flow {
            None => std::sync::Arc::new(Uniform { velocity: v3(f.velocity) }),
            Some(FlowSpec::Uniform { velocity }) => std::sync::Arc::new(Uniform { velocity: v3(*velocity) }),
            Some(FlowSpec::Happel { centre, radius, porosity, velocity, .. }) => {
                std::sync::Arc::new(Collector::happel(v3(*centre), *radius, *porosity, v3(*velocity)))
            }
            Some(FlowSpec::Sphere { centre, radius, velocity, .. }) => {
                std::sync::Arc::new(Collector::sphere(v3(*centre), *radius, v3(*velocity)))
            }
            Some(FlowSpec::Shear { rate, velocity_direction, gradient_direction, origin }) => {
                std::sync::Arc::new(Shear {
                    rate: *rate,
                    velocity_direction: v3(*velocity_direction),
                    gradient_direction: v3(*gradient_direction),
                    origin: v3(*origin),
                })
            }
        };
        let particles: Vec<Particle> = self
            .particles
            .iter()
            .map(|p| Particle { radius: p.radius, density: p.density, force: v3(p.force), torque: v3(p.torque) })
            .collect();
        let mut velocity = Vec::with_capacity(6 * self.particles.len());
        for p in &self.particles {
            velocity.extend_from_slice(&p.velocity);
            velocity.extend_from_slice(&p.angular_velocity);
        }
        let state = State {
            positions: self.particles.iter().map(|p| v3(p.position)).collect(),
            orientations: self
                .particles
                .iter()
                .map(|p| {
                    let [x, y, z, w] = p.orientation;
                    UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z))
                })
                .collect(),
            velocity,
            step: 0,
            time: 0.0,
        };
        let fixed: Vec<bool> = self.particles.iter().map(|p| p.fixed).collect();
        let mut state = state;
        let mut bodies = Vec::new();
        for (name, spec) in &self.bodies {
            let joint = match spec.joint.as_str() {
                "distance" => dhd_core::body::Joint::Distance,
                _ => dhd_core::body::Joint::Rigid,
            };
            let body = dhd_core::body::Body::new(self.members(name), joint, &particles, &state.positions);
            body.spread(&body.moving(&v3(spec.velocity), &v3(spec.angular_velocity)), &mut state.velocity);
            // the seed's solver holds its members as free spheres ([`Scene::simulation`])
            if spec.joint_solver != "seed" {
                bodies.push(body);
            }
        }
        let kinematics = std::sync::Arc::new(dhd_core::kinematics::Kinematics::with_bodies(&fixed, bodies));
        let walls = self.walls.iter().filter(|w| w.hydrodynamic).map(WallSpec::plane).collect();
        let collector = self.flow.as_ref().and_then(FlowSpec::ball);
        System { fluid, flow, kinematics, gravity: v3(self.gravity.acceleration), walls, collector, particles, state }
    }

    /// Two particles that start overlapped by more than [`MAX_INITIAL_OVERLAP`] are an error.
    /// Uses a uniform grid of cell size `2 a_max`, so the check is O(N).
    fn check_geometry(&self, file: &str) -> Result<(), SceneError> {
        let known = || self.materials.keys().map(|k| k.as_str()).collect::<Vec<_>>().join(", ");
        let unknown = |key: String, name: &str| {
            let hint = match error::nearest(name, self.materials.keys().map(|k| k.as_str())) {
                Some(n) => format!("no [materials.{name}]; did you mean \"{n}\"? (known: {})", known()),
                None => {
                    format!("no [materials.{name}]; define it, e.g. [materials.{name}] young = 4.0e7, poisson = 0.4")
                }
            };
            SceneError::new(file, &key, Some(format!("\"{name}\"")), hint)
        };
        for (i, q) in self.particles.iter().enumerate() {
            if let Some(m) = &q.material {
                if !self.materials.contains_key(m) {
                    return Err(unknown(format!("particles.{i}.material"), m));
                }
            }
        }
        if let Some(m) = self.flow.as_ref().and_then(FlowSpec::collector_material) {
            if !self.materials.contains_key(m) {
                return Err(unknown("flow.collector_material".into(), m));
            }
        }
        for (k, w) in self.walls.iter().enumerate() {
            if let Some(m) = w.material.as_deref().filter(|m| !self.materials.contains_key(*m)) {
                return Err(unknown(format!("walls.{k}.material"), m));
            }
            for (i, q) in self.particles.iter().enumerate() {
                let dist: f64 = (0..3).map(|c| (q.position[c] - w.point[c]) * w.normal[c]).sum();
                if dist < q.radius * (1.0 - MAX_INITIAL_OVERLAP) {
                    return Err(SceneError::new(
                        file,
                        &format!("particles.{i}.position"),
                        None,
                        format!(
                            "particle {i} starts {} wall {k} (centre {dist:e} m from the plane, radius {:e} m); move it to the side the normal points to",
                            if dist < 0.0 { "behind" } else { "overlapping" },
                            q.radius
                        ),
                    ));
                }
            }
        }
        if let Some((centre, radius, cell, _)) = self.flow.as_ref().and_then(FlowSpec::collector) {
            for (i, q) in self.particles.iter().enumerate() {
                let dist = (0..3).map(|c| (q.position[c] - centre[c]).powi(2)).sum::<f64>().sqrt();
                let problem = if dist < radius + q.radius * (1.0 - MAX_INITIAL_OVERLAP) {
                    format!(
                        "particle {i} starts overlapping the collector (centre {dist:e} m from the collector's, radii {radius:e} and {:e} m); move it out",
                        q.radius
                    )
                } else if dist > cell {
                    format!(
                        "particle {i} starts outside Happel's cell (centre {dist:e} m from the collector's, cell radius {cell:e} m = radius / (1 - porosity)^(1/3)); move it in"
                    )
                } else {
                    continue;
                };
                return Err(SceneError::new(file, &format!("particles.{i}.position"), None, problem));
            }
        }
        let p = &self.particles;
        let cell = 2.0 * p.iter().map(|q| q.radius).fold(0.0, f64::max);
        let key = |x: &[f64; 3]| x.map(|c| (c / cell).floor() as i64);
        let mut grid: std::collections::HashMap<[i64; 3], Vec<usize>> = std::collections::HashMap::new();
        for (i, q) in p.iter().enumerate() {
            grid.entry(key(&q.position)).or_default().push(i);
        }
        for (i, q) in p.iter().enumerate() {
            let c = key(&q.position);
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        let Some(list) = grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) else { continue };
                        for &j in list.iter().filter(|&&j| j < i) {
                            self.check_pair(file, j, i)?;
                        }
                    }
                }
            }
        }
        Ok(())
    }

    fn check_pair(&self, file: &str, j: usize, i: usize) -> Result<(), SceneError> {
        let (a, b) = (&self.particles[i], &self.particles[j]);
        // members of one rigid body may touch or overlap (a fused aggregate)
        if a.body.is_some() && a.body == b.body {
            return Ok(());
        }
        let d = (0..3).map(|k| (a.position[k] - b.position[k]).powi(2)).sum::<f64>().sqrt();
        let overlap = a.radius + b.radius - d;
        let amin = a.radius.min(b.radius);
        if overlap > MAX_INITIAL_OVERLAP * amin {
            return Err(SceneError::new(
                file,
                &format!("particles.{j}.position, particles.{i}.position"),
                None,
                format!(
                    "particles {j} and {i} overlap by {overlap:e} m ({:.3} % of the smaller radius; at most {} % is \
                     accepted); move them apart",
                    100.0 * overlap / amin,
                    100.0 * MAX_INITIAL_OVERLAP
                ),
            ));
        }
        Ok(())
    }

    /// Advisory warnings: regimes outside the model's validity, and memory use.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        let sys = self.system();
        let mu = self.fluid.viscosity;
        let mut re_max: (f64, usize) = (0.0, 0);
        for (i, p) in sys.particles.iter().enumerate() {
            let zeta = stokes::drag(mu, p.radius);
            let fg = sys.gravity * (p.mass() - self.fluid.density * p.volume());
            let u = ((fg + p.force) / zeta).norm().max(sys.state.translational(i).norm());
            let re = self.fluid.density * u * p.radius / mu;
            if re > re_max.0 {
                re_max = (re, i);
            }
        }
        // free-sphere estimate; near-field hydrodynamics is stiffer (schemes measure lambda_max themselves)
        let tau_min = stokes::tau_min(&sys);
        let dt = self.integrator.dt;
        if self.model().near_field() && self.fluid.temperature > 0.0 {
            if self.hydrodynamics.reuse_distance > 0.0 {
                w.push(format!(
                    "hydrodynamics.reuse_distance = {} holds R across steps in a Brownian near-field scene: the drift kT div M is lost and the equilibrium is biased; set 0",
                    self.hydrodynamics.reuse_distance
                ));
            }
            if !self.integrator.drift_correction && self.integrator.scheme.build().drift_method().is_some() {
                w.push("integrator.drift_correction = false: with lubrication and dt > tau the pair distribution is wrong (8x too much time at contact in pair_equilibrium)".into());
            }
        }
        let range = self.integrator.scheme.build().range();
        let scheme = self.integrator.scheme;
        if self.model() != Model::None && mu > 0.0 {
            if let Some(bound) = range.stable_below.filter(|b| dt > b * tau_min) {
                w.push(format!(
                    "scheme \"{scheme}\" is unstable for dt > {bound} tau_min = {:e} s (dt / tau_min = {:.3}): the run will be refused; use \"drag-implicit\" or \"exponential\"",
                    bound * tau_min,
                    dt / tau_min
                ));
            }
            if range.valid_above.is_some_and(|v| dt < v * tau_min) {
                w.push(format!(
                    "scheme \"{scheme}\" assumes dt >> tau, but dt / tau_min = {:.3}: inertia (the ballistic regime) is missed; use an inertial scheme",
                    dt / tau_min
                ));
            }
        }
        if matches!(self.flow, Some(FlowSpec::Shear { .. }))
            && self.particles.len() > 1
            && self.model().far_field()
            && self.model() != Model::Stokesian
        {
            w.push(
                "a shear flow with the force-torque-level models: the resistance has no strain coupling (no \
                 stresslet), so u = u_inf(x) is an exact solution and spheres follow the streamlines without \
                 disturbing each other (a pair in shear passes through itself); only Brownian and external \
                 forces make them interact (docs/physics.md §1); use \"stokesian\", whose strain force acts \
                 between spheres (§2.3)"
                    .into(),
            );
        }
        if re_max.0 > 0.1 {
            w.push(format!(
                "particle Reynolds number reaches {:.3} (particle {}): Stokes flow (fluid inertia neglected, docs/physics.md §1) \
                 is accurate only for Re_p << 1",
                re_max.0, re_max.1
            ));
        }
        w
    }
}
