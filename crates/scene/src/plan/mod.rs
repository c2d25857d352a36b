//! Model no more than a scene needs (docs/planner.md): the numbers of a scene that decide which hydrodynamic
//! interactions, noise, inertia and step it needs ([`numbers`]), the estimates of what each simplification
//! drops ([`estimates`]), what can be told of its cost before it runs ([`needs`]), and the decisions made from
//! them against the scene's error budget ([`decide`]): `hydrodynamics.model = "auto"` and
//! `integrator.scheme = "auto"` run the cheapest simplification of the reference whose estimated error stays
//! within `[plan] tolerance`.

pub mod decide;
pub mod estimates;
pub mod needs;
pub mod numbers;

pub use decide::plan;

use crate::scene::{Scene, SceneError};
use dhd_core::hydro::Model;
use dhd_core::integrate::Scheme;
use serde::Serialize;

/// One decision of a plan: what it rests on, what it chose, its estimated error and cost.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Decision {
    /// "far field", "near field", "stresslets", "noise", "drift", "inertia and scheme", "refresh", "contact".
    pub what: &'static str,
    /// The estimate and its value, in words.
    pub estimate: String,
    /// The option taken.
    pub chosen: String,
    /// Estimated relative error of the option against the reference's (0 where the reference's is kept).
    pub error: f64,
    /// Whether the scene's `auto` keys let the plan take this decision (otherwise it is advice).
    pub applied: bool,
}

/// What a plan chose for a scene, and why (`dhd plan`, and `plan` in `run.json`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plan {
    pub tolerance: f64,
    /// The model and scheme the answer must agree with.
    pub reference: Model,
    pub reference_scheme: Scheme,
    pub model: Model,
    pub scheme: Scheme,
    pub brownian: bool,
    /// Dense blocks the mobility is split into at the start (1: one block).
    pub blocks: usize,
    /// The relative gap that groups the spheres into blocks (`hydrodynamics.block_gap`; 0: one block).
    pub block_gap: f64,
    /// Pairs within the near-field cutoff at the start.
    pub near_field_pairs: usize,
    /// The near-field cutoff, relative gap `2h / (a_i + a_j)` (`None` without a near field).
    pub lubrication_cutoff: Option<f64>,
    pub reuse_distance: f64,
    /// Estimated cost of a step against the reference's (flop counts, docs/planner.md).
    pub cost: f64,
    pub decisions: Vec<Decision>,
    /// The `--set` overrides that turn the reference scene into the planned one.
    #[serde(skip)]
    pub sets: Vec<String>,
}

impl Plan {
    /// Estimated error of the plan: the sum of its decisions' (each bounds its own part).
    pub fn error(&self) -> f64 {
        self.decisions.iter().filter(|d| d.applied).map(|d| d.error).sum()
    }

    /// The plan as the lines of a table (`dhd plan`, `dhd run`).
    pub fn table(&self) -> Vec<String> {
        let mut out = vec![
            format!(
                "plan at tolerance {:e} against {} with {}: {} with {}{}, estimated error {:.2e}, cost per step {:.2e} of the reference's",
                self.tolerance,
                self.reference,
                self.reference_scheme,
                self.model,
                self.scheme,
                if self.brownian { ", Brownian" } else { ", no noise" },
                self.error(),
                self.cost
            ),
            "| decision | estimate | chosen | estimated error | taken |".into(),
            "|---|---|---|---|---|".into(),
        ];
        for d in &self.decisions {
            out.push(format!(
                "| {} | {} | {} | {:.2e} | {} |",
                d.what,
                d.estimate,
                d.chosen,
                d.error,
                if d.applied { "yes" } else { "advice (not auto)" }
            ));
        }
        out
    }
}

/// Resolves `auto`: `read(extra)` re-reads the scene file with `extra` `--set` overrides (after the user's).
/// The reference is `[plan] reference`, or by default `rpy+lubrication` (`stokesian` where a close cluster of
/// three or more spheres makes the pairwise near field over-count), stepped down to the most accurate model
/// whose matrices fit in this machine's memory.
pub fn resolve(scene: Scene, read: &dyn Fn(&[String]) -> Result<Scene, SceneError>) -> Result<Scene, SceneError> {
    let mut reference = scene;
    if reference.budget.auto_model && reference.budget.reference.is_none() {
        if needs::largest_close_cluster(&reference) >= 3 {
            if let Ok(s) = read(&reference_sets(Model::Stokesian)) {
                reference = keep_auto(s, &reference);
            }
        }
        for fallback in [Model::Rpy, Model::FreeDraining] {
            let fits = needs::available_memory().is_none_or(|m| needs::matrix_bytes(&reference) <= m);
            if fits {
                break;
            }
            if let Ok(s) = read(&reference_sets(fallback)) {
                reference = keep_auto(s, &reference);
            }
        }
    }
    if reference.budget.auto_scheme && reference.fluid.temperature > 0.0 {
        // the exact OU scheme is the reference where a step can resolve tau; beyond 10 tau_min an inertial scheme
        // would sub-step short-range forces at the thermal velocity sqrt(kT / m), so overdamped is (docs/planner.md)
        let system = reference.system();
        if reference.integrator.dt >= 10.0 * dhd_core::hydro::stokes::tau_min(&system) {
            reference.integrator.scheme = Scheme::Overdamped;
        }
    }
    let plan = plan(&reference);
    let mut resolved = read(&plan.sets)?;
    resolved.plan = Some(plan);
    Ok(resolved)
}

/// The overrides naming a reference model: one dense block (a scene's `block_gap` is the plan's to choose).
fn reference_sets(model: Model) -> [String; 2] {
    [format!("hydrodynamics.model=\"{model}\""), "hydrodynamics.block_gap=0".into()]
}

/// `scene`, read again with its reference model named, still planned as `auto` like `was`.
fn keep_auto(mut scene: Scene, was: &Scene) -> Scene {
    scene.budget.auto_model = was.budget.auto_model;
    scene.budget.auto_scheme = was.budget.auto_scheme;
    scene
}
