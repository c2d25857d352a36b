//! Hydrodynamic friction: the resistance `R`, its Brownian factor, and the solves integrators need
//! (docs/physics.md §2-§4). Integrators see only the [`Hydrodynamics`] operations, never the storage, so a
//! new model (lubrication, walls) changes nothing in `integrate`.

pub mod blocks;
pub mod brownian_stress;
pub mod collector;
pub mod corrections;
pub mod displaced;
pub mod far_field;
pub mod lubrication;
pub mod matrix_free;
pub mod mobility;
pub mod multiblob;
pub mod overlap;
pub mod own_friction;
pub mod piecewise;
pub mod rpy;
pub mod shell_lubrication;
pub mod stokes;
pub mod stokesian;
pub mod strain_pair;
pub mod stresslet;
pub mod twobody;
pub mod wall;

use crate::dense;
use crate::mass::Mass;
use crate::system::System;
use faer::dyn_stack::MemBuffer;
use faer::Mat;
use std::sync::Arc;

pub use brownian_stress::BrownianStress;
pub use corrections::{add_corrections, Corrections, OneBodyCorrection, PairCorrection};
use corrections::{apply_corrections, strain_force};
pub use displaced::Displaced;
pub use far_field::{Far, FarField, FarResistance};

/// Which hydrodynamic model a scene uses (`hydrodynamics.model`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// No fluid: `R = 0` (dry granular matter).
    None,
    /// Stokes drag and torque on each sphere alone: `R` is diagonal and costs O(N).
    FreeDraining,
    /// Full 6N x 6N RPY grand mobility with translation-rotation coupling, inverted densely (§2, §4).
    Rpy,
    /// RPY plus the exact two-sphere near field: Stokesian dynamics at the force-torque level (§3).
    RpyLubrication,
    /// Stokes drag plus pairwise exact two-sphere corrections, no many-body far field (an approximation
    /// for dense non-Brownian packings, §3).
    Lubrication,
    /// Each sphere a rigid shell of RPY blobs (§2.2): converges to exact Stokes flow as the shell is refined.
    Multiblob(multiblob::Shell),
    /// Stokesian dynamics at the stresslet level (§2.3): the far field of rigid spheres from the
    /// force-torque-stresslet RPY mobility, plus the exact two-sphere near field.
    Stokesian,
}

impl Model {
    pub const NAMES: [&'static str; 7] =
        ["none", "free-draining", "rpy", "rpy+lubrication", "lubrication", "stokesian", "multiblob"];
    const ALL: [Model; 7] = [
        Model::None,
        Model::FreeDraining,
        Model::Rpy,
        Model::RpyLubrication,
        Model::Lubrication,
        Model::Stokesian,
        Model::Multiblob(multiblob::Shell::B42),
    ];
    /// The model of a scene name (`multiblob` with its default shell of 42 blobs).
    pub fn parse(s: &str) -> Option<Model> {
        Model::NAMES.iter().position(|n| *n == s).map(|i| Model::ALL[i])
    }
    pub fn name(self) -> &'static str {
        match self {
            Model::Multiblob(_) => "multiblob",
            m => Model::NAMES[Model::ALL.iter().position(|a| *a == m).expect("listed")],
        }
    }
    /// The names, for error messages.
    pub fn names() -> String {
        Model::NAMES.join(", ")
    }
    /// Whether the model has a many-body far field (a mobility it inverts, or a resistance it forms).
    pub fn far_field(self) -> bool {
        matches!(self, Model::Rpy | Model::RpyLubrication | Model::Stokesian | Model::Multiblob(_))
    }
    /// Whether the model sees hydrodynamic walls (`[[walls]] hydrodynamic = true`, docs/physics.md §10):
    /// the Rotne-Prager-Blake far field, and with `rpy+lubrication` the exact sphere-wall near field; and a
    /// collector (the RPY pair's reflection, and with `rpy+lubrication` the exact two-sphere one, §10.5).
    pub fn sees_walls(self) -> bool {
        matches!(self, Model::Rpy | Model::RpyLubrication)
    }
    /// Whether the model adds near-field pair corrections (the exact two-sphere resistance).
    pub fn near_field(self) -> bool {
        matches!(self, Model::RpyLubrication | Model::Lubrication | Model::Stokesian | Model::Multiblob(_))
    }
}

impl std::fmt::Display for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl serde::Serialize for Model {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// Why the hydrodynamic matrices could not be formed.
#[derive(Debug, Clone, PartialEq)]
pub struct NotPositiveDefinite {
    /// Which matrix failed: "M_inf", "R" or "M_m + dt R".
    pub matrix: &'static str,
    /// Row of the first non-positive pivot.
    pub pivot: usize,
}

impl NotPositiveDefinite {
    /// The particle owning the failed pivot.
    pub fn particle(&self) -> usize {
        self.pivot / 6
    }
}

impl std::fmt::Display for NotPositiveDefinite {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let comp = ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"][self.pivot % 6];
        write!(
            f,
            "{} is not positive definite: Cholesky pivot {} (particle {}, {}) is not positive",
            self.matrix,
            self.pivot,
            self.particle(),
            comp
        )
    }
}

enum Storage {
    /// `R` diagonal (free-draining), length 6N.
    Diagonal { r: Vec<f64> },
    /// Dense `R` (lower triangle) and its factors.
    Dense(Box<DenseBuffers>),
    /// Far-apart groups, each with dense hydrodynamics of its own ([`blocks`]).
    Blocks(Box<blocks::Blocks>),
    /// `rpy` without a matrix: products by summation, Krylov square roots and solves ([`matrix_free`]).
    MatrixFree(Box<matrix_free::MatrixFree>),
}

struct DenseBuffers {
    /// `M_inf`, overwritten by its Cholesky factor `L_M`.
    mobility: Mat<f64>,
    /// `R = M_inf^-1 + corrections` of the degrees of freedom (`K^T R K`), lower triangle. For `rpy` alone
    /// (`factor_only`) it is formed only on demand and otherwise serves as scratch.
    resistance: Mat<f64>,
    /// With fixed spheres: `R` of all the spheres (6N, lower triangle), projected into `resistance`; it
    /// also gives the drag the fixed spheres' flow exerts on the free ones ([`Hydrodynamics::flow_velocity`]).
    spheres: Option<Box<SphereResistance>>,
    /// Whether `resistance` holds `R` for the current configuration.
    resistance_formed: bool,
    /// `rpy` without near field: every operation goes through `L_M`, `R` is never needed for a step.
    factor_only: bool,
    /// Cholesky factor of `R` (only when Brownian and not `factor_only`).
    noise: Mat<f64>,
    /// Cholesky factor of `M_m + dt R` (or of `L_M^T M_m L_M + dt I` when `factor_only`), valid for `shifted_dt`.
    shifted: Mat<f64>,
    shifted_dt: Option<f64>,
    /// A 6N vector of scratch.
    vec: Vec<f64>,
    /// `stokesian`, or a wall or collector near field: the ambient strains at the spheres (5N) and the force
    /// they exert through the hydrodynamics (6N, `R_FE e`), for the configuration of the last update; empty
    /// where nothing couples strain to force.
    strain: Vec<f64>,
    strain_force: Vec<f64>,
    /// Radii of the particles (refilled at each update).
    radii: Vec<f64>,
    /// Neighbour search for the pair corrections.
    cells: crate::geometry::CellList,
    stack: MemBuffer,
}

