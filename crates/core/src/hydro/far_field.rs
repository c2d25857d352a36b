//! The far field: what [`super::Hydrodynamics`] builds the friction from before the near-field corrections
//! are added (docs/physics.md §2-§3). Either a grand mobility `M_inf` of the spheres, which it factors and
//! inverts ([`FarField`]: free-space RPY; a wall-corrected mobility next), or a resistance the model forms
//! itself ([`FarResistance`]: the multiblob model, the stresslet-level Schur complement of `stokesian`). A new one is a
//! new implementation, with no change to the hydrodynamics or the integrators.

use super::rpy::PairBlocks;
use super::NotPositiveDefinite;
use faer::MatMut;
use nalgebra::Vector3;
use std::sync::Arc;

/// The far field of a model, in one of its two forms.
#[derive(Clone)]
pub enum Far {
    Mobility(Arc<dyn FarField>),
    Resistance(Arc<dyn FarResistance>),
}

impl Far {
    pub fn name(&self) -> &'static str {
        match self {
            Far::Mobility(f) => f.name(),
            Far::Resistance(f) => f.name(),
        }
    }
    pub fn divergence_free(&self) -> bool {
        match self {
            Far::Mobility(f) => f.divergence_free(),
            Far::Resistance(f) => f.divergence_free(),
        }
    }
}

/// A far field that forms the 6N x 6N resistance of the spheres itself (it owns whatever buffers that takes).
pub trait FarResistance: Send + Sync {
    fn name(&self) -> &'static str;
    /// Writes the lower triangle of `R` (order `(F_1, T_1, F_2, ...)` against `(U_1, W_1, U_2, ...)`) for
    /// spheres of `radii` at `positions` in a fluid of `viscosity`; symmetric positive definite.
    fn resistance_lower(
        &self,
        r: MatMut<'_, f64>,
        positions: &[Vector3<f64>],
        radii: &[f64],
        viscosity: f64,
    ) -> Result<(), NotPositiveDefinite>;
    /// Whether `div R^-1 = 0` for every configuration.
    fn divergence_free(&self) -> bool;
    /// Adds the force a straining flow exerts on the spheres, `R_FE e` (6N), for the ambient rates of strain `e`
    /// at the spheres (5N, the basis of `stresslet`), in the configuration of the last
    /// [`resistance_lower`](Self::resistance_lower). Returns whether the far field couples strain to force
    /// at all (a force-torque-level model does not).
    fn add_strain_force(&self, _e: &[f64], _out: &mut [f64]) -> bool {
        false
    }
    /// Writes the far field's stresslets (5N, the basis of `stresslet`; the particles' stresslets, so that an
    /// isolated rigid sphere has `(20/3) pi mu a^3 e`) of spheres moving at `v = (U - U_inf, W - Omega_inf)`
    /// (6N) in ambient rates of strain `e` (5N), in the configuration of the last
    /// [`resistance_lower`](Self::resistance_lower). Returns whether the far field has stresslets at all.
    fn stresslets(&self, _v: &[f64], _e: &[f64], _out: &mut [f64]) -> bool {
        false
    }
}

/// A far-field grand mobility of spheres.
pub trait FarField: Send + Sync {
    /// Name, for messages.
    fn name(&self) -> &'static str;
    /// Writes the lower triangle of `M_inf` (6N x 6N, order `(U_1, W_1, U_2, ...)`, docs/physics.md §0) for
    /// spheres of `radii` at `positions` in a fluid of `viscosity`. It must be symmetric positive definite
    /// for every configuration, overlapping spheres included.
    fn assemble_lower(&self, m: MatMut<'_, f64>, positions: &[Vector3<f64>], radii: &[f64], viscosity: f64);
    /// Whether `div M_inf = 0` for every configuration, so that only the corrections can make the
    /// Brownian drift `kT div M` non-zero (docs/physics.md §5.5).
    fn divergence_free(&self) -> bool;
    /// The blocks coupling sphere `j` (radius `aj` at `xj`) to a different sphere `i`: the off-diagonal 6x6 of
    /// [`assemble_lower`](Self::assemble_lower), for the far field one group of spheres induces on another
    /// ([`super::blocks`]).
    fn pair(&self, ai: f64, aj: f64, xi: &Vector3<f64>, xj: &Vector3<f64>, viscosity: f64) -> PairBlocks;
}

/// Free-space Rotne-Prager-Yamakawa with translation-rotation coupling, regularised for overlapping
/// spheres of any sizes (docs/physics.md §2): positive definite, divergence-free.
#[derive(Clone, Copy, Debug, Default)]
pub struct Rpy;

impl FarField for Rpy {
    fn name(&self) -> &'static str {
        "rpy"
    }
    fn assemble_lower(&self, m: MatMut<'_, f64>, positions: &[Vector3<f64>], radii: &[f64], viscosity: f64) {
        super::mobility::assemble_rpy_lower(m, positions, radii, viscosity);
    }
    fn divergence_free(&self) -> bool {
        true
    }
    fn pair(&self, ai: f64, aj: f64, xi: &Vector3<f64>, xj: &Vector3<f64>, viscosity: f64) -> PairBlocks {
        super::rpy::pair_blocks(ai, aj, &(xi - xj), viscosity)
    }
}
