//! Bodies of spheres (docs/physics.md §9): a body owns member spheres at fixed offsets in its frame and
//! moves them with its degrees of freedom, the velocity `U_b` of its centre of mass and the angular
//! velocity of its frame, and, for a distance joint, each member's own spin.
//!
//! The body frame is the frame of the principal axes of inertia, and the frame's angular degrees of
//! freedom are the components `w = Q^T W_b` on those axes. The mass of a body is then the constant
//! diagonal `(m, m, m, J_1, J_2, J_3)` (and `J_i` on each spin), so every scheme's algebra (products,
//! solves and square roots of `M_m`) is that of free spheres.
//!
//! - [`Joint::Rigid`] (glued): members move as `U_i = U_b + W_b x r_i`, `W_i = W_b` with `r_i = Q s_i`
//!   (`u = K V`, member block `K_i = [[I, -[r_i]x Q], [0, Q]]`); forces gather as `F_b = sum F_i`,
//!   `t = Q^T sum (T_i + r_i x F_i)` (`K^T q`); the moments include the members' own `2/5 m a^2`.
//! - [`Joint::Distance`] (every centre distance fixed, seed §3.2.1): the centres move as the rigid frame,
//!   `U_i = U_b + W_b x r_i`, and each member spins freely, `W_i = w_i` (`K'` of width `6 + 3n`). The frame's
//!   moments are the orbital `sum m_i (|r_i|^2 I - r_i r_i^T)`. Where members are collinear, rotation
//!   about their line moves no centre: that axis is not a degree of freedom (a dimer's frame has two).
//!
//! A friction `R` of the spheres becomes the body's `K^T R K`. The constraint forces of a distance joint
//! never appear: `K'` spans exactly the motions that keep the distances, so every scheme's implicit drag
//! and noise act in the constrained space, at any `dt / tau`. Positions are placed from the body frame, so
//! a body's shape never drifts; the frame's rotation is stepped in angular momentum, which a free body
//! keeps exactly while it precesses.

use crate::hydro::rpy::cross_matrix;
use crate::system::{Particle, State};
use nalgebra::{Matrix3, Matrix6, UnitQuaternion, Vector3};

/// How a body's members are held together.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Joint {
    /// Glued: one rigid body, the members share one angular velocity.
    #[default]
    Rigid,
    /// Every centre-to-centre distance fixed; each member spins freely.
    Distance,
}

impl Joint {
    /// The scene's name of the joint.
    pub fn name(self) -> &'static str {
        match self {
            Joint::Rigid => "rigid",
            Joint::Distance => "distance",
        }
    }
}

/// Consecutive degrees of freedom (`offset`, `width` of them) and the spheres they move, each with its
/// 6 x `width` block of `K` (the first `width` columns of a 6 x 6 matrix).
#[derive(Clone, Debug, PartialEq)]
pub struct DofBlock {
    pub offset: usize,
    pub width: usize,
    pub spheres: Vec<(usize, Matrix6<f64>)>,
}

/// A body of spheres.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// The member spheres (indices into the system's spheres).
    pub members: Vec<usize>,
    /// Members' centres relative to the centre of mass, in the body frame (`s_i`).
    offsets: Vec<Vector3<f64>>,
    mass: f64,
    /// Principal moments of inertia of the frame about the centre of mass: rigid, the members' own
    /// `2/5 m a^2` included; distance, orbital only, in descending order (a dropped axis's is zero).
    moments: Vector3<f64>,
    joint: Joint,
    /// The number of the frame's rotational degrees of freedom (3; 2 for collinear distance members, 0
    /// for a distance body of one sphere).
    turning: usize,
    /// A rigid body's own friction correction `R_converged - R_model` of the body alone, in body-frame
    /// coordinates (translations and rotations on the principal axes), added to `K^T R K` every step
    /// ([`crate::hydro::own_friction`]).
    own_friction: Option<Matrix6<f64>>,
    /// Centre of mass `X_b`, m.
    pub centre: Vector3<f64>,
    /// Rotation from the body frame to the lab frame.
    pub orientation: UnitQuaternion<f64>,
}