/// `R` of every sphere and scratch for the flow the degrees of freedom see, when `K` is not the identity
/// (fixed spheres, rigid bodies).
struct SphereResistance {
    r: Mat<f64>,
    /// 6N: `R u_inf`.
    drag: Vec<f64>,
}

/// The friction of a configuration: `R(x)`, the Brownian factor `B = sqrt(2 kT) L`, `L L^T = R` (§4).
///
/// Owns every buffer; [`Hydrodynamics::update`] refills them for a new configuration without allocating.
pub struct Hydrodynamics {
    model: Model,
    lub: lubrication::LubricationParams,
    /// Whether `R` is factored (for the noise, or for schemes that solve with `R`).
    brownian: bool,
    /// The grand mobility inverted before the corrections (`None`: `R` starts from Stokes drag).
    far_field: Option<Far>,
    corrections: Corrections,
    /// The degrees of freedom: every vector the integrators pass is of their length.
    kinematics: Arc<crate::kinematics::Kinematics>,
    storage: Storage,
    /// The modes of the last update (exponential scheme), if asked for.
    modes: Option<Box<Modes>>,
    /// Scratch vectors for `max_rate`.
    work: [Vec<f64>; 4],
}

/// Eigen-decomposition of `M_m^-1/2 R M_m^-1/2` and its buffers, valid until the next update.
struct Modes {
    lambda: Vec<f64>,
    a: Mat<f64>,
    eigen: Option<crate::dense::SymmetricEigen>,
    valid: bool,
}

impl Hydrodynamics {
    /// Buffers for `system`. `brownian = false` (kT = 0) skips every factor that only the noise needs.
    /// Near-field models register their [`lubrication::Lubrication`] correction with `lub`.
    pub fn new(model: Model, system: &System, brownian: bool, lub: lubrication::LubricationParams) -> Self {
        Hydrodynamics::in_blocks(model, system, brownian, lub, 0.0)
    }

    /// As [`new`](Self::new), with spheres grouped by `block_gap` (relative, as the lubrication cutoff; 0: one
    /// group) into separate dense blocks coupled through the far field ([`blocks`]). Needs a far-field
    /// mobility (`rpy`, `rpy+lubrication`) and free spheres.
    pub fn in_blocks(
        model: Model,
        system: &System,
        brownian: bool,
        lub: lubrication::LubricationParams,
        block_gap: f64,
    ) -> Self {
        let mut corrections = Corrections::default();
        match model {
            Model::RpyLubrication => {
                corrections.pairs.push(Arc::new(lubrication::Lubrication::new(lub, lubrication::Baseline::RpyPair)))
            }
            Model::Lubrication => {
                corrections.pairs.push(Arc::new(lubrication::Lubrication::new(lub, lubrication::Baseline::SelfOnly)))
            }
            Model::Stokesian => {
                corrections.pairs.push(Arc::new(lubrication::Lubrication::new(lub, lubrication::Baseline::FtsPair)))
            }
            _ => {}
        }
        let walls = &system.walls;
        assert!(
            walls.is_empty() || Model::sees_walls(model),
            "model {model} does not see hydrodynamic walls (the scene checks this)"
        );
        if model == Model::RpyLubrication && !walls.is_empty() {
            corrections.one_body.push(Arc::new(wall::near::WallLubrication::new(walls, lub)));
        }
        if let (Some(ball), true) = (&system.collector, Model::sees_walls(model)) {
            let exact = model == Model::RpyLubrication;
            corrections.one_body.push(Arc::new(collector::CollectorHydro::new(ball.clone(), exact, lub.roughness)));
        }
        let far_field = match model {
            Model::Rpy | Model::RpyLubrication if !walls.is_empty() => {
                Some(Far::Mobility(Arc::new(wall::blake::RpyWalls::new(walls))))
            }
            Model::Rpy | Model::RpyLubrication => Some(Far::Mobility(Arc::new(far_field::Rpy))),
            Model::Stokesian => Some(Far::Resistance(Arc::new(stokesian::Stokesian::default()))),
            Model::Multiblob(shell) => {
                let shells = Arc::new(multiblob::Multiblob::new(shell));
                corrections.pairs.push(Arc::new(shell_lubrication::ShellLubrication::new(shells.clone(), lub)));
                Some(Far::Resistance(shells))
            }
            _ => None,
        };
        Hydrodynamics::build(model, system, brownian, lub, far_field, corrections, block_gap)
    }

    fn build(
        model: Model,
        system: &System,
        brownian: bool,
        lub: lubrication::LubricationParams,
        far_field: Option<Far>,
        corrections: Corrections,
        block_gap: f64,
    ) -> Self {
        let kinematics = system.kinematics.clone();
        let (n, n_spheres) = (kinematics.dofs(), 6 * system.len());
        let select = !kinematics.is_identity();
        let strains = model == Model::Stokesian || corrections.couple_flow();
        // with fixed spheres R is formed, projected and factored (the flow the free spheres see needs it)
        let brownian = brownian || select;
        let storage = match model {
            _ if block_gap > 0.0 => {
                assert!(
                    matches!(far_field, Some(Far::Mobility(_))) && kinematics.is_identity(),
                    "blocks need a far-field mobility and free spheres (the scene checks this)"
                );
                Storage::Blocks(Box::new(blocks::Blocks::new(block_gap)))
            }
            // a body's K^T R K of Stokes drags is a 6x6 block, not a diagonal
            Model::FreeDraining if !kinematics.has_bodies() => Storage::Diagonal { r: vec![0.0; n] },
            Model::None => Storage::Diagonal { r: vec![0.0; n] },
            _ => {
                let mobility_form = matches!(far_field, Some(Far::Mobility(_)));
                let factor_only = mobility_form && corrections.is_empty() && !select;
                let spheres = select.then(|| {
                    Box::new(SphereResistance { r: Mat::zeros(n_spheres, n_spheres), drag: vec![0.0; n_spheres] })
                });
                Storage::Dense(Box::new(DenseBuffers {
                    mobility: if mobility_form { Mat::zeros(n_spheres, n_spheres) } else { Mat::zeros(0, 0) },
                    resistance: Mat::zeros(n, n),
                    spheres,
                    resistance_formed: false,
                    factor_only,
                    noise: if brownian && !factor_only { Mat::zeros(n, n) } else { Mat::zeros(0, 0) },
                    shifted: Mat::zeros(n, n),
                    shifted_dt: None,
                    vec: vec![0.0; n],
                    strain: if strains { vec![0.0; 5 * n_spheres / 6] } else { Vec::new() },
                    strain_force: if strains { vec![0.0; n_spheres] } else { Vec::new() },
                    radii: Vec::with_capacity(n_spheres / 6),
                    cells: crate::geometry::CellList::new(),
                    stack: dense::scratch(n_spheres),
                }))
            }
        };
        Hydrodynamics {
            model,
            lub,
            brownian,
            far_field,
            corrections,
            kinematics,
            storage,
            modes: None,
            work: Default::default(),
        }
    }

