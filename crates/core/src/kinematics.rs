//! How the spheres move with the degrees of freedom (docs/physics.md §9): the kinematic operator `K` maps
//! the generalised velocities `U` of the degrees of freedom to the 6N sphere velocities, `u = K U`, and
//! sphere forces to generalised forces, `Q = K^T q`. The integrators step `U`; the hydrodynamics hands them
//! the friction of the degrees of freedom, `K^T R K`.
//!
//! A sphere is free (its own six degrees of freedom, `K` the identity on its block), fixed (none: it stays
//! where it is, but takes part in hydrodynamics and contact, e.g. a collector grain or an obstacle), or a
//! member of a body ([`Body`]: the degrees of freedom of its frame shared by its members, rows of `K` of the
//! form `U_b + W_b x r_i`, and for a distance joint each member's own spin). The kinematics owns the
//! bodies, because their orientation is part of `K`; the
//! schemes see only the degrees of freedom, and the configuration moves through [`Kinematics::advance`]
//! and [`Kinematics::displace`].

use crate::body::{Body, DofBlock, Joint};
use crate::system::State;
use nalgebra::{Matrix6, UnitQuaternion, Vector3};

/// What moves a sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Role {
    /// Its own six components, at this offset among the degrees of freedom.
    Free(usize),
    Fixed,
    /// A member of this body.
    Member(usize),
}

/// The map between degrees of freedom and sphere velocities. Generalised vectors of the degrees of freedom
/// follow the spheres: six components for each free sphere and [`Body::width`] for each body (at its
/// first member), in the order of the spheres.
#[derive(Clone, Debug, PartialEq)]
pub struct Kinematics {
    role: Vec<Role>,
    /// The bodies and the offsets of their components.
    bodies: Vec<(usize, Body)>,
    dofs: usize,
}

impl Kinematics {
    /// Every sphere free: `K = I`.
    pub fn free(spheres: usize) -> Self {
        Kinematics { role: (0..spheres).map(|i| Role::Free(6 * i)).collect(), bodies: Vec::new(), dofs: 6 * spheres }
    }

    /// Spheres marked `fixed` have no degrees of freedom.
    pub fn with_fixed(fixed: &[bool]) -> Self {
        Self::with_bodies(fixed, Vec::new())
    }

    /// Fixed spheres, bodies (whose members must be neither fixed nor in another body) and free spheres
    /// (the rest).
    pub fn with_bodies(fixed: &[bool], bodies: Vec<Body>) -> Self {
        let mut role: Vec<Role> = fixed.iter().map(|&f| if f { Role::Fixed } else { Role::Free(0) }).collect();
        for (b, body) in bodies.iter().enumerate() {
            for &i in &body.members {
                assert_eq!(role[i], Role::Free(0), "sphere {i} is fixed or in two bodies");
                role[i] = Role::Member(b);
            }
        }
        let mut offsets = vec![None; bodies.len()];
        let mut dofs = 0;
        for r in role.iter_mut() {
            match r {
                Role::Free(o) => {
                    *o = dofs;
                    dofs += 6;
                }
                Role::Member(b) if offsets[*b].is_none() => {
                    offsets[*b] = Some(dofs);
                    dofs += bodies[*b].width();
                }
                _ => {}
            }
        }
        let bodies = offsets.into_iter().map(|o| o.expect("a body has members")).zip(bodies).collect();
        Kinematics { role, bodies, dofs }
    }

    /// Number of generalised velocities.
    /// Number of spheres.
    pub fn spheres(&self) -> usize {
        self.role.len()
    }

    pub fn dofs(&self) -> usize {
        self.dofs
    }

    /// Whether `K = I` (every sphere free): the schemes' vectors are the sphere vectors.
    pub fn is_identity(&self) -> bool {
        self.dofs == 6 * self.role.len() && self.bodies.is_empty()
    }

    pub fn is_fixed(&self, sphere: usize) -> bool {
        self.role[sphere] == Role::Fixed
    }

