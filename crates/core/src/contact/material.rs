//! Contact materials and walls (scene tables `[materials.NAME]`, `[[walls]]` and a collector's
//! `collector_material`).

use crate::geometry::Surface;

/// Elastic and dissipative constants of a material (docs/physics.md §6).
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Young's modulus `Y`, Pa.
    pub young: f64,
    /// Poisson ratio `nu`, in (-1, 0.5].
    pub poisson: f64,
    /// Dissipative constant `A` of viscoelastic Hertz contact, s.
    pub damping: f64,
    /// Coulomb friction coefficient.
    pub friction: f64,
    /// Viscous tangential coefficient `gamma_t`, N s/m.
    pub tangential_damping: f64,
    /// Two free spheres of sticky materials that touch merge into one rigid body (perfectly inelastic,
    /// docs/physics.md §9) instead of bouncing.
    pub sticky: bool,
}

/// A fixed surface that spheres touch (a plane wall, whose normal points to where the particles live, or a
/// collector ball) and its material.
#[derive(Clone, Debug, PartialEq)]
pub struct Wall {
    pub surface: Surface,
    pub material: Material,
}