    pub fn model(&self) -> Model {
        self.model
    }

    /// A second, independent set of buffers for the same model (for evaluations at displaced
    /// configurations); `factor_r` as in [`new`](Self::new)'s `brownian`.
    /// It keeps the far field and every registered correction and exclusion.
    pub fn fresh(&self, system: &System, factor_r: bool) -> Hydrodynamics {
        if let Storage::MatrixFree(mf) = &self.storage {
            // the same correction (and its tables), buffers of its own, the run's iteration counts
            return Hydrodynamics {
                model: self.model,
                lub: self.lub,
                brownian: factor_r,
                far_field: self.far_field.clone(),
                corrections: self.corrections.clone(),
                kinematics: system.kinematics.clone(),
                storage: Storage::MatrixFree(Box::new(mf.sharing_counts(factor_r))),
                modes: None,
                work: Default::default(),
            };
        }
        let (far_field, corrections) = (self.far_field.clone(), self.corrections.clone());
        Hydrodynamics::build(self.model, system, factor_r, self.lub, far_field, corrections, self.block_gap())
    }

    /// `rpy` of free spheres in free space without any `6N x 6N` matrix ([`matrix_free`]): its solves stop
    /// at relative residual `tolerances.0`, its Brownian square roots at relative change `tolerances.1`.
    /// `brownian` as in [`new`](Self::new). With `lubrication`, `rpy+lubrication`: the pair corrections as a
    /// sparse near field, solved with the far field as one saddle-point system.
    pub fn matrix_free(
        system: &System,
        brownian: bool,
        tolerances: (f64, f64),
        lubrication: Option<lubrication::LubricationParams>,
    ) -> Self {
        assert!(
            system.walls.is_empty() && system.collector.is_none() && system.kinematics.is_identity(),
            "the matrix-free far field is free-space rpy of free spheres (the scene checks this)"
        );
        let mut mf = matrix_free::MatrixFree::new(tolerances.0, tolerances.1);
        let mut corrections = Corrections::default();
        if let Some(lub) = lubrication {
            let c: Arc<dyn PairCorrection> =
                Arc::new(lubrication::Lubrication::new(lub, lubrication::Baseline::RpyPair));
            corrections.pairs.push(c.clone());
            mf = mf.with_near_field(c, brownian);
        }
        Hydrodynamics {
            model: if lubrication.is_some() { Model::RpyLubrication } else { Model::Rpy },
            lub: lubrication.unwrap_or_default(),
            brownian,
            far_field: Some(Far::Mobility(Arc::new(far_field::Rpy))),
            corrections,
            kinematics: system.kinematics.clone(),
            storage: Storage::MatrixFree(Box::new(mf)),
            modes: None,
            work: Default::default(),
        }
    }

    /// The matrix-free far field, if this is one (its iteration counts).
    pub fn matrix_free_state(&self) -> Option<&matrix_free::MatrixFree> {
        match &self.storage {
            Storage::MatrixFree(mf) => Some(mf),
            _ => None,
        }
    }

    /// The relative gap that groups spheres into blocks (0: one dense block, or no dense matrix at all).
    pub fn block_gap(&self) -> f64 {
        match &self.storage {
            Storage::Blocks(b) => b.gap(),
            _ => 0.0,
        }
    }

    /// The blocks, if the spheres are grouped ([`in_blocks`](Self::in_blocks)).
    pub fn blocks(&self) -> Option<&blocks::Blocks> {
        match &self.storage {
            Storage::Blocks(b) => Some(b),
            _ => None,
        }
    }

    /// Replaces the far field of a model that has one (`rpy`, `rpy+lubrication`): e.g. a wall-corrected
    /// mobility; applies from the next [`update`](Self::update).
    pub fn set_far_field(&mut self, far_field: Far) {
        assert!(self.far_field.is_some(), "model {} has no far field to replace", self.model);
        self.far_field = Some(far_field);
        self.regroup();
    }

    /// The far field, if the model has one.
    pub fn far_field(&self) -> Option<&Far> {
        self.far_field.as_ref()
    }

    /// Whether `kT div M` is non-zero, so that schemes stepping over `tau` need a drift correction
    /// ([`crate::integrate::drift`]): asked of the far field (free-space RPY is divergence-free, §2; the
    /// diagonal models have no configuration dependence) and of the corrections (any makes `M` depend on
    /// the configuration).
    pub fn has_divergence(&self) -> bool {
        !self.corrections.is_empty() || self.far_field.as_ref().is_some_and(|f| !f.divergence_free())
    }

    /// How many dense `6N x 6N` matrices [`new`](Self::new) allocates for `model` (`factor_r` as its
    /// `brownian`; `fixed`: some spheres are fixed): the one place the memory of a scene's hydrodynamics
    /// is known before allocating it (an upper bound with fixed spheres, whose matrices are smaller).
    pub fn dense_matrices(model: Model, factor_r: bool, fixed: bool) -> u64 {
        if fixed && model != Model::None && model != Model::FreeDraining {
            // R of the spheres beside R of the degrees of freedom, which is always factored
            return Hydrodynamics::dense_matrices(Model::RpyLubrication, true, false) + 1
                - (model == Model::Lubrication) as u64;
        }
        match model {
            Model::None | Model::FreeDraining => 0,
            // L_M, the shifted factor and a scratch that holds R when it is asked for
            Model::Rpy => 3,
            // M_inf (far field only), R, L_R (noise or solves), the shifted factor
            Model::RpyLubrication => 3 + factor_r as u64,
            Model::Lubrication => 2 + factor_r as u64,
            // R, L_R, the shifted factor (the blob matrices: [`Hydrodynamics::far_field_bytes`])
            Model::Multiblob(_) | Model::Stokesian => 2 + factor_r as u64,
        }
    }

    /// Bytes a model's far field holds beside the `6N x 6N` matrices, for `n` spheres (shared by the copies of
    /// the hydrodynamics): the blob mobility and `K` of the multiblob model.
    pub fn far_field_bytes(model: Model, n: usize) -> u64 {
        match model {
            Model::Multiblob(shell) => multiblob::Multiblob::bytes(shell, n),
            Model::Stokesian => stokesian::Stokesian::bytes(n),
            _ => 0,
        }
    }

