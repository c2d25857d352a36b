//! The far field: the grand mobility `M_inf` of the spheres that [`super::Hydrodynamics`] assembles,
//! factors and inverts before the near-field corrections are added (docs/physics.md §2-§3). Free-space
//! RPY is the one implementation today; a wall-corrected (Rotne-Prager-Blake) or a blob mobility is
//! another implementation of [`FarField`], with no change to the hydrodynamics or the integrators.

use faer::MatMut;
use nalgebra::Vector3;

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
}
