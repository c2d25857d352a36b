//! Rigid bodies of spheres (docs/physics.md §9): a body owns member spheres at fixed offsets in its frame,
//! and moves with six degrees of freedom: the velocity of its centre of mass and its angular velocity.
//!
//! The body frame is the frame of the principal axes of inertia, and the angular degrees of freedom are
//! the components `w = Q^T W_b` of the angular velocity on those axes. The mass of a body is then the
//! constant diagonal `(m, m, m, J_1, J_2, J_3)`, so every scheme's algebra (products, solves and square
//! roots of `M_m`) is that of free spheres. Members move as `U_i = U_b + W_b x r_i`, `W_i = W_b` with
//! `r_i = Q s_i` (`u = K V`, member block `K_i = [[I, -[r_i]x Q], [0, Q]]`); forces gather as
//! `F_b = sum F_i`, `t = Q^T sum (T_i + r_i x F_i)` (`K^T q`), and a friction `R` of the spheres becomes
//! the body's `K^T R K`. Positions are placed from the body frame, so a body's shape never drifts; the
//! rotation is stepped in angular momentum, which a free body keeps exactly while it precesses.

use crate::hydro::rpy::cross_matrix;
use crate::system::Particle;
use nalgebra::{Matrix3, Matrix6, UnitQuaternion, Vector3, Vector6};

/// A rigid body of spheres.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidBody {
    /// The member spheres (indices into the system's spheres).
    pub members: Vec<usize>,
    /// Members' centres relative to the centre of mass, in the body frame (`s_i`).
    offsets: Vec<Vector3<f64>>,
    mass: f64,
    /// Principal moments of inertia about the centre of mass, the members' own `2/5 m a^2` included.
    moments: Vector3<f64>,
    /// Centre of mass `X_b`, m.
    pub centre: Vector3<f64>,
    /// Rotation from the body frame to the lab frame.
    pub orientation: UnitQuaternion<f64>,
}

/// The defining data of a [`RigidBody`], for checkpoints: members, body-frame offsets, mass, principal
/// moments, centre of mass and orientation.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyParts {
    pub members: Vec<usize>,
    pub offsets: Vec<Vector3<f64>>,
    pub mass: f64,
    pub moments: Vector3<f64>,
    pub centre: Vector3<f64>,
    pub orientation: UnitQuaternion<f64>,
}

impl RigidBody {
    /// The body of `members` as they are now (`positions` of every sphere), its frame on its principal
    /// axes.
    pub fn new(members: Vec<usize>, particles: &[Particle], positions: &[Vector3<f64>]) -> Self {
        assert!(!members.is_empty(), "a body has members");
        let mass: f64 = members.iter().map(|&i| particles[i].mass()).sum();
        let centre = members.iter().map(|&i| positions[i] * particles[i].mass()).sum::<Vector3<f64>>() / mass;
        let arms: Vec<Vector3<f64>> = members.iter().map(|&i| positions[i] - centre).collect();
        // parallel axes: J = sum [J_i I + m_i (|r|^2 I - r r^T)]
        let inertia: Matrix3<f64> = members
            .iter()
            .zip(&arms)
            .map(|(&i, r)| {
                let p = &particles[i];
                Matrix3::identity() * (p.inertia() + p.mass() * r.norm_squared()) - r * r.transpose() * p.mass()
            })
            .sum();
        let eigen = inertia.symmetric_eigen();
        let mut axes = eigen.eigenvectors;
        if axes.determinant() < 0.0 {
            axes.set_column(2, &-axes.column(2));
        }
        let orientation = UnitQuaternion::from_matrix(&axes);
        let offsets = arms.iter().map(|r| orientation.inverse() * r).collect();
        RigidBody { members, offsets, mass, moments: eigen.eigenvalues, centre, orientation }
    }

    /// A body from its parts, as [`parts`](Self::parts) gives them (a checkpoint's).
    pub fn from_parts(parts: BodyParts) -> Self {
        let BodyParts { members, offsets, mass, moments, centre, orientation } = parts;
        RigidBody { members, offsets, mass, moments, centre, orientation }
    }

    /// Everything that defines the body, exactly.
    pub fn parts(&self) -> BodyParts {
        BodyParts {
            members: self.members.clone(),
            offsets: self.offsets.clone(),
            mass: self.mass,
            moments: self.moments,
            centre: self.centre,
            orientation: self.orientation,
        }
    }

    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// The principal moments of inertia `J_1, J_2, J_3`, kg m^2: the body's angular masses.
    pub fn moments(&self) -> Vector3<f64> {
        self.moments
    }

    /// The inertia tensor about the centre of mass in the lab frame, `Q diag(J) Q^T`.
    pub fn inertia(&self) -> Matrix3<f64> {
        let q = self.orientation.to_rotation_matrix();
        q.matrix() * Matrix3::from_diagonal(&self.moments) * q.matrix().transpose()
    }

    /// The rotation matrix `Q` of the body frame (its columns the principal axes in the lab).
    fn axes(&self) -> Matrix3<f64> {
        *self.orientation.to_rotation_matrix().matrix()
    }

    /// The lever arm `r_k = Q s_k` of member `k` (the `k`-th of [`members`](Self::members)).
    pub fn arm(&self, k: usize) -> Vector3<f64> {
        self.axes() * self.offsets[k]
    }