    /// Bytes of the dense matrices this instance holds.
    pub fn dense_bytes(&self) -> u64 {
        match &self.storage {
            Storage::Diagonal { .. } | Storage::MatrixFree(_) => 0,
            Storage::Blocks(b) => b.dense_bytes(),
            Storage::Dense(b) => [&b.mobility, &b.resistance, &b.noise, &b.shifted]
                .into_iter()
                .chain(b.spheres.as_ref().map(|s| &s.r))
                .map(|m| 8 * (m.nrows() * m.ncols()) as u64)
                .sum(),
        }
    }

    /// Whether `R` is factored ([`solve_resistance`](Self::solve_resistance) works).
    pub fn factors_resistance(&self) -> bool {
        self.brownian
    }

    /// `x = R^-1 rhs` in place, from the Cholesky factor of `R` (needs the factor).
    pub fn solve_resistance(&mut self, rhs: &mut [f64]) {
        assert!(self.brownian, "R was not factored");
        match &mut self.storage {
            Storage::Diagonal { r } => rhs.iter_mut().zip(r.iter()).for_each(|(x, r)| *x /= r),
            Storage::Blocks(b) => b.in_place(rhs, |h, x| h.solve_resistance(x)),
            Storage::MatrixFree(mf) => mf.mobility_mul(rhs),
            // M rhs = L_M (L_M^T rhs)
            Storage::Dense(b) if b.factor_only => {
                dense::lower_t_mul(b.mobility.as_ref(), rhs, &mut b.vec);
                dense::lower_mul(b.mobility.as_ref(), &b.vec, rhs);
            }
            Storage::Dense(b) => dense::cholesky_solve(b.noise.as_ref(), rhs, &mut b.stack),
        }
    }

    /// The next two solves with `R` ([`solve_resistance`](Self::solve_resistance)) take the same number of
    /// Krylov iterations, for a difference quotient of two of them ([`matrix_free::MatrixFree::pair_solves`]);
    /// a direct solver is exact and ignores it.
    pub fn pair_solves(&self) {
        if let Storage::MatrixFree(mf) = &self.storage {
            mf.pair_solves();
        }
    }

    /// How many standard normals [`noise_mul`](Self::noise_mul) and
    /// [`noise_displacement`](Self::noise_displacement) take: one per degree of freedom, and with the
    /// matrix-free near field 12 more per pair ([`matrix_free`]), for the configuration of the last update.
    pub fn noise_len(&self) -> usize {
        match &self.storage {
            Storage::MatrixFree(mf) => mf.noise_len(),
            _ => self.kinematics.dofs(),
        }
    }

    /// `y = L^-T xi` in place, `L L^T = R`: for `xi ~ N(0, I)`, `y` has covariance `R^-1 = M` (§4).
    /// For `rpy` alone, `y = L_M xi` (same covariance). `xi` holds [`noise_len`](Self::noise_len) normals;
    /// the displacement is its first `dofs`.
    pub fn noise_displacement(&mut self, xi: &mut [f64]) {
        assert!(self.brownian, "R was not factored");
        match &mut self.storage {
            Storage::Diagonal { r } => xi.iter_mut().zip(r.iter()).for_each(|(x, r)| *x /= r.sqrt()),
            Storage::Blocks(b) => b.in_place(xi, |h, x| h.noise_displacement(x)),
            Storage::MatrixFree(mf) => mf.brownian_displacement(xi),
            Storage::Dense(b) if b.factor_only => {
                b.vec.copy_from_slice(xi);
                dense::lower_mul(b.mobility.as_ref(), &b.vec, xi);
            }
            Storage::Dense(b) => {
                let n = xi.len();
                let rhs = faer::MatMut::from_column_major_slice_mut(xi, n, 1);
                faer::linalg::triangular_solve::solve_upper_triangular_in_place(
                    b.noise.as_ref().transpose(),
                    rhs,
                    faer::Par::Seq,
                );
            }
        }
    }

    /// Largest eigenvalue of `M_m^-1 R` (the fastest relaxation rate, 1/s): exact for diagonal models,
    /// by 30 power iterations on `M_m^-1/2 R M_m^-1/2` otherwise. Allocates only on the first call.
    pub fn max_rate(&mut self, m: &Mass) -> f64 {
        let m = m.diagonal();
        if let Storage::Diagonal { r } = &self.storage {
            return r.iter().zip(m).map(|(r, m)| r / m).fold(0.0, f64::max);
        }
        if let Storage::MatrixFree(mf) = &self.storage {
            return mf.max_rate(m);
        }
        let n = m.len();
        let mut work = std::mem::take(&mut self.work);
        work.iter_mut().for_each(|w| w.resize(n, 0.0));
        let [s, v, w, tmp] = &mut work;
        for k in 0..n {
            s[k] = 1.0 / m[k].sqrt();
            v[k] = 1.0 + (k % 7) as f64 * 0.1;
        }
        let mut lambda = 0.0;
        for _ in 0..30 {
            let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            v.iter_mut().for_each(|x| *x /= norm);
            for k in 0..n {
                tmp[k] = s[k] * v[k];
            }
            self.resistance_mul(tmp, w);
            for k in 0..n {
                w[k] *= s[k];
            }
            lambda = v.iter().zip(w.iter()).map(|(a, b)| a * b).sum();
            std::mem::swap(v, w);
        }
        self.work = work;
        lambda
    }

    /// Forms `R` where it is held only through `L_M` (`rpy`): one SPD inverse.
    fn ensure_resistance(&mut self) {
        if let Storage::Dense(b) = &mut self.storage {
            if !b.resistance_formed {
                dense::spd_inverse(b.resistance.as_mut(), b.mobility.as_ref(), &mut b.stack);
                b.resistance_formed = true;
            }
        }
    }

    /// Eigen-decomposition `M_m^-1/2 R M_m^-1/2 = V diag(lambda) V^T` (§5.3), computed once per
    /// [`update`](Self::update) (the mass `m` is the scene's, the same on every call) and read with
    /// [`mode_rates`](Self::mode_rates) and [`mode_vectors`](Self::mode_vectors). Allocates its buffers on
    /// the first call only.
    pub fn modes(&mut self, m: &Mass) -> Result<(), String> {
        let m = m.diagonal();
        if self.modes.as_ref().is_some_and(|md| md.valid) {
            return Ok(());
        }
        if let Storage::Blocks(_) = self.storage {
            return Err("the modes of hydrodynamic blocks are not formed: use a scheme other than exponential".into());
        }
        if let Storage::MatrixFree(_) = self.storage {
            return Err("the iterative solver forms no modes: use hydrodynamics.solver = \"dense\" or a scheme other than exponential".into());
        }
        self.ensure_resistance();
        let n = m.len();
        let md = self.modes.get_or_insert_with(|| {
            let dense = matches!(self.storage, Storage::Dense(_));
            Box::new(Modes {
                lambda: vec![0.0; n],
                a: if dense { Mat::zeros(n, n) } else { Mat::zeros(0, 0) },
                eigen: dense.then(|| crate::dense::SymmetricEigen::new(n)),
                valid: false,
            })
        });
        match (&self.storage, &mut md.eigen) {
            (Storage::Diagonal { r }, _) => {
                md.lambda.iter_mut().zip(r.iter().zip(m)).for_each(|(l, (r, m))| *l = r / m)
            }
            (Storage::Dense(b), Some(e)) => {
                for j in 0..n {
                    let sj = 1.0 / m[j].sqrt();
                    for i in j..n {
                        let v = b.resistance[(i, j)] * sj / m[i].sqrt();
                        md.a[(i, j)] = v;
                        md.a[(j, i)] = v;
                    }
                }
                e.compute(md.a.as_ref())?;
                md.lambda.iter_mut().zip(e.values.iter()).for_each(|(l, v)| *l = v.max(0.0));
            }
            (Storage::Dense(_), None) => unreachable!("dense modes own an eigensolver"),
            (Storage::Blocks(_) | Storage::MatrixFree(_), _) => unreachable!("refused above"),
        }
        md.valid = true;
        Ok(())
    }