    /// The body sphere `sphere` belongs to, if any.
    pub fn body_of(&self, sphere: usize) -> Option<usize> {
        match self.role[sphere] {
            Role::Member(b) => Some(b),
            _ => None,
        }
    }

    /// The bodies, with the offsets of their components.
    pub fn bodies(&self) -> impl Iterator<Item = (usize, &Body)> + '_ {
        self.bodies.iter().map(|(o, b)| (*o, b))
    }

    pub fn has_bodies(&self) -> bool {
        !self.bodies.is_empty()
    }

    /// Whether a body frame turns (a body of two or more members): its `K`, and so its mobility in the
    /// lab frame, then depends on its orientation, even where the spheres' mobility is divergence-free.
    pub fn has_turning_frames(&self) -> bool {
        self.bodies.iter().any(|(_, b)| b.turning() > 0)
    }

    /// The spheres with six degrees of freedom of their own and their offsets (free spheres only).
    pub fn free_spheres(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.role.iter().enumerate().filter_map(|(i, r)| match r {
            Role::Free(o) => Some((i, *o)),
            _ => None,
        })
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
        for (o, body) in &self.bodies {
            body.gather(sphere, &mut dof[*o..o + body.width()]);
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
        for (o, body) in &self.bodies {
            body.spread(&dof[*o..o + body.width()], sphere);
        }
    }

    /// The generalised velocity of the state (`U` with `K U = u`; a body's by [`Body::velocity_of`]).
    pub fn velocity_of(&self, state: &State, dof: &mut [f64]) {
        self.gather_free(&state.velocity, dof);
        for (o, body) in &self.bodies {
            body.velocity_of(state, &mut dof[*o..o + body.width()]);
        }
    }

    /// Per degree of freedom, whether the mobility depends on it: translations, and a body frame's
    /// rotations (its `K` turns with it); not the rotation of a sphere, free or spinning in a distance
    /// joint (a sphere's friction does not depend on its orientation).
    pub fn moves_mobility(&self) -> Vec<bool> {
        let mut out = vec![true; self.dofs];
        for (_, o) in self.free_spheres() {
            out[o + 3..o + 6].fill(false);
        }
        for (o, body) in &self.bodies {
            out[o + body.frame_width()..o + body.width()].fill(false);
        }
        out
    }

    /// The free spheres' rows of a sphere vector (a selection, `K^T` restricted to them).
    fn gather_free(&self, sphere: &[f64], dof: &mut [f64]) {
        if self.is_identity() {
            dof.copy_from_slice(sphere);
            return;
        }
        for (i, o) in self.free_spheres() {
            dof[o..o + 6].copy_from_slice(&sphere[6 * i..6 * i + 6]);
        }
    }

    /// The row of the 6N sphere vector that generalised row `dof` moves (for naming the particle of a
    /// failed pivot; a body's rows name its first member).
    pub fn sphere_row(&self, dof: usize) -> usize {
        if let Some((i, o)) = self.free_spheres().find(|&(_, o)| (o..o + 6).contains(&dof)) {
            return 6 * i + dof - o;
        }
        self.bodies
            .iter()
            .find(|(o, b)| (*o..o + b.width()).contains(&dof))
            .map_or(dof, |(o, b)| 6 * b.members[0] + (dof - o).min(5))
    }

    /// `K^T R K` (lower triangle into `out`, `dofs` square) of the sphere resistance whose lower triangle is
    /// `r` (6N square).
    pub fn project_lower(&self, r: faer::MatRef<'_, f64>, mut out: faer::MatMut<'_, f64>) {
        let sym = |i: usize, j: usize| if i >= j { r[(i, j)] } else { r[(j, i)] };
        // each block of degrees of freedom: its offset and the spheres it moves with their K blocks
        let mut blocks: Vec<DofBlock> = self
            .free_spheres()
            .map(|(i, o)| DofBlock { offset: o, width: 6, spheres: vec![(i, Matrix6::identity())] })
            .collect();
        for (o, body) in &self.bodies {
            blocks.extend(body.blocks(*o));
        }
        for a in &blocks {
            for b in blocks.iter().filter(|b| b.offset <= a.offset) {
                let mut block = Matrix6::<f64>::zeros();
                for (i, ki) in &a.spheres {
                    for (j, kj) in &b.spheres {
                        let rij = Matrix6::from_fn(|p, q| sym(6 * i + p, 6 * j + q));
                        block += ki.transpose() * rij * kj;
                    }
                }
                for p in 0..a.width {
                    for q in (0..b.width).filter(|q| a.offset + p >= b.offset + q) {
                        out[(a.offset + p, b.offset + q)] = block[(p, q)];
                    }
                }
            }
        }
        // a rigid body's own friction, computed once with a converged model and turned with it
        for (o, body) in &self.bodies {
            if let Some(d) = body.own_friction() {
                for p in 0..6 {
                    for q in 0..=p {
                        out[(o + p, o + q)] += d[(p, q)];
                    }
                }
            }
        }
    }

    /// Sets the velocities from the generalised velocities `u` and moves the configuration over `dt`
    /// with them (§1): free spheres by `x' = x + U dt`, `q' = exp(W dt) q`; body frames by
    /// [`Body::advance`] with their angular momentum `L = J W` held, their members placed from the
    /// body frame and turned with it (rigid) or by their own spin (distance), and the frame's angular
    /// velocity taken at the new orientation.
    pub fn advance(&mut self, state: &mut State, u: &[f64], dt: f64) {
        self.spread(u, &mut state.velocity);
        for (i, r) in self.role.iter().enumerate() {
            if matches!(r, Role::Free(_)) {
                let (u, w) = (state.translational(i), state.angular(i));
                state.positions[i] += u * dt;
                state.orientations[i] = UnitQuaternion::from_scaled_axis(w * dt) * state.orientations[i];
            }
        }
        let mut v = Vec::new();
        for (o, body) in &mut self.bodies {
            v.clear();
            v.extend_from_slice(&u[*o..*o + body.width()]);
            let (centre, w) = body.frame_motion(&v);
            let l = body.inertia() * w;
            let before = body.orientation;
            let w = body.advance(&centre, &l, dt);
            let w = body.to_body(&w);
            let turn = body.orientation * before.inverse();
            body.place(&mut state.positions);
            v[3..body.frame_width()].copy_from_slice(&w.as_slice()[..body.turning()]);
            body.spread(&v, &mut state.velocity);
            for &i in &body.members {
                state.orientations[i] = match body.joint() {
                    Joint::Rigid => turn,
                    Joint::Distance => UnitQuaternion::from_scaled_axis(state.angular(i) * dt),
                } * state.orientations[i];
            }
        }
    }

    /// Moves the configuration by the generalised displacement `d`: translations and rotation vectors (a
    /// body frame's on its axes), `x' = x + d`, `q' = exp(theta) q`.
    pub fn displace(&mut self, state: &mut State, d: &[f64]) {
        for (i, o) in self.free_spheres().collect::<Vec<_>>() {
            state.positions[i] += Vector3::from_column_slice(&d[o..o + 3]);
            let th = Vector3::from_column_slice(&d[o + 3..o + 6]);
            state.orientations[i] = UnitQuaternion::from_scaled_axis(th) * state.orientations[i];
        }
        for (o, body) in &mut self.bodies {
            let d = &d[*o..*o + body.width()];
            let (shift, theta) = body.frame_motion(d);
            body.displace(&shift, &theta);
            body.place(&mut state.positions);
            for (k, &i) in body.members.iter().enumerate() {
                let theta = match body.joint() {
                    Joint::Rigid => theta,
                    Joint::Distance => Vector3::from_column_slice(&d[body.frame_width() + 3 * k..][..3]),
                };
                state.orientations[i] = UnitQuaternion::from_scaled_axis(theta) * state.orientations[i];
            }
        }
    }
}
