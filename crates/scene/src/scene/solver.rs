//! `hydrodynamics.solver`: dense matrices or the matrix-free far field (docs/methods.md, "Large N"), and
//! what `auto` picks.

use dhd_core::hydro::{Hydrodynamics, Model};
use dhd_core::integrate::Scheme;
use serde::Serialize;

/// How the hydrodynamics are solved.
#[derive(Clone, Copy, Debug, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Solver {
    /// `6N x 6N` matrices, Cholesky factors (every model).
    Dense,
    /// No matrix: RPY products by summation, Lanczos for the noise, CG for the solves (`rpy`), and the pair
    /// corrections as a sparse near field in a saddle-point solve (`rpy+lubrication`).
    Iterative,
    /// Dense up to [`CROSSOVER`] spheres and while its matrices fit in memory, else iterative where it applies.
    Auto,
}

/// Above this many spheres `auto` goes iterative: an order of magnitude faster there (a Brownian `rpy` step
/// on this machine: 0.035 s against 0.74 s at N = 1000), while the break-even near N = 70 is left to those who
/// ask for it, so that small scenes keep the dense solver's exact factors (docs/performance.md, "Dense
/// against iterative").
pub const CROSSOVER: usize = 500;

impl Solver {
    pub fn parse(name: &str) -> Option<Solver> {
        match name {
            "dense" => Some(Solver::Dense),
            "iterative" => Some(Solver::Iterative),
            "auto" => Some(Solver::Auto),
            _ => None,
        }
    }
}

/// Why a solver was chosen: text about a scene, not part of it (any two are equal, so a resolved scene,
/// which names the solver, reads back equal to the scene that chose it).
#[derive(Clone, Debug, Default)]
pub struct Reason(pub String);

impl PartialEq for Reason {
    fn eq(&self, _: &Reason) -> bool {
        true
    }
}

impl std::fmt::Display for Reason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// What the scene is, as far as the choice goes.
pub struct Needs {
    pub model: Model,
    pub spheres: usize,
    pub scheme: Scheme,
    /// Hydrodynamic walls or a collector (the far field is not free space).
    pub bounded: bool,
    /// Rigid bodies, fixed spheres or sticky materials (the degrees of freedom are not the spheres).
    pub constrained: bool,
    pub block_gap: f64,
}

/// Why the iterative solver cannot run a scene, as the fix to give; `None` if it can.
fn refusal(n: &Needs) -> Option<String> {
    if n.model != Model::Rpy && n.model != Model::RpyLubrication {
        Some(format!(
            "applies to models \"rpy\" and \"rpy+lubrication\" (the model is \"{}\"): use solver = \"dense\"",
            n.model.name()
        ))
    } else if n.model == Model::RpyLubrication && !matches!(n.scheme, Scheme::Overdamped | Scheme::DragImplicit) {
        Some(format!(
            "runs \"rpy+lubrication\" with the \"overdamped\" and \"drag-implicit\" schemes (the scheme is \"{}\"): change integrator.scheme or use solver = \"dense\"",
            n.scheme.name()
        ))
    } else if n.bounded {
        Some("is free-space rpy: hydrodynamic walls and collectors need solver = \"dense\"".into())
    } else if n.constrained {
        Some("moves free spheres only: bodies, fixed spheres and sticky materials need solver = \"dense\"".into())
    } else if n.scheme == Scheme::Exponential {
        Some("forms no modes for the exponential scheme: use \"overdamped\", \"drag-implicit\" or \"explicit\", or solver = \"dense\"".into())
    } else if n.block_gap > 0.0 {
        Some("has no blocks: remove hydrodynamics.block_gap".into())
    } else {
        None
    }
}

/// The solver for `requested` and why (for `dhd check`), or the fix where `iterative` cannot run the scene.
pub fn choose(requested: Solver, n: &Needs, available: Option<u64>) -> Result<(Solver, String), String> {
    let dense_bytes = Hydrodynamics::dense_matrices(n.model, true, false) * 8 * (6 * n.spheres as u64).pow(2);
    match (requested, refusal(n)) {
        (Solver::Dense, _) => Ok((Solver::Dense, "solver = \"dense\"".into())),
        (Solver::Iterative, Some(fix)) => Err(format!("the iterative solver {fix}")),
        (Solver::Iterative, None) => Ok((Solver::Iterative, "solver = \"iterative\"".into())),
        (Solver::Auto, Some(_)) if matches!(n.model, Model::Rpy | Model::RpyLubrication) => {
            Ok((Solver::Dense, "auto: dense (the iterative solver does not apply to this scene)".into()))
        }
        (Solver::Auto, Some(_)) => Ok((Solver::Dense, "auto: dense".into())),
        (Solver::Auto, None) => {
            let fits = available.is_none_or(|a| dense_bytes < a / 2);
            let gb = dense_bytes as f64 / 1e9;
            Ok(match (n.spheres > CROSSOVER, fits) {
                (false, true) => {
                    (Solver::Dense, format!("auto: dense ({} spheres, at most {CROSSOVER} for dense)", n.spheres))
                }
                (true, _) => (
                    Solver::Iterative,
                    format!(
                        "auto: iterative ({} spheres, above the crossover {CROSSOVER}; dense would hold {gb:.1} GB)",
                        n.spheres
                    ),
                ),
                (false, false) => (
                    Solver::Iterative,
                    format!("auto: iterative (dense would hold {gb:.1} GB, more than half the free memory)"),
                ),
            })
        }
    }
}