    /// The rates `lambda` of the last [`modes`](Self::modes) (empty before the first call).
    pub fn mode_rates(&self) -> &[f64] {
        self.modes.as_ref().map_or(&[], |md| &md.lambda)
    }

    /// The eigenvectors `V` of the last [`modes`](Self::modes); `None` for diagonal models (the modes are
    /// the components).
    pub fn mode_vectors(&self) -> Option<faer::MatRef<'_, f64>> {
        self.modes.as_ref()?.eigen.as_ref().map(|e| e.vectors.as_ref())
    }

    /// Registers a near-field pair correction (§3); applies from the next [`update`](Self::update).
    pub fn add_correction(&mut self, c: Box<dyn PairCorrection>) {
        self.corrections.pairs.push(Arc::from(c));
        self.resistance_needed();
        self.regroup();
    }

    /// Registers a one-body correction (a wall); applies from the next [`update`](Self::update).
    pub fn add_one_body(&mut self, c: Arc<dyn OneBodyCorrection>) {
        if let (Storage::Dense(b), true) = (&mut self.storage, c.couples_flow()) {
            let n = self.kinematics.spheres();
            b.strain.resize(5 * n, 0.0);
            b.strain_force.resize(6 * n, 0.0);
        }
        self.corrections.one_body.push(c);
        self.resistance_needed();
        self.regroup();
    }

    /// Pairs that get no pair correction (members of one rigid body).
    pub fn exclude_pairs(&mut self, pairs: impl IntoIterator<Item = (usize, usize)>) {
        self.corrections.excluded.extend(pairs.into_iter().map(|(i, j)| (i.min(j), i.max(j))));
        self.corrections.excluded.sort_unstable();
        self.corrections.excluded.dedup();
        self.regroup();
    }

    /// Blocks are rebuilt with the registered far field and corrections at the next update.
    fn regroup(&mut self) {
        if let Storage::Blocks(b) = &mut self.storage {
            b.invalidate();
        }
    }

    /// `R` is now more than `M_inf^-1`: it must be formed (and factored for the noise).
    /// (With fixed spheres it already is.)
    fn resistance_needed(&mut self) {
        if let Storage::Dense(b) = &mut self.storage {
            if b.factor_only {
                // R is now more than M_inf^-1: form it and factor it for the noise
                b.factor_only = false;
                if self.brownian {
                    let n = b.resistance.nrows();
                    b.noise = Mat::zeros(n, n);
                }
            }
        }
    }

    /// Forms `R` (and `L` if Brownian) for the configuration of `system`.
    pub fn update(&mut self, system: &System) -> Result<(), NotPositiveDefinite> {
        if let Some(md) = &mut self.modes {
            md.valid = false;
        }
        // K moves with the bodies' orientations
        self.kinematics = system.kinematics.clone();
        let mu = system.fluid.viscosity;
        match &mut self.storage {
            Storage::MatrixFree(mf) => mf.update(system)?,
            Storage::Diagonal { r } if self.model == Model::None => r.fill(0.0),
            Storage::Blocks(b) => {
                let (far_field, corrections) = (&self.far_field, &self.corrections);
                let (model, brownian, lub) = (self.model, self.brownian, self.lub);
                b.update(system, |sub| {
                    Hydrodynamics::build(model, sub, brownian, lub, far_field.clone(), corrections.clone(), 0.0)
                })?;
            }
            Storage::Diagonal { r } => {
                for (i, o) in self.kinematics.free_spheres() {
                    let a = system.particles[i].radius;
                    let (ft, fr) = (stokes::drag(mu, a), stokes::rotational_drag(mu, a));
                    r[o..o + 6].copy_from_slice(&[ft, ft, ft, fr, fr, fr]);
                }
            }
            Storage::Dense(b) => {
                let b = &mut **b;
                b.radii.clear();
                b.radii.extend(system.particles.iter().map(|p| p.radius));
                let radii = &b.radii;
                // R of the spheres: straight into `resistance` when every sphere is free
                let target = match &mut b.spheres {
                    Some(s) => &mut s.r,
                    None => &mut b.resistance,
                };
                match &self.far_field {
                    Some(Far::Resistance(far_field)) => {
                        far_field.resistance_lower(target.as_mut(), &system.state.positions, radii, mu)?
                    }
                    Some(Far::Mobility(far_field)) => {
                        far_field.assemble_lower(b.mobility.as_mut(), &system.state.positions, radii, mu);
                        dense::cholesky(b.mobility.as_mut(), &mut b.stack)
                            .map_err(|pivot| NotPositiveDefinite { matrix: "M_inf", pivot })?;
                        b.shifted_dt = None;
                        if b.factor_only {
                            b.resistance_formed = false;
                            return Ok(());
                        }
                        dense::spd_inverse(target.as_mut(), b.mobility.as_ref(), &mut b.stack);
                    }
                    None => {
                        target.fill(0.0);
                        for (i, a) in radii.iter().enumerate() {
                            for k in 0..3 {
                                target[(6 * i + k, 6 * i + k)] = stokes::drag(mu, *a);
                                target[(6 * i + 3 + k, 6 * i + 3 + k)] = stokes::rotational_drag(mu, *a);
                            }
                        }
                    }
                }
                apply_corrections(&self.corrections, &mut b.cells, target, system);
                if !b.strain.is_empty() {
                    strain_force(
                        &self.corrections,
                        self.far_field.as_ref(),
                        &mut b.cells,
                        &mut b.strain,
                        &mut b.strain_force,
                        system,
                        self.model == Model::Stokesian,
                    );
                }
                if let Some(s) = &b.spheres {
                    self.kinematics.project_lower(s.r.as_ref(), b.resistance.as_mut());
                }
                b.resistance_formed = true;
                b.shifted_dt = None;
                if self.brownian {
                    dense::copy_lower(b.noise.as_mut(), b.resistance.as_ref());
                    dense::cholesky(b.noise.as_mut(), &mut b.stack).map_err(|pivot| NotPositiveDefinite {
                        matrix: "R",
                        pivot: self.kinematics.sphere_row(pivot),
                    })?;
                }
            }
        }
        Ok(())
    }

    /// Adds to the forces on the degrees of freedom `qp` the force the ambient flow's rate of strain exerts
    /// through the hydrodynamics (`R_FE e_inf`: `stokesian`'s, docs/physics.md §2.3, and a wall's or a
    /// collector's, §10.2), for the configuration of the last [`update`](Self::update). An isolated sphere in
    /// bulk feels none; between spheres it is what makes a shear flow act on pairs, near a wall what makes a
    /// free sphere lag the shear.
    pub fn add_strain_force(&mut self, qp: &mut [f64]) {
        if let Storage::Blocks(b) = &mut self.storage {
            return b.in_place(qp, |h, q| h.add_strain_force(q));
        }
        let Storage::Dense(b) = &mut self.storage else { return };
        if b.strain.is_empty() {
            return;
        }
        self.kinematics.gather(&b.strain_force, &mut b.vec);
        qp.iter_mut().zip(&b.vec).for_each(|(q, f)| *q += f);
    }

    /// Whether the model carries stresslets ([`stresslets`](Self::stresslets)): `stokesian`.
    pub fn has_stresslets(&self) -> bool {
        self.model == Model::Stokesian && matches!(&self.storage, Storage::Dense(_))
    }

    /// The particles' stresslets (5N, the orthonormal basis of [`stresslet`], N m; an isolated rigid sphere in
    /// a straining flow has `(20/3) pi mu a^3 e_inf`) of the spheres of `system` moving at its velocities in its
    /// flow, from the matrices of the last [`update`](Self::update): the far field's and the pair corrections'
    /// (docs/physics.md §2.3). `false` for models without stresslets (all but `stokesian`). Allocates: it is
    /// for output frames, not for steps.
    pub fn stresslets(&mut self, system: &System, out: &mut [f64]) -> bool {
        if !self.has_stresslets() {
            return false;
        }
        let mut v = vec![0.0; 6 * system.len()];
        crate::flow::fill(&*system.flow, &system.state.positions, &mut v);
        v.iter_mut().zip(&system.state.velocity).for_each(|(v, u)| *v = u - *v);
        let e: Vec<f64> =
            system.state.positions.iter().flat_map(|x| stresslet::to_vector(&system.flow.strain_rate(x))).collect();
        self.stresslets_at(system, &v, &e, out)
    }

    /// The stresslets `S = -R_SU v + R_SE e` (5N) of the spheres of `system` at velocities `v` relative to the
    /// flow (6N, `(U - u_inf, W - Omega_inf)` per sphere) in ambient strains `e` (5N), as
    /// [`stresslets`](Self::stresslets) but with the motion given.
    pub fn stresslets_at(&mut self, system: &System, v: &[f64], e: &[f64], out: &mut [f64]) -> bool {
        let Storage::Dense(b) = &mut self.storage else { return false };
        if self.model != Model::Stokesian {
            return false;
        }
        corrections::stresslets(&self.corrections, self.far_field.as_ref(), &mut b.cells, v, e, out, system)
    }

    /// The background flow as the degrees of freedom see it, from the flow at every sphere `u_inf` (6N):
    /// the velocity `w` with `K^T R K (U - w) = K^T R (K U - u_inf)` for every `U`, so that the drag is
    /// `-R_dof (U - w)`: `w = (K^T R K)^-1 K^T R u_inf`. With every sphere free, `w = u_inf`; with fixed
    /// spheres (at rest) the fixed spheres hold back the fluid around them, and the free ones feel it (a
    /// collector in a stream); a rigid body moves with the flow's mean over it, weighted by its friction.
    pub fn flow_velocity(&mut self, u_inf: &[f64], out: &mut [f64]) {
        let Storage::Dense(b) = &mut self.storage else { return self.kinematics.gather(u_inf, out) };
        let Some(s) = &mut b.spheres else { return self.kinematics.gather(u_inf, out) };
        dense::symmetric_lower_mul(s.r.as_ref(), u_inf, &mut s.drag);
        self.kinematics.gather(&s.drag, out);
        dense::cholesky_solve(b.noise.as_ref(), out, &mut b.stack);
    }

    /// Adds to the flow the degrees of freedom see (`out`) the far field that far-apart groups induce on each
    /// other through the loads `q` on the spheres (6N), [`blocks::Blocks::add_coupling`]; nothing without blocks.
    pub fn add_group_coupling(&self, system: &System, q: &[f64], out: &mut [f64]) {
        if let (Storage::Blocks(b), Some(Far::Mobility(far))) = (&self.storage, &self.far_field) {
            b.add_coupling(&**far, system, q, out);
        }
    }

    /// `out = R x`.
    pub fn resistance_mul(&self, x: &[f64], out: &mut [f64]) {
        match &self.storage {
            Storage::Diagonal { r } => {
                for k in 0..x.len() {
                    out[k] = r[k] * x[k];
                }
            }
            Storage::Blocks(b) => b.map(x, out, |h, x, o| h.resistance_mul(x, o)),
            Storage::MatrixFree(mf) => mf.resistance_mul(x, out),
            // R x = L_M^-T (L_M^-1 x)
            Storage::Dense(b) if b.factor_only && !b.resistance_formed => {
                out.copy_from_slice(x);
                dense::lower_solve(b.mobility.as_ref(), out);
                dense::lower_t_solve(b.mobility.as_ref(), out);
            }
            Storage::Dense(b) => dense::symmetric_lower_mul(b.resistance.as_ref(), x, out),
        }
    }

    /// `out = L xi` with `L L^T = R`: for `xi ~ N(0, I)` the result has covariance `R` (§4). For `rpy`
    /// alone, `out = L_M^-T xi` (covariance `L_M^-T L_M^-1 = R`, no factor of `R` needed).
    /// Only valid when built with `brownian = true`.
    pub fn noise_mul(&self, xi: &[f64], out: &mut [f64]) {
        assert!(self.brownian, "noise factor requested for a non-Brownian scene");
        match &self.storage {
            Storage::Diagonal { r } => {
                for k in 0..xi.len() {
                    out[k] = r[k].sqrt() * xi[k];
                }
            }
            Storage::Blocks(b) => b.map(xi, out, |h, x, o| h.noise_mul(x, o)),
            Storage::MatrixFree(mf) => mf.brownian_force(xi, out),
            Storage::Dense(b) if b.factor_only => {
                out.copy_from_slice(xi);
                dense::lower_t_solve(b.mobility.as_ref(), out);
            }
            Storage::Dense(b) => dense::lower_mul(b.noise.as_ref(), xi, out),
        }
    }

    /// Solves `(M_m + dt R) x = rhs` in place (§5.2). The factor is kept until the next
    /// [`update`](Self::update) or a different `dt`. For `rpy` alone no inverse is formed: with
    /// `M = L_M L_M^T`, `diag(m) + dt R = L_M^-T (S) L_M^-1`, `S = L_M^T diag(m) L_M + dt I`, so
    /// `x = L_M S^-1 L_M^T rhs`: a triangular product and a Cholesky of `S` (`2 n^3 / 3` flops) replace the
    /// inverse and the Cholesky of `M_m + dt R` (`n^3`), and the noise needs no factor of `R` at all.
    pub fn solve_shifted(&mut self, m: &Mass, dt: f64, rhs: &mut [f64]) -> Result<(), NotPositiveDefinite> {
        if let Storage::Blocks(b) = &mut self.storage {
            return b.solve_shifted(m, dt, rhs);
        }
        let m = m.diagonal();
        let kin = &self.kinematics;
        match &mut self.storage {
            Storage::Diagonal { r } => {
                for k in 0..rhs.len() {
                    rhs[k] /= m[k] + dt * r[k];
                }
            }
            Storage::Blocks(_) => unreachable!("solved above"),
            Storage::MatrixFree(mf) => mf.solve_shifted(m, dt, rhs),
            Storage::Dense(b) if b.factor_only => {
                let n = m.len();
                if b.shifted_dt != Some(dt) {
                    // W = diag(m)^1/2 L_M in the scratch, S = W^T W + dt I
                    for j in 0..n {
                        for i in j..n {
                            b.resistance[(i, j)] = m[i].sqrt() * b.mobility[(i, j)];
                        }
                    }
                    b.resistance_formed = false;
                    dense::lower_gram(b.shifted.as_mut(), b.resistance.as_ref());
                    for j in 0..n {
                        b.shifted[(j, j)] += dt;
                    }
                    dense::cholesky(b.shifted.as_mut(), &mut b.stack)
                        .map_err(|pivot| NotPositiveDefinite { matrix: "L_M^T M_m L_M + dt I", pivot })?;
                    b.shifted_dt = Some(dt);
                }
                dense::lower_t_mul(b.mobility.as_ref(), rhs, &mut b.vec);
                dense::cholesky_solve(b.shifted.as_ref(), &mut b.vec, &mut b.stack);
                dense::lower_mul(b.mobility.as_ref(), &b.vec, rhs);
            }
            Storage::Dense(b) => {
                if b.shifted_dt != Some(dt) {
                    let n = m.len();
                    for j in 0..n {
                        for i in j..n {
                            b.shifted[(i, j)] = dt * b.resistance[(i, j)];
                        }
                        b.shifted[(j, j)] += m[j];
                    }
                    dense::cholesky(b.shifted.as_mut(), &mut b.stack)
                        .map_err(|pivot| NotPositiveDefinite { matrix: "M_m + dt R", pivot: kin.sphere_row(pivot) })?;
                    b.shifted_dt = Some(dt);
                }
                dense::cholesky_solve(b.shifted.as_ref(), rhs, &mut b.stack);
            }
        }
        Ok(())
    }

    /// The mobility `R^-1` of the degrees of freedom (lower triangle, `dofs` square), for a caller who wants
    /// the matrix itself (the Python package's `dhd.mobility`); a step never needs it. Dense storage: `L_M L_M^T`
    /// for `rpy` (the mobility as assembled, to round-off), otherwise one blocked inverse from the factor of `R`;
    /// any other storage: column by column through [`solve_resistance`](Self::solve_resistance). Needs the
    /// factor (`brownian = true`).
    pub fn mobility_matrix(&mut self, out: faer::MatMut<'_, f64>) {
        assert!(self.brownian, "R was not factored");
        match &mut self.storage {
            Storage::Dense(b) if b.factor_only => dense::lower_outer(out, b.mobility.as_ref()),
            Storage::Dense(b) => dense::spd_inverse(out, b.noise.as_ref(), &mut b.stack),
            _ => self.columns(out, |h, e, col| {
                col.copy_from_slice(e);
                h.solve_resistance(col)
            }),
        }
    }

    /// The resistance `R` of the degrees of freedom (lower triangle, `dofs` square), for a caller who wants
    /// the matrix itself (`dhd.resistance`): the dense `R` (for `rpy`, `M^-1` formed on demand), otherwise
    /// column by column through [`resistance_mul`](Self::resistance_mul).
    pub fn resistance_matrix(&mut self, out: faer::MatMut<'_, f64>) {
        self.ensure_resistance();
        match &self.storage {
            Storage::Dense(b) => dense::copy_lower(out, b.resistance.as_ref()),
            _ => self.columns(out, |h, e, col| h.resistance_mul(e, col)),
        }
    }

    /// The lower triangle of a linear map's matrix, `apply(self, e_j, column j)` for each unit vector.
    fn columns(&mut self, mut out: faer::MatMut<'_, f64>, apply: impl Fn(&mut Self, &[f64], &mut [f64])) {
        let n = self.kinematics.dofs();
        let (mut e, mut col) = (vec![0.0; n], vec![0.0; n]);
        for j in 0..n {
            e[j] = 1.0;
            apply(self, &e, &mut col);
            e[j] = 0.0;
            for i in j..n {
                out[(i, j)] = col[i];
            }
        }
    }

    /// The dense resistance (lower triangle), if this model has one (formed on demand for `rpy`).
    pub fn dense_resistance(&mut self) -> Option<faer::MatRef<'_, f64>> {
        self.ensure_resistance();
        match &self.storage {
            Storage::Dense(b) => Some(b.resistance.as_ref()),
            Storage::Diagonal { .. } | Storage::Blocks(_) | Storage::MatrixFree(_) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::{Fluid, Particle};
    use nalgebra::Vector3;
    use std::f64::consts::PI;

    /// `n` spheres of radius 1 um along x, `spacing` apart, in water at `temperature`.
    fn spheres_in_a_row(n: usize, spacing: f64, temperature: f64) -> System {
        let fluid = Fluid { viscosity: 1e-3, density: 1000.0, temperature };
        let positions = (0..n).map(|i| Vector3::new(i as f64 * spacing, 0.0, 0.0)).collect();
        System::at_rest(fluid, vec![Particle::sphere(1e-6, 1000.0); n], positions)
    }

    /// The memory estimate made before allocating is what `new` allocates, for every model.
    #[test]
    fn dense_matrices_counts_what_new_allocates() {
        let system = spheres_in_a_row(2, 3e-6, 0.0);
        let n = 6 * system.len() as u64;
        for name in Model::NAMES {
            let model = Model::parse(name).expect("model");
            for factor_r in [false, true] {
                let h = Hydrodynamics::new(model, &system, factor_r, Default::default());
                assert_eq!(
                    h.dense_bytes(),
                    8 * n * n * Hydrodynamics::dense_matrices(model, factor_r, false),
                    "{name} {factor_r}"
                );
            }
        }
    }

    /// `mobility_matrix` and `resistance_matrix` are inverses of each other for every model and storage
    /// (dense, diagonal, `rpy`'s factor of `M`), and for `rpy` the mobility is the assembled RPY tensor.
    #[test]
    fn mobility_and_resistance_matrices_are_inverses() {
        let system = spheres_in_a_row(3, 2.3e-6, 0.0);
        let n = 18;
        for name in Model::NAMES.iter().filter(|&&m| m != "none") {
            let mut h = Hydrodynamics::new(Model::parse(name).expect("model"), &system, true, Default::default());
            h.update(&system).expect("update");
            let (mut m, mut r) = (Mat::zeros(n, n), Mat::zeros(n, n));
            h.mobility_matrix(m.as_mut());
            h.resistance_matrix(r.as_mut());
            let (m, r) = (dense::symmetrized(m.as_ref()), dense::symmetrized(r.as_ref()));
            // in units of the spheres' own mobilities, so translation and rotation weigh alike
            let own = |k: usize| if k % 6 < 3 { 6.0 * PI * 1e-3 * 1e-6 } else { 8.0 * PI * 1e-3 * 1e-18 };
            let mr = &m * &r;
            let worst = (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .map(|(i, j)| (mr[(i, j)] - f64::from(u8::from(i == j))).abs() * (own(i) / own(j)).sqrt())
                .fold(0.0, f64::max);
            assert!(worst < 1e-10, "{name}: M R - I = {worst:e}");
            if *name == "rpy" {
                let mut rpy = Mat::zeros(n, n);
                mobility::assemble_rpy_lower(rpy.as_mut(), &system.state.positions, &[1e-6; 3], 1e-3);
                let rpy = dense::symmetrized(rpy.as_ref());
                let diff = (0..n * n)
                    .map(|k| (k / n, k % n))
                    .map(|(i, j)| (m[(i, j)] - rpy[(i, j)]).abs() * (own(i) * own(j)).sqrt())
                    .fold(0.0, f64::max);
                assert!(diff < 1e-14, "rpy mobility off by {diff:e} of the self mobility");
            }
        }
    }

    /// A made-up one-body term: a constant friction on sphere 0's translation.
    struct Extra;
    impl OneBodyCorrection for Extra {
        fn correction(&self, i: usize, _a: f64, _x: &Vector3<f64>, _mu: f64) -> Option<[[f64; 6]; 6]> {
            let mut d = [[0.0; 6]; 6];
            d[0][0] = 1e-9;
            (i == 0).then_some(d)
        }
    }

    fn lower(h: &mut Hydrodynamics) -> Mat<f64> {
        h.dense_resistance().expect("dense").to_owned()
    }

    /// One-body terms, pair terms and exclusions reach `R`, and every copy made by `fresh` (midpoint,
    /// random finite differences) keeps them, so the drift it estimates is that of the same `R`.
    #[test]
    fn corrections_and_exclusions_reach_r_and_survive_fresh() {
        let system = spheres_in_a_row(3, 2.1e-6, 300.0);
        let build = |model| {
            let mut h = Hydrodynamics::new(model, &system, true, Default::default());
            h.update(&system).expect("update");
            h
        };
        let mut rpy = build(Model::Rpy);
        assert!(!rpy.has_divergence(), "free-space RPY is divergence-free");
        let r_rpy = lower(&mut rpy);
        // the one-body term adds to sphere 0's block only, in the original and in a copy
        rpy.add_one_body(Arc::new(Extra));
        assert!(rpy.has_divergence());
        rpy.update(&system).expect("update");
        let mut copy = rpy.fresh(&system, true);
        copy.update(&system).expect("update");
        let (r1, r2) = (lower(&mut rpy), lower(&mut copy));
        assert_eq!(r1, r2, "fresh keeps the one-body term");
        assert!((r1[(0, 0)] - r_rpy[(0, 0)] - 1e-9).abs() < 1e-12 * r_rpy[(0, 0)]);
        assert_eq!(r1[(6, 6)], r_rpy[(6, 6)]);
        // excluding every pair from lubrication leaves the far field alone
        let mut lub = build(Model::RpyLubrication);
        let r_lub = lower(&mut lub);
        assert!((r_lub[(6, 0)] - r_rpy[(6, 0)]).abs() > 1e-3 * r_rpy[(0, 0)], "near field changes R");
        lub.exclude_pairs([(1, 0), (1, 2), (0, 2)]);
        lub.update(&system).expect("update");
        let mut copy = lub.fresh(&system, false);
        copy.update(&system).expect("update");
        for h in [&mut lub, &mut copy] {
            let r = lower(h);
            let off = (0..18).flat_map(|i| (0..=i).map(move |j| (i, j))).map(|ij| (r[ij] - r_rpy[ij]).abs());
            assert!(off.fold(0.0, f64::max) < 1e-12 * r_rpy[(0, 0)], "excluded pairs get no correction");
        }
    }

    /// A made-up far field: RPY at twice the viscosity, claimed to have a divergence.
    struct ThickRpy;
    impl FarField for ThickRpy {
        fn name(&self) -> &'static str {
            "thick-rpy"
        }
        fn assemble_lower(&self, m: faer::MatMut<'_, f64>, x: &[Vector3<f64>], a: &[f64], mu: f64) {
            far_field::Rpy.assemble_lower(m, x, a, 2.0 * mu)
        }
        fn divergence_free(&self) -> bool {
            false
        }
        fn pair(&self, ai: f64, aj: f64, xi: &Vector3<f64>, xj: &Vector3<f64>, mu: f64) -> rpy::PairBlocks {
            far_field::Rpy.pair(ai, aj, xi, xj, 2.0 * mu)
        }
    }

    /// A replaced far field is what `R` is built from (twice the viscosity: twice `R`, to round-off), in
    /// every copy, and its divergence is what `has_divergence` reports.
    #[test]
    fn a_replaced_far_field_builds_r_in_every_copy() {
        let system = spheres_in_a_row(3, 2.5e-6, 300.0);
        let mut rpy = Hydrodynamics::new(Model::Rpy, &system, true, Default::default());
        rpy.update(&system).expect("update");
        let r_rpy = lower(&mut rpy);
        rpy.set_far_field(Far::Mobility(Arc::new(ThickRpy)));
        assert!(rpy.has_divergence());
        let mut copy = rpy.fresh(&system, true);
        for h in [&mut rpy, &mut copy] {
            assert_eq!(h.far_field().map(|f| f.name()), Some("thick-rpy"));
            h.update(&system).expect("update");
            let r = lower(h);
            for j in 0..18 {
                for i in j..18 {
                    assert!((r[(i, j)] - 2.0 * r_rpy[(i, j)]).abs() < 1e-9 * r_rpy[(0, 0)], "({i}, {j})");
                }
            }
        }
    }
}