/// The defining data of a [`Body`], for checkpoints: members, joint, body-frame offsets, mass, principal
/// moments, centre of mass and orientation.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyParts {
    pub members: Vec<usize>,
    pub joint: Joint,
    pub offsets: Vec<Vector3<f64>>,
    pub mass: f64,
    pub moments: Vector3<f64>,
    pub centre: Vector3<f64>,
    pub orientation: UnitQuaternion<f64>,
    pub own_friction: Option<Matrix6<f64>>,
}

/// Frame moments below this fraction of the largest are axes about which no centre moves (collinear
/// members of a distance joint: round-off leaves `1e-32` of the others there).
const DEGENERATE: f64 = 1e-10;

/// The frame's rotational degrees of freedom for principal `moments` (descending for distance joints).
fn turning(joint: Joint, moments: &Vector3<f64>) -> usize {
    match joint {
        Joint::Rigid => 3,
        Joint::Distance => moments.iter().filter(|&&j| j > DEGENERATE * moments.max() && j > 0.0).count(),
    }
}

impl Body {
    /// The body of `members` as they are now (`positions` of every sphere), its frame on its principal
    /// axes.
    pub fn new(members: Vec<usize>, joint: Joint, particles: &[Particle], positions: &[Vector3<f64>]) -> Self {
        assert!(!members.is_empty(), "a body has members");
        let mass: f64 = members.iter().map(|&i| particles[i].mass()).sum();
        let centre = members.iter().map(|&i| positions[i] * particles[i].mass()).sum::<Vector3<f64>>() / mass;
        let arms: Vec<Vector3<f64>> = members.iter().map(|&i| positions[i] - centre).collect();
        // parallel axes: J = sum [J_i I + m_i (|r|^2 I - r r^T)], the J_i only where members turn with it
        let own = |p: &Particle| if joint == Joint::Rigid { p.inertia() } else { 0.0 };
        let inertia: Matrix3<f64> = members
            .iter()
            .zip(&arms)
            .map(|(&i, r)| {
                let p = &particles[i];
                Matrix3::identity() * (own(p) + p.mass() * r.norm_squared()) - r * r.transpose() * p.mass()
            })
            .sum();
        let eigen = inertia.symmetric_eigen();
        let (mut axes, mut moments) = (eigen.eigenvectors, eigen.eigenvalues);
        if joint == Joint::Distance {
            // descending, so that the axes a collinear frame drops are the last
            let mut order = [0, 1, 2];
            order.sort_by(|&a, &b| moments[b].total_cmp(&moments[a]));
            axes = Matrix3::from_columns(&order.map(|k| eigen.eigenvectors.column(k).into_owned()));
            moments = Vector3::from(order.map(|k| eigen.eigenvalues[k].max(0.0)));
        }
        if axes.determinant() < 0.0 {
            axes.set_column(2, &-axes.column(2));
        }
        let orientation = UnitQuaternion::from_matrix(&axes);
        let offsets = arms.iter().map(|r| orientation.inverse() * r).collect();
        let turning = turning(joint, &moments);
        Body { members, offsets, mass, moments, joint, turning, own_friction: None, centre, orientation }
    }

    /// A body from its parts, as [`parts`](Self::parts) gives them (a checkpoint's).
    pub fn from_parts(parts: BodyParts) -> Self {
        let BodyParts { members, joint, offsets, mass, moments, centre, orientation, own_friction } = parts;
        let turning = turning(joint, &moments);
        Body { members, offsets, mass, moments, joint, turning, own_friction, centre, orientation }
    }

    /// Everything that defines the body, exactly.
    pub fn parts(&self) -> BodyParts {
        BodyParts {
            members: self.members.clone(),
            joint: self.joint,
            offsets: self.offsets.clone(),
            mass: self.mass,
            moments: self.moments,
            centre: self.centre,
            orientation: self.orientation,
            own_friction: self.own_friction,
        }
    }

