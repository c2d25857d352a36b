//! A rigid sphere above a no-slip wall resolved as a shell of blobs (docs/physics.md §10.2): the rigid
//! multiblob method of `hydro::multiblob` with each pair of blobs coupled through free-space RPY plus Blake's
//! image ([`super::blake`]), as in Usabiaga et al.'s RigidMultiblobsWall. It solves what the bispherical
//! solutions of [`super::sphere_plane`] do not cover: the sphere held in a shear flow along the wall (Goldman,
//! Cox & Brenner 1967b) and in the stagnation flow towards it (Goren & O'Neill 1971), from which
//! [`super::shear`] is tabulated.
//!
//! Properties: the prescribed blob velocities give the blob forces through one Cholesky factorisation of the
//! `3 n_b` blob mobility (positive definite for every height: blobs closer to the wall than their radius are
//! seen touching it). The shell is rescaled so that the isolated sphere's drag is exactly `6 pi mu a`. Errors
//! fall like the blob spacing (halved per subdivision): measured in `tests`. A 2562-blob shell costs a
//! `7686^2` factorisation (about 5 s here) and 0.5 GB: a tool for tables and tests, not for steps.

use super::blake::translation;
use crate::dense;
use crate::hydro::multiblob::{geodesic, tiling_radius};
use crate::hydro::rpy::translational_scalars;
use faer::Mat;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// A unit sphere (radius 1, viscosity 1) as a shell of `10 4^k + 2` blobs.
pub struct WallShell {
    directions: Vec<Vector3<f64>>,
    /// Radius of the shell of blob centres.
    radius: f64,
    /// Blob radius.
    blob: f64,
}

/// Loads on a sphere held at height `h` above the wall `z = 0`, each over its value far from the wall.
#[derive(Clone, Copy, Debug)]
pub struct Held {
    /// In the shear `u = gamma z e_x`: `F_x / (6 pi mu a h gamma)` (Goldman, Cox & Brenner's `F*`).
    pub shear_force: f64,
    /// In the shear: `T_y / (4 pi mu a^3 gamma)` (their `T*`).
    pub shear_torque: f64,
    /// On the axis of the stagnation flow `u = alpha (x z, y z, -z^2)` towards the wall: `F_z` over
    /// `6 pi mu a` times the flow at the centre, `-alpha h^2` (Goren & O'Neill 1971); far from the wall it is
    /// 1 plus Faxen's `a^2 / (3 h^2)`.
    pub stagnation_force: f64,
}

/// The blob mobility of a shell at one height, factorised.
pub struct Factored {
    l: Mat<f64>,
    blobs: Vec<Vector3<f64>>,
    centre: Vector3<f64>,
}

impl WallShell {
    /// The icosahedron subdivided `k` times, blobs tiling the shell, rescaled to unit hydrodynamic radius.
    pub fn new(k: usize) -> Self {
        let directions = geodesic(k);
        let blob = tiling_radius(&directions);
        let mut s = WallShell { directions, radius: 1.0, blob };
        // the drag scales with the shell's size
        let drag = -s.factor(None).load(|_| Vector3::x()).0.x / (6.0 * PI);
        s.radius /= drag;
        s.blob /= drag;
        s
    }

    pub fn blobs(&self) -> usize {
        self.directions.len()
    }

    /// Blob radius per sphere radius.
    pub fn blob_radius(&self) -> f64 {
        self.blob
    }

    /// The blob mobility with the sphere's centre at height `h` above the wall `z = 0` (`None`: no wall).
    pub fn factor(&self, h: Option<f64>) -> Factored {
        let centre = Vector3::new(0.0, 0.0, h.unwrap_or(0.0));
        let blobs: Vec<Vector3<f64>> = self.directions.iter().map(|d| centre + d * self.radius).collect();
        let (n, b) = (blobs.len(), self.blob);
        // the image terms see a blob closer to the wall than its radius as touching it
        let seen = |p: &Vector3<f64>| Vector3::new(p.x, p.y, p.z.max(b));
        let mut m = Mat::<f64>::zeros(3 * n, 3 * n);
        for i in 0..n {
            for j in 0..=i {
                let r = blobs[i] - blobs[j];
                let (f, g) = translational_scalars(b, b, r.norm(), 1.0);
                let e = if i == j { Vector3::zeros() } else { r.normalize() };
                let mut block = Matrix3::identity() * f + e * e.transpose() * g;
                if h.is_some() {
                    block += translation(b, b, &seen(&blobs[i]), &seen(&blobs[j])) / (8.0 * PI);
                }
                // the lower triangle is all the factorisation reads
                for p in 0..3 {
                    for q in 0..3 {
                        if 3 * i + p >= 3 * j + q {
                            m[(3 * i + p, 3 * j + q)] = block[(p, q)];
                        }
                    }
                }
            }
        }
        let mut buf = dense::scratch(3 * n);
        dense::cholesky(m.as_mut(), &mut buf).expect("the RPY-Blake blob mobility is positive definite");
        Factored { l: m, blobs, centre }
    }

    /// The sphere held at height `h` in the two flows along a no-slip wall that are linear in the gap near it
    /// (`Held`, in Goldman, Cox & Brenner's and Goren & O'Neill's normalisations); one factorisation for both.
    pub fn held(&self, h: f64) -> Held {
        let m = self.factor(Some(h));
        // held: the blobs are at rest, so the disturbance cancels the ambient flow on them
        let (f, t) = m.load(|p| Vector3::new(-p.z, 0.0, 0.0));
        let (g, _) = m.load(|p| Vector3::new(-p.x * p.z, -p.y * p.z, p.z * p.z));
        Held {
            shear_force: f.x / (6.0 * PI * h),
            shear_torque: t.y / (4.0 * PI),
            stagnation_force: g.z / (6.0 * PI * -h * h),
        }
    }

    /// The isolated shell's rotational drag over the exact `8 pi mu a^3` (below 1: the shell's error).
    pub fn bulk_rotation(&self) -> f64 {
        -self.factor(None).load(|p| Vector3::z().cross(p)).1.z / (8.0 * PI)
    }
}

impl Factored {
    /// Force and torque (about the centre) the fluid exerts on the sphere when its blobs move at `v(x)`
    /// relative to the ambient flow: the blob forces on the fluid are `lambda = M^-1 v`, the sphere feels
    /// `-sum lambda`.
    pub fn load(&self, v: impl Fn(&Vector3<f64>) -> Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let mut rhs: Vec<f64> = self.blobs.iter().flat_map(|p| v(p).data.0[0]).collect();
        let mut buf = dense::scratch(rhs.len());
        dense::cholesky_solve(self.l.as_ref(), &mut rhs, &mut buf);
        let (mut f, mut t) = (Vector3::zeros(), Vector3::zeros());
        for (p, l) in self.blobs.iter().zip(rhs.chunks(3)) {
            let on_sphere = -Vector3::new(l[0], l[1], l[2]);
            f += on_sphere;
            t += (p - self.centre).cross(&on_sphere);
        }
        (f, t)
    }
}

#[cfg(test)]
mod tests;
