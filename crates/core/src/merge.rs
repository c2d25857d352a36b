//! Sticky merges (docs/physics.md §9, seed eqs. 100-109): free spheres and rigid bodies that touch through
//! sticky materials become one rigid body, perfectly inelastically.
//!
//! The merged body keeps the members' total linear momentum `P = sum m_i u_i` and their total angular
//! momentum about the new centre of mass, `L = sum [m_i (x_i - X) x u_i + J_i w_i]` (each member's orbital
//! part and its spin: for merging bodies, `L_a + L_b` about the joint centre), with the full inertia
//! tensor: `U = P / m`, `W = J^-1 L`. The kinetic energy lost is reported.

use crate::body::{Body, Joint};
use crate::kinematics::Kinematics;
use crate::system::{Particle, State, System};
use nalgebra::Vector3;
use std::sync::Arc;

/// One merge: the spheres whose contact made it, and what it made.
#[derive(Clone, Debug, PartialEq)]
pub struct Merge {
    pub step: u64,
    pub time: f64,
    /// The touching pair (the first one found, when several join in one step).
    pub spheres: (usize, usize),
    /// The bodies of that pair before the merge, as `bodies.csv` numbered them (`None`: a free sphere).
    pub bodies: (Option<usize>, Option<usize>),
    /// The merged body's index after the merge (in `bodies.csv` from this step on).
    pub new_body: usize,
    /// Members of the new body.
    pub members: usize,
    /// Kinetic energy lost, J.
    pub energy_lost: f64,
}

/// Merges the bodies and free spheres that the touching `pairs` join, and returns what was merged;
/// `system.kinematics` is replaced when anything was. Fixed spheres never merge.
pub fn merge_touching(system: &mut System, pairs: &[(usize, usize)]) -> Vec<Merge> {
    let n = system.len();
    let kin = system.kinematics.clone();
    // union-find over the spheres: bodies first, then the touching pairs
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    fn join(parent: &mut [usize], i: usize, j: usize) {
        let (a, b) = (root(parent, i), root(parent, j));
        if a != b {
            parent[a.max(b)] = a.min(b);
        }
    }
    for (_, body) in kin.bodies() {
        for &m in &body.members[1..] {
            join(&mut parent, body.members[0], m);
        }
    }
    let mut first_pair = std::collections::BTreeMap::new();
    for &(i, j) in pairs {
        join(&mut parent, i, j);
    }
    for &(i, j) in pairs {
        first_pair.entry(root(&mut parent, i)).or_insert((i, j));
    }
    if first_pair.is_empty() {
        return Vec::new();
    }
    let (s, particles) = (&system.state, &system.particles);
    // bodies no pair touched keep their pose; every joined group is a new body
    let mut bodies: Vec<Body> = kin
        .bodies()
        .filter(|(_, b)| !first_pair.contains_key(&root(&mut parent, b.members[0])))
        .map(|(_, b)| b.clone())
        .collect();
    let mut merges = Vec::new();
    let mut velocity = system.state.velocity.clone();
    for (&r, &spheres) in &first_pair {
        let members: Vec<usize> = (0..n).filter(|&i| root(&mut parent, i) == r).collect();
        let body = Body::new(members.clone(), Joint::Rigid, particles, &s.positions);
        let (mut p, mut l) = (Vector3::zeros(), Vector3::zeros());
        for &i in &members {
            let (m, u) = (particles[i].mass(), s.translational(i));
            p += u * m;
            l += (s.positions[i] - body.centre).cross(&u) * m + s.angular(i) * particles[i].inertia();
        }
        body.spread(&body.moving(&(p / body.mass()), &body.angular_velocity(&l)), &mut velocity);
        let before = kinetic(s, particles, &members);
        let was = (kin.body_of(spheres.0), kin.body_of(spheres.1));
        merges.push((members, spheres, was, bodies.len(), before));
        bodies.push(body);
    }
    system.state.velocity = velocity;
    let fixed: Vec<bool> = (0..n).map(|i| kin.is_fixed(i)).collect();
    system.kinematics = Arc::new(Kinematics::with_bodies(&fixed, bodies));
    let (step, time) = (system.state.step, system.state.time);
    merges
        .into_iter()
        .map(|(members, spheres, bodies, new_body, before)| {
            let energy_lost = before - kinetic(&system.state, &system.particles, &members);
            Merge { step, time, spheres, bodies, new_body, members: members.len(), energy_lost }
        })
        .collect()
}

/// Kinetic energy of the spheres `members`, J.
fn kinetic(s: &State, particles: &[Particle], members: &[usize]) -> f64 {
    members
        .iter()
        .map(|&i| {
            let p = &particles[i];
            0.5 * p.mass() * s.translational(i).norm_squared() + 0.5 * p.inertia() * s.angular(i).norm_squared()
        })
        .sum()
}
