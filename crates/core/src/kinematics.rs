//! How the spheres move with the degrees of freedom (docs/physics.md §9): the kinematic operator `K` maps
//! the generalised velocities `U` of the degrees of freedom to the 6N sphere velocities, `u = K U`, and
//! sphere forces to generalised forces, `Q = K^T q`. The integrators step `U`; the hydrodynamics hands them
//! the friction of the degrees of freedom, `K^T R K`.
//!
//! Today a sphere is either free (its own six degrees of freedom, `K` the identity on its block) or fixed
//! (none: it stays where it is, but takes part in hydrodynamics and contact, e.g. a collector grain or an
//! obstacle). Rigid and jointed bodies (several spheres sharing six degrees of freedom) come next; they
//! add rows of `K` of the form `U_b + W_b x r_i` and nothing else changes for the schemes.

use crate::system::State;

/// The map between degrees of freedom and sphere velocities. Generalised vectors of the degrees of freedom
/// keep the sphere order: the six components of each free sphere, in the order of the spheres.
#[derive(Clone, Debug, PartialEq)]
pub struct Kinematics {
    /// For each sphere, the offset of its six components in the vector of degrees of freedom, or `None`
    /// for a fixed sphere.
    offset: Vec<Option<usize>>,
    dofs: usize,
}

impl Kinematics {
    /// Every sphere free: `K = I`.
    pub fn free(spheres: usize) -> Self {
        Kinematics { offset: (0..spheres).map(|i| Some(6 * i)).collect(), dofs: 6 * spheres }
    }

    /// Spheres marked `fixed` have no degrees of freedom.
    pub fn with_fixed(fixed: &[bool]) -> Self {
        let mut dofs = 0;
        let offset = fixed
            .iter()
            .map(|&f| {
                (!f).then(|| {
                    dofs += 6;
                    dofs - 6
                })
            })
            .collect();
        Kinematics { offset, dofs }
    }

    /// Number of generalised velocities.
    pub fn dofs(&self) -> usize {
        self.dofs
    }

    /// Whether `K = I` (every sphere free): the schemes' vectors are the sphere vectors.
    pub fn is_identity(&self) -> bool {
        self.dofs == 6 * self.offset.len()
    }

    pub fn is_fixed(&self, sphere: usize) -> bool {
        self.offset[sphere].is_none()
    }

    /// The spheres and their offsets among the degrees of freedom (free spheres only).
    pub fn free_spheres(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.offset.iter().enumerate().filter_map(|(i, o)| o.map(|o| (i, o)))
    }

    /// `Q = K^T q`: sphere forces (6N) to generalised forces.
    pub fn gather(&self, sphere: &[f64], dof: &mut [f64]) {
        if self.is_identity() {
            dof.copy_from_slice(sphere);
            return;
        }
        for (i, o) in self.free_spheres() {
            dof[o..o + 6].copy_from_slice(&sphere[6 * i..6 * i + 6]);
        }
    }

    /// `u = K U`: generalised velocities to sphere velocities (fixed spheres at rest).
    pub fn spread(&self, dof: &[f64], sphere: &mut [f64]) {
        if self.is_identity() {
            sphere.copy_from_slice(dof);
            return;
        }
        sphere.fill(0.0);
        for (i, o) in self.free_spheres() {
            sphere[6 * i..6 * i + 6].copy_from_slice(&dof[o..o + 6]);
        }
    }

    /// The generalised velocity of the state (`U` with `K U = u`; for free and fixed spheres, `K^T u`).
    pub fn velocity_of(&self, state: &State, dof: &mut [f64]) {
        self.gather(&state.velocity, dof)
    }

    /// The row of the 6N sphere vector that generalised row `dof` moves (for naming the particle of a
    /// failed pivot).
    pub fn sphere_row(&self, dof: usize) -> usize {
        self.free_spheres().find(|&(_, o)| (o..o + 6).contains(&dof)).map_or(dof, |(i, o)| 6 * i + dof - o)
    }

    /// The indices `(sphere row, dof row)` of a dense projection `K^T R K` for selection maps: every pair
    /// of rows of free spheres.
    pub fn rows(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.free_spheres().flat_map(|(i, o)| (0..6).map(move |k| (6 * i + k, o + k)))
    }
}