    /// `P = blockdiag(Q, I)`: from body-frame coordinates to the degrees of freedom (translations in the
    /// lab, rotations on the principal axes).
    fn to_dofs(&self) -> Matrix6<f64> {
        let mut p = Matrix6::identity();
        p.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.axes());
        p
    }

    /// Sets a rigid body's own friction correction from `delta`, given in its degrees of freedom at its
    /// current pose (stored in the body frame, `P^T delta P`, so that it turns with the body).
    pub fn set_own_friction(&mut self, delta: &Matrix6<f64>) {
        assert_eq!(self.joint, Joint::Rigid, "an own friction is a rigid body's");
        let p = self.to_dofs();
        self.own_friction = Some(p.transpose() * delta * p);
    }

    /// The own friction correction in the degrees of freedom at the current pose, `P delta_body P^T`.
    pub fn own_friction(&self) -> Option<Matrix6<f64>> {
        self.own_friction.map(|d| {
            let p = self.to_dofs();
            p * d * p.transpose()
        })
    }

    pub fn joint(&self) -> Joint {
        self.joint
    }

    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// The frame's principal moments of inertia `J_1, J_2, J_3`, kg m^2: its angular masses.
    pub fn moments(&self) -> Vector3<f64> {
        self.moments
    }

    /// The number of the frame's rotational degrees of freedom (3, or fewer for a degenerate distance
    /// frame).
    pub fn turning(&self) -> usize {
        self.turning
    }

    /// The frame's degrees of freedom: its translation and its rotations.
    pub fn frame_width(&self) -> usize {
        3 + self.turning
    }

    /// The body's degrees of freedom: the frame's and, for a distance joint, three spins per member.
    pub fn width(&self) -> usize {
        self.frame_width() + if self.joint == Joint::Distance { 3 * self.members.len() } else { 0 }
    }

    /// The offset among the body's degrees of freedom of member `k`'s spin (distance joints).
    fn spin(&self, k: usize) -> usize {
        self.frame_width() + 3 * k
    }

    /// The frame's inertia tensor about the centre of mass in the lab frame, `Q diag(J) Q^T`.
    pub fn inertia(&self) -> Matrix3<f64> {
        let q = self.axes();
        q * Matrix3::from_diagonal(&self.moments) * q.transpose()
    }

    /// The rotation matrix `Q` of the body frame (its columns the principal axes in the lab).
    fn axes(&self) -> Matrix3<f64> {
        *self.orientation.to_rotation_matrix().matrix()
    }

    /// The lever arm `r_k = Q s_k` of member `k` (the `k`-th of [`members`](Self::members)).
    pub fn arm(&self, k: usize) -> Vector3<f64> {
        self.axes() * self.offsets[k]
    }

    /// The lab-frame angular velocity of the frame's components `w` (on its first `turning` axes).
    fn frame_lab(&self, w: &[f64]) -> Vector3<f64> {
        let mut body = Vector3::zeros();
        body.as_mut_slice()[..self.turning].copy_from_slice(&w[..self.turning]);
        self.to_lab(&body)
    }

    /// The frame's lab-frame velocity `(U_b, W_b)` from its members' in `state`. Rigid: the first member's,
    /// `W_b = W_i`, `U_b = U_i - W_b x r_i`; distance: the centres' rigid motion, by least squares over the
    /// members (exact when the state keeps the distances), `W_b` only on the frame's axes.
    pub fn velocity(&self, state: &State) -> (Vector3<f64>, Vector3<f64>) {
        if self.joint == Joint::Rigid {
            let i = self.members[0];
            let w = state.angular(i);
            return (state.translational(i) - w.cross(&self.arm(0)), w);
        }
        let n = self.members.len() as f64;
        let s = self.offsets.iter().sum::<Vector3<f64>>() / n;
        let u = self.members.iter().map(|&i| state.translational(i)).sum::<Vector3<f64>>() / n;
        // u_i - u = W x (r_i - r), in the body frame: A w = sum d_i x Q^T (u_i - u)
        let (mut a, mut b) = (Matrix3::zeros(), Vector3::zeros());
        for (k, &i) in self.members.iter().enumerate() {
            let d = self.offsets[k] - s;
            a += Matrix3::identity() * d.norm_squared() - d * d.transpose();
            b += d.cross(&self.to_body(&(state.translational(i) - u)));
        }
        let t = self.turning;
        let mut w = Vector3::zeros();
        if t > 0 {
            let solved = a.view((0, 0), (t, t)).into_owned().lu().solve(&b.rows(0, t).into_owned());
            w.rows_mut(0, t).copy_from(&solved.unwrap_or_else(|| nalgebra::DVector::zeros(t)));
        }
        let w = self.to_lab(&w);
        (u - w.cross(&(self.axes() * s)), w)
    }

    /// The body's generalised velocity when it moves rigidly with `(u, w)` (lab frame): the frame's
    /// components and, for a distance joint, every member spinning at `w`.
    pub fn moving(&self, u: &Vector3<f64>, w: &Vector3<f64>) -> Vec<f64> {
        let mut v = vec![0.0; self.width()];
        v[..3].copy_from_slice(u.as_slice());
        v[3..3 + self.turning].copy_from_slice(&self.to_body(w).as_slice()[..self.turning]);
        for k in (0..self.members.len()).filter(|_| self.joint == Joint::Distance) {
            v[self.spin(k)..self.spin(k) + 3].copy_from_slice(w.as_slice());
        }
        v
    }

    /// The body's generalised velocity (its [`width`](Self::width) components) in `state`.
    pub fn velocity_of(&self, state: &State, out: &mut [f64]) {
        let (u, w) = self.velocity(state);
        out.copy_from_slice(&self.moving(&u, &w));
        for (k, &i) in self.members.iter().enumerate().filter(|_| self.joint == Joint::Distance) {
            out[self.spin(k)..self.spin(k) + 3].copy_from_slice(state.angular(i).as_slice());
        }
    }

    /// Places the members (`positions` of every sphere) at `X_b + Q s_i`.
    pub fn place(&self, positions: &mut [Vector3<f64>]) {
        for (k, &i) in self.members.iter().enumerate() {
            positions[i] = self.centre + self.arm(k);
        }
    }

    /// `K^T q` (into `out`, [`width`](Self::width) long) from the generalised forces of every sphere (6N,
    /// `(F_i, T_i)` per sphere): `F_b`, the frame torque on its axes, and the members' torques on their
    /// spins.
    pub fn gather(&self, sphere: &[f64], out: &mut [f64]) {
        let q = self.axes();
        let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
        for (k, (&i, s)) in self.members.iter().zip(&self.offsets).enumerate() {
            let f = Vector3::from_column_slice(&sphere[6 * i..6 * i + 3]);
            let t = Vector3::from_column_slice(&sphere[6 * i + 3..6 * i + 6]);
            force += f;
            torque += (q * s).cross(&f);
            match self.joint {
                Joint::Rigid => torque += t,
                Joint::Distance => out[self.spin(k)..self.spin(k) + 3].copy_from_slice(t.as_slice()),
            }
        }
        let t = q.transpose() * torque;
        out[..3].copy_from_slice(force.as_slice());
        out[3..3 + self.turning].copy_from_slice(&t.as_slice()[..self.turning]);
    }

    /// `u = K V`: the members' velocities (their rows of the 6N `sphere`) for body velocity `v`.
    pub fn spread(&self, v: &[f64], sphere: &mut [f64]) {
        let q = self.axes();
        let u = Vector3::from_column_slice(&v[..3]);
        let w = self.frame_lab(&v[3..]);
        for (k, (&i, s)) in self.members.iter().zip(&self.offsets).enumerate() {
            sphere[6 * i..6 * i + 3].copy_from_slice((u + w.cross(&(q * s))).as_slice());
            match self.joint {
                Joint::Rigid => sphere[6 * i + 3..6 * i + 6].copy_from_slice(w.as_slice()),
                Joint::Distance => sphere[6 * i + 3..6 * i + 6].copy_from_slice(&v[self.spin(k)..self.spin(k) + 3]),
            }
        }
    }

    /// The body's blocks of `K` with its degrees of freedom at `offset`: rigid, one block
    /// `K_k = [[I, -[r_k]x Q], [0, Q]]`; distance, the frame's `[[I, -[r_k]x Q], [0, 0]]` and one
    /// `[[0], [I]]` per spin.
    pub fn blocks(&self, offset: usize) -> Vec<DofBlock> {
        let q = self.axes();
        let frame = self
            .members
            .iter()
            .zip(&self.offsets)
            .map(|(&i, s)| {
                let mut b = Matrix6::zeros();
                b.fixed_view_mut::<3, 3>(0, 0).fill_with_identity();
                let lever = -cross_matrix(&(q * s)) * q;
                b.view_mut((0, 3), (3, self.turning)).copy_from(&lever.columns(0, self.turning));
                if self.joint == Joint::Rigid {
                    b.fixed_view_mut::<3, 3>(3, 3).copy_from(&q);
                }
                (i, b)
            })
            .collect();
        let mut blocks = vec![DofBlock { offset, width: self.frame_width(), spheres: frame }];
        if self.joint == Joint::Distance {
            for (k, &i) in self.members.iter().enumerate() {
                let mut b = Matrix6::zeros();
                b.fixed_view_mut::<3, 3>(3, 0).fill_with_identity();
                blocks.push(DofBlock { offset: offset + self.spin(k), width: 3, spheres: vec![(i, b)] });
            }
        }
        blocks
    }

    /// `K^T R K` (`width` square) of the members' rows and columns of a 6N x 6N matrix `r(row, column)`
    /// of the spheres.
    pub fn project(&self, r: impl Fn(usize, usize) -> f64) -> nalgebra::DMatrix<f64> {
        let mut out = nalgebra::DMatrix::zeros(self.width(), self.width());
        let blocks = self.blocks(0);
        for a in &blocks {
            for b in &blocks {
                for (i, ki) in &a.spheres {
                    for (j, kj) in &b.spheres {
                        let rij = Matrix6::from_fn(|p, q| r(6 * i + p, 6 * j + q));
                        let block = ki.transpose() * rij * kj;
                        let mut view = out.view_mut((a.offset, b.offset), (a.width, b.width));
                        view += block.view((0, 0), (a.width, b.width));
                    }
                }
            }
        }
        out
    }

    /// The body-frame angular velocity `w = Q^T W` of a lab-frame `W`, and back.
    pub fn to_body(&self, w: &Vector3<f64>) -> Vector3<f64> {
        self.axes().transpose() * w
    }
    pub fn to_lab(&self, w: &Vector3<f64>) -> Vector3<f64> {
        self.axes() * w
    }

    /// Rotates the frame by the lab-frame rotation vector `theta` and moves it by `d`.
    pub fn displace(&mut self, d: &Vector3<f64>, theta: &Vector3<f64>) {
        self.centre += d;
        self.orientation = UnitQuaternion::from_scaled_axis(*theta) * self.orientation;
        self.orientation.renormalize();
    }

    /// The frame's translation and lab-frame rotation of the body's generalised components `v` (a
    /// velocity, or a displacement and a rotation vector).
    pub fn frame_motion(&self, v: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
        (Vector3::from_column_slice(&v[..3]), self.frame_lab(&v[3..]))
    }

    /// The frame's angular velocity `W = J^-1 L` of angular momentum `l` (about the centre of mass, lab
    /// frame), none about a dropped axis.
    pub fn angular_velocity(&self, l: &Vector3<f64>) -> Vector3<f64> {
        let b = self.to_body(l);
        let w: Vec<f64> = (0..self.turning).map(|k| b[k] / self.moments[k]).collect();
        self.frame_lab(&w)
    }

    /// Moves the frame over `dt` at centre velocity `u` with angular momentum `l` held, and returns the
    /// angular velocity at the new orientation. The rotation is the explicit midpoint on the rotation
    /// group: `W` at the orientation half a step on, then the whole step from the start (second order;
    /// `l` unchanged, so a free body keeps its angular momentum exactly while `W` precesses).
    pub fn advance(&mut self, u: &Vector3<f64>, l: &Vector3<f64>, dt: f64) -> Vector3<f64> {
        self.centre += u * dt;
        let start = self.orientation;
        let w0 = self.angular_velocity(l);
        self.orientation = UnitQuaternion::from_scaled_axis(w0 * (0.5 * dt)) * start;
        let half = self.angular_velocity(l);
        self.orientation = UnitQuaternion::from_scaled_axis(half * dt) * start;
        // products of unit quaternions drift off unit length by round-off, and a rotation matrix and a
        // quaternion rotation of a non-unit q disagree: renormalised, L stays exact
        self.orientation.renormalize();
        self.angular_velocity(l)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::{DMatrix, Vector6};
    use std::f64::consts::PI;

    fn dimer(a: [f64; 2], distance: f64) -> (Vec<Particle>, Vec<Vector3<f64>>) {
        let p = vec![Particle::sphere(a[0], 2650.0), Particle::sphere(a[1], 2650.0)];
        let x = vec![
            Vector3::new(0.3, -0.2, 0.1),
            Vector3::new(0.3, -0.2, 0.1) + Vector3::new(1.0, 2.0, -2.0) / 3.0 * distance,
        ];
        (p, x)
    }

    /// A dimer of unequal spheres: the centre of mass, the inertia `sum 2/5 m a^2` about its axis and
    /// `sum (2/5 m a^2 + m d^2)` across it; the members placed back where they were, and turned with the body.
    #[test]
    fn a_dimer_has_the_mass_properties_of_its_spheres() {
        let (p, x) = dimer([1.0, 1.5], 2.5);
        let body = Body::new(vec![0, 1], Joint::Rigid, &p, &x);
        let (m0, m1) = (p[0].mass(), p[1].mass());
        let centre = (x[0] * m0 + x[1] * m1) / (m0 + m1);
        assert_relative_eq!(body.centre, centre, epsilon = 1e-14);
        let axis = (x[1] - x[0]).normalize();
        let (d0, d1) = ((x[0] - centre).norm(), (x[1] - centre).norm());
        let own = p[0].inertia() + p[1].inertia();
        let j = body.inertia();
        assert_relative_eq!(axis.dot(&(j * axis)), own, max_relative = 1e-13);
        let across = axis.cross(&Vector3::x()).normalize();
        assert_relative_eq!(across.dot(&(j * across)), own + m0 * d0 * d0 + m1 * d1 * d1, max_relative = 1e-13);
        let mut y = vec![Vector3::zeros(); 2];
        body.place(&mut y);
        assert_relative_eq!(y[0], x[0], epsilon = 1e-14);
        let mut turned = body.clone();
        turned.displace(&Vector3::zeros(), &Vector3::new(0.2, -0.5, 0.7));
        turned.place(&mut y);
        assert_relative_eq!((y[1] - y[0]).norm(), 2.5, max_relative = 1e-14);
        assert_relative_eq!(turned.inertia().trace(), j.trace(), max_relative = 1e-13);
    }

    /// `gather` is the transpose of `spread`, and `project` is `K^T R K` with `K` written out as a matrix.
    #[test]
    fn gather_spread_and_project_are_k_transpose_k_and_k_t_r_k() {
        let (mut p, mut x) = dimer([1.0, 1.5], 2.5);
        p.push(Particle::sphere(0.7, 1000.0));
        x.push(Vector3::new(-1.0, 0.5, 0.8));
        let mut body = Body::new(vec![0, 2], Joint::Rigid, &p, &x);
        body.displace(&Vector3::zeros(), &Vector3::new(0.4, 0.1, -0.3));
        let n = 6 * p.len();
        let mut k = DMatrix::zeros(n, 6);
        for c in 0..6 {
            let mut col = vec![0.0; n];
            body.spread(Vector6::<f64>::ith(c, 1.0).as_slice(), &mut col);
            k.column_mut(c).copy_from_slice(&col);
        }
        let q = DMatrix::from_fn(n, 1, |i, _| ((i * 7 % 11) as f64 - 5.0) / 3.0);
        let mut gathered = [0.0; 6];
        body.gather(q.as_slice(), &mut gathered);
        assert_relative_eq!(DMatrix::from_column_slice(6, 1, &gathered), k.transpose() * &q, epsilon = 1e-13);
        let a = DMatrix::from_fn(n, n, |i, j| ((i * 13 + j * 5) % 17) as f64 / 17.0);
        let r = &a * a.transpose();
        let projected = body.project(|i, j| r[(i, j)]);
        let want = k.transpose() * &r * &k;
        assert_relative_eq!(projected, want, max_relative = 1e-12);
    }

    /// `K^T R K` of the exact pair resistance is the exact drag of a touching rigid doublet: falling end-on
    /// it has Stimson & Jeffery's (1926) 0.64514 of two Stokes drags (the series near contact is within
    /// 5e-5 of it: docs/methods.md), and `K` annihilates the pair's singular squeeze.
    #[test]
    fn a_touching_rigid_doublet_has_the_stimson_jeffery_drag() {
        use crate::hydro::lubrication::{exact_pair, ScalarCache};
        let (a, mu) = (1.0, 1.0);
        let p = vec![Particle::sphere(a, 1000.0); 2];
        let x = vec![Vector3::zeros(), Vector3::new(0.0, 0.0, 2.0 * a * (1.0 + 1e-9))];
        let body = Body::new(vec![0, 1], Joint::Rigid, &p, &x);
        let cache = ScalarCache::default();
        // rows (F_0, T_0, F_1, T_1) = the spheres' 12 rows in system order
        let pair = exact_pair(&cache, a, a, &(x[0] - x[1]), 1e-9, mu);
        let rb = body.project(|i, j| pair[(i, j)]);
        assert_relative_eq!(rb[(2, 2)] / (2.0 * 6.0 * PI * mu * a), 0.64514, epsilon = 1e-4);
        assert!(rb.symmetric_eigen().eigenvalues.min() > 0.0);
    }

    /// A free symmetric top (a dimer of equal spheres) stepped in angular momentum: its axis precesses
    /// about `L` at `|L| / J_perp` (Euler's torque-free solution), with a second-order error; stepping a
    /// frozen angular velocity instead turns the axis about the wrong line.
    #[test]
    fn a_free_symmetric_top_precesses_about_its_angular_momentum() {
        let (p, x) = dimer([1.0, 1.0], 2.0);
        let start = Body::new(vec![0, 1], Joint::Rigid, &p, &x);
        let axis0 = (x[1] - x[0]).normalize();
        let j = start.inertia();
        let w0 = Vector3::new(0.3, -1.0, 0.6);
        let l = j * w0;
        let j_perp = {
            let across = axis0.cross(&Vector3::x()).normalize();
            across.dot(&(j * across))
        };
        let time = 2.0;
        let want = UnitQuaternion::from_scaled_axis(l / j_perp * time) * axis0;
        let error = |steps: usize| {
            let mut body = start.clone();
            for _ in 0..steps {
                body.advance(&Vector3::zeros(), &l, time / steps as f64);
            }
            let mut y = vec![Vector3::zeros(); 2];
            body.place(&mut y);
            ((y[1] - y[0]).normalize() - want).norm()
        };
        let (e1, e2) = (error(200), error(400));
        assert!(e1 < 1e-3, "axis off by {e1:e}");
        assert_relative_eq!(e2 / e1, 0.25, epsilon = 0.02);
        let frozen = UnitQuaternion::from_scaled_axis(w0 * time) * axis0;
        assert!((frozen - want).norm() > 0.1, "the negative case differs");
    }

    /// `K'` of a distance joint as a matrix (6N x width), column by column through `spread`.
    fn k_matrix(body: &Body, spheres: usize) -> DMatrix<f64> {
        let mut k = DMatrix::zeros(6 * spheres, body.width());
        for c in 0..body.width() {
            let mut v = vec![0.0; body.width()];
            v[c] = 1.0;
            let mut col = vec![0.0; 6 * spheres];
            body.spread(&v, &mut col);
            k.column_mut(c).copy_from_slice(&col);
        }
        k
    }

    /// The constraint gradient `G` of every centre distance: one row `(r_i - r_j) . (u_i - u_j)` per pair.
    fn constraint_gradient(x: &[Vector3<f64>]) -> DMatrix<f64> {
        let pairs: Vec<(usize, usize)> = (0..x.len()).flat_map(|i| (i + 1..x.len()).map(move |j| (i, j))).collect();
        let mut g = DMatrix::zeros(pairs.len(), 6 * x.len());
        for (row, &(i, j)) in pairs.iter().enumerate() {
            for c in 0..3 {
                g[(row, 6 * i + c)] = x[i][c] - x[j][c];
                g[(row, 6 * j + c)] = x[j][c] - x[i][c];
            }
        }
        g
    }

    fn rank(m: &DMatrix<f64>) -> usize {
        let svd = m.clone().svd(false, false);
        let top = svd.singular_values.max();
        svd.singular_values.iter().filter(|&&s| s > 1e-10 * top).count()
    }

    /// A distance-jointed dimer of unequal spheres (collinear: its frame drops the rotation about its line)
    /// and an L-shaped trimer: `K'` has width `5 + 6` and `6 + 9`, full column rank, and spans exactly the
    /// velocities that keep every centre distance (the null space of `G`, of dimension `6n - rank G`); the
    /// mass of the frame is orbital, and `gather` is `K'^T`.
    #[test]
    fn a_distance_joint_moves_exactly_the_motions_that_keep_its_distances() {
        let (p, x) = dimer([1.0, 1.5], 2.5);
        let trimer_p =
            vec![Particle::sphere(1.0, 2750.0), Particle::sphere(1.0, 2750.0), Particle::sphere(1.2, 1500.0)];
        let trimer_x = vec![Vector3::new(0.1, 0.2, 0.3), Vector3::new(2.1, 0.2, 0.3), Vector3::new(0.1, 2.3, 0.3)];
        for (p, x, width) in [(&p, &x, 11), (&trimer_p, &trimer_x, 15)] {
            let members: Vec<usize> = (0..p.len()).collect();
            let body = Body::new(members, Joint::Distance, p, x);
            assert_eq!(body.width(), width);
            let k = k_matrix(&body, p.len());
            assert_eq!(rank(&k), width, "full column rank");
            let g = constraint_gradient(x);
            assert!((&g * &k).norm() < 1e-12 * g.norm() * k.norm(), "K' keeps the distances");
            assert_eq!(6 * p.len() - rank(&g), width, "and spans every motion that does");
            let q = DMatrix::from_fn(6 * p.len(), 1, |i, _| ((i * 7 % 11) as f64 - 5.0) / 3.0);
            let mut gathered = vec![0.0; width];
            body.gather(q.as_slice(), &mut gathered);
            assert_relative_eq!(DMatrix::from_column_slice(width, 1, &gathered), k.transpose() * &q, epsilon = 1e-12);
            let orbital: Matrix3<f64> = (0..p.len())
                .map(|i| {
                    let r = x[i] - body.centre;
                    (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * p[i].mass()
                })
                .sum();
            assert_relative_eq!(body.inertia(), orbital, epsilon = 1e-12 * orbital.norm());
        }
    }

    /// The body friction `K'^T R K'` gives the velocities of the saddle point `R u = q + G^T lambda`,
    /// `G u = 0` (the constrained Stokes problem with its constraint forces), for a random positive
    /// definite `R` of an L-trimer; and the velocity read back from the state is the generalised one.
    #[test]
    fn distance_joint_velocities_are_the_constrained_saddle_point() {
        let p = vec![Particle::sphere(1.0, 2750.0), Particle::sphere(1.5, 2750.0), Particle::sphere(1.2, 1500.0)];
        let x = vec![Vector3::new(0.1, 0.2, 0.3), Vector3::new(2.6, 0.2, 0.3), Vector3::new(0.1, 2.5, 0.9)];
        let body = Body::new(vec![0, 1, 2], Joint::Distance, &p, &x);
        let k = k_matrix(&body, 3);
        let a = DMatrix::from_fn(18, 18, |i, j| (((i * 13 + j * 5) % 17) as f64 / 17.0) - 0.4);
        let r = &a * a.transpose() + DMatrix::identity(18, 18);
        let q = DMatrix::from_fn(18, 1, |i, _| ((i * 7 % 11) as f64 - 5.0) / 3.0);
        let rb = body.project(|i, j| r[(i, j)]);
        let v = rb.cholesky().expect("positive definite").solve(&(k.transpose() * &q));
        let u = &k * &v;
        let g = constraint_gradient(&x);
        let mut saddle = DMatrix::zeros(21, 21);
        saddle.view_mut((0, 0), (18, 18)).copy_from(&r);
        saddle.view_mut((18, 0), (3, 18)).copy_from(&g);
        saddle.view_mut((0, 18), (18, 3)).copy_from(&-g.transpose());
        let mut rhs = DMatrix::zeros(21, 1);
        rhs.view_mut((0, 0), (18, 1)).copy_from(&q);
        let solution = saddle.lu().solve(&rhs).expect("the saddle point is regular");
        assert_relative_eq!(u, solution.rows(0, 18).into_owned(), epsilon = 1e-11 * u.norm());
        let mut state = State {
            positions: x.clone(),
            orientations: vec![UnitQuaternion::identity(); 3],
            velocity: u.as_slice().to_vec(),
            step: 0,
            time: 0.0,
        };
        let mut back = vec![0.0; body.width()];
        body.velocity_of(&state, &mut back);
        assert_relative_eq!(DMatrix::from_column_slice(body.width(), 1, &back), v, epsilon = 1e-12 * v.norm());
        state.velocity.fill(0.0);
        body.spread(&body.moving(&Vector3::new(1.0, 2.0, 3.0), &Vector3::new(0.5, -0.2, 0.1)), &mut state.velocity);
        let (uu, ww) = body.velocity(&state);
        assert_relative_eq!(uu, Vector3::new(1.0, 2.0, 3.0), epsilon = 1e-12);
        assert_relative_eq!(ww, Vector3::new(0.5, -0.2, 0.1), epsilon = 1e-12);
    }
}