    /// The body's lab-frame velocity `(U_b, W_b)` from its members' in `state` (its first member's:
    /// `W_b = W_i`, `U_b = U_i - W_b x r_i`).
    pub fn velocity(&self, state: &crate::system::State) -> (Vector3<f64>, Vector3<f64>) {
        let i = self.members[0];
        let w = state.angular(i);
        (state.translational(i) - w.cross(&self.arm(0)), w)
    }

    /// Places the members (`positions` of every sphere) at `X_b + Q s_i`.
    pub fn place(&self, positions: &mut [Vector3<f64>]) {
        for (k, &i) in self.members.iter().enumerate() {
            positions[i] = self.centre + self.arm(k);
        }
    }

    /// `(F_b, Q^T T_b) = K^T q` from the generalised forces of every sphere (6N, `(F_i, T_i)` per sphere).
    pub fn gather(&self, sphere: &[f64]) -> Vector6<f64> {
        let q = self.axes();
        let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
        for (&i, s) in self.members.iter().zip(&self.offsets) {
            let f = Vector3::from_column_slice(&sphere[6 * i..6 * i + 3]);
            let t = Vector3::from_column_slice(&sphere[6 * i + 3..6 * i + 6]);
            force += f;
            torque += t + (q * s).cross(&f);
        }
        let t = q.transpose() * torque;
        Vector6::new(force.x, force.y, force.z, t.x, t.y, t.z)
    }

    /// `u = K V`: the members' velocities (their rows of the 6N `sphere`) for body velocity
    /// `V = (U_b, Q^T W_b)`.
    pub fn spread(&self, v: &Vector6<f64>, sphere: &mut [f64]) {
        let q = self.axes();
        let u = v.fixed_rows::<3>(0).into_owned();
        let w = q * v.fixed_rows::<3>(3);
        for (&i, s) in self.members.iter().zip(&self.offsets) {
            sphere[6 * i..6 * i + 3].copy_from_slice((u + w.cross(&(q * s))).as_slice());
            sphere[6 * i + 3..6 * i + 6].copy_from_slice(w.as_slice());
        }
    }

    /// `K^T R K` of the members' rows and columns of a 6N x 6N matrix `r(row, column)` of the spheres.
    pub fn project(&self, r: impl Fn(usize, usize) -> f64) -> Matrix6<f64> {
        let blocks: Vec<Matrix6<f64>> = (0..self.members.len()).map(|k| self.kinematic_block(k)).collect();
        let mut out = Matrix6::zeros();
        for (k, &i) in self.members.iter().enumerate() {
            for (l, &j) in self.members.iter().enumerate() {
                let rij = Matrix6::from_fn(|a, b| r(6 * i + a, 6 * j + b));
                out += blocks[k].transpose() * rij * blocks[l];
            }
        }
        out
    }

    /// The member block `K_k = [[I, -[r_k]x Q], [0, Q]]`.
    pub fn kinematic_block(&self, k: usize) -> Matrix6<f64> {
        let q = self.axes();
        let mut b = Matrix6::identity();
        b.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-cross_matrix(&(q * self.offsets[k])) * q));
        b.fixed_view_mut::<3, 3>(3, 3).copy_from(&q);
        b
    }

    /// The body-frame angular velocity `w = Q^T W` of a lab-frame `W`, and back.
    pub fn to_body(&self, w: &Vector3<f64>) -> Vector3<f64> {
        self.axes().transpose() * w
    }
    pub fn to_lab(&self, w: &Vector3<f64>) -> Vector3<f64> {
        self.axes() * w
    }

    /// Rotates the body by the lab-frame rotation vector `theta` and moves it by `d`.
    pub fn displace(&mut self, d: &Vector3<f64>, theta: &Vector3<f64>) {
        self.centre += d;
        self.orientation = UnitQuaternion::from_scaled_axis(*theta) * self.orientation;
        self.orientation.renormalize();
    }

    /// The angular velocity `W = J^-1 L` of angular momentum `l` (about the centre of mass, lab frame).
    pub fn angular_velocity(&self, l: &Vector3<f64>) -> Vector3<f64> {
        self.to_lab(&self.to_body(l).component_div(&self.moments))
    }

    /// Moves the body over `dt` at centre velocity `u` with angular momentum `l` held, and returns the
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
    use nalgebra::DMatrix;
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
        let body = RigidBody::new(vec![0, 1], &p, &x);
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
        let mut body = RigidBody::new(vec![0, 2], &p, &x);
        body.displace(&Vector3::zeros(), &Vector3::new(0.4, 0.1, -0.3));
        let n = 6 * p.len();
        let mut k = DMatrix::zeros(n, 6);
        for c in 0..6 {
            let mut col = vec![0.0; n];
            body.spread(&Vector6::ith(c, 1.0), &mut col);
            k.column_mut(c).copy_from_slice(&col);
        }
        let q = DMatrix::from_fn(n, 1, |i, _| ((i * 7 % 11) as f64 - 5.0) / 3.0);
        let gathered = body.gather(q.as_slice());
        assert_relative_eq!(DMatrix::from_column_slice(6, 1, gathered.as_slice()), k.transpose() * &q, epsilon = 1e-13);
        let a = DMatrix::from_fn(n, n, |i, j| ((i * 13 + j * 5) % 17) as f64 / 17.0);
        let r = &a * a.transpose();
        let projected = body.project(|i, j| r[(i, j)]);
        let want = k.transpose() * &r * &k;
        assert_relative_eq!(DMatrix::from_column_slice(6, 6, projected.as_slice()), want, max_relative = 1e-12);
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
        let body = RigidBody::new(vec![0, 1], &p, &x);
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
        let start = RigidBody::new(vec![0, 1], &p, &x);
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
}
