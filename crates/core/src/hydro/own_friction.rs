//! A rigid body's own friction, computed once with a converged model (docs/physics.md §9).
//!
//! Pair corrections inside a rigid body over-count (`rpy+lubrication`: +4 % for a touching chain of 3,
//! +20 % for 10 along its axis) and the stresslet level is within 0.4-2.4 %. But a rigid body's own 6 x 6
//! friction is constant in its frame. So it is computed once, for the body alone, with `multiblob` (each
//! sphere a shell of 162 RPY blobs, or 42 for bodies of 25-95 spheres), and so is the scene model's friction
//! of the body alone. Their difference `R_converged - R_model` is stored in the body frame and added to the
//! body's block of `K^T R K` at every step, turned with the body ([`crate::body::Body::own_friction`]). An
//! isolated body then has the converged friction exactly. Bodies still couple to each other and to free
//! spheres through the model's far field and its inter-body near field.

use super::multiblob::Shell;
use super::{Hydrodynamics, Model};
use crate::body::{Body, BodyParts, Joint};
use crate::kinematics::Kinematics;
use crate::system::{Fluid, System};
use nalgebra::Matrix6;

/// The converged model for a body of `members` spheres: the finest shell whose dense mobility stays near
/// 1 GB, or `None` beyond 95 members.
pub fn converged_shell(members: usize) -> Option<Shell> {
    [Shell::B162, Shell::B42].into_iter().find(|s| 3 * s.blobs() * members <= 12_000)
}

/// The 6 x 6 friction, in its degrees of freedom at its pose, of `body` of `system` alone with `model`.
fn alone(
    system: &System,
    body: &Body,
    model: Model,
    lub: super::lubrication::LubricationParams,
) -> Result<Matrix6<f64>, String> {
    let particles: Vec<_> = body.members.iter().map(|&i| system.particles[i].clone()).collect();
    let positions = body.members.iter().map(|&i| system.state.positions[i]).collect();
    let fluid = Fluid { temperature: 0.0, ..system.fluid.clone() };
    let mut alone = System::at_rest(fluid, particles, positions);
    let parts = BodyParts { members: (0..body.members.len()).collect(), own_friction: None, ..body.parts() };
    alone.kinematics =
        std::sync::Arc::new(Kinematics::with_bodies(&vec![false; body.members.len()], vec![Body::from_parts(parts)]));
    let mut hydro = Hydrodynamics::new(model, &alone, false, lub);
    hydro.update(&alone).map_err(|e| format!("the body alone with `{}`: {e}", model.name()))?;
    Ok(match hydro.dense_resistance() {
        Some(r) => Matrix6::from_fn(|p, q| if p >= q { r[(p, q)] } else { r[(q, p)] }),
        None => Matrix6::zeros(),
    })
}

/// Sets the own friction of `body` (a rigid body of `system`): `R_multiblob - R_model` of the body alone.
/// Returns the shell used.
pub fn set_converged(
    system: &System,
    body: &mut Body,
    model: Model,
    lub: super::lubrication::LubricationParams,
) -> Result<Shell, String> {
    if body.joint() != Joint::Rigid {
        return Err("only a rigid body has a constant friction of its own".into());
    }
    let shell = converged_shell(body.members.len()).ok_or_else(|| {
        format!(
            "{} members: the converged friction is built for bodies of up to 95 spheres (multiblob, 42 blobs \
             each, 1 GB); use friction = \"model\"",
            body.members.len()
        )
    })?;
    set_own(system, body, Model::Multiblob(shell), model, lub)?;
    Ok(shell)
}

/// Sets the own friction of `body` to `R_reference - R_model` of the body alone.
fn set_own(
    system: &System,
    body: &mut Body,
    reference: Model,
    model: Model,
    lub: super::lubrication::LubricationParams,
) -> Result<(), String> {
    let delta = alone(system, body, reference, lub)? - alone(system, body, model, lub)?;
    body.set_own_friction(&delta);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::Particle;
    use nalgebra::{UnitQuaternion, Vector3};

    /// The own friction turns with the body: computed at one pose and turned by a rotation, it is the one
    /// computed afresh at the turned pose (to round-off, with a rotation-invariant reference: `stokesian`;
    /// multiblob's shells are fixed in the lab, so its friction of a turned body differs by the shells'
    /// orientation error, below 1e-4 for a touching trimer at 162 blobs). For the body alone the corrected
    /// friction is the reference's.
    #[test]
    fn the_own_friction_turns_with_the_body() {
        let fluid = Fluid { viscosity: 1e-3, density: 1000.0, temperature: 0.0 };
        let x = vec![Vector3::zeros(), Vector3::new(2.0, 0.0, 0.0), Vector3::new(0.0, 2.1, 0.3)];
        let mut system = System::at_rest(fluid, vec![Particle::sphere(1.0, 2000.0); 3], x);
        let body = Body::new(vec![0, 1, 2], Joint::Rigid, &system.particles, &system.state.positions);
        let lub = Default::default();
        let mut first = body.clone();
        set_own(&system, &mut first, Model::Stokesian, Model::Rpy, lub).expect("own friction");
        let mut blobs = body.clone();
        set_converged(&system, &mut blobs, Model::Rpy, lub).expect("converged");
        let turn = Vector3::new(0.4, -0.9, 0.3);
        let (mut turned, mut turned_blobs) = (first.clone(), blobs.clone());
        turned.displace(&Vector3::new(1.0, 2.0, 3.0), &turn);
        turned_blobs.displace(&Vector3::new(1.0, 2.0, 3.0), &turn);
        turned.place(&mut system.state.positions);
        let (mut fresh, mut fresh_blobs) = (turned.clone(), turned_blobs.clone());
        set_own(&system, &mut fresh, Model::Stokesian, Model::Rpy, lub).expect("own friction");
        set_converged(&system, &mut fresh_blobs, Model::Rpy, lub).expect("converged");
        let relative = |a: &Body, b: &Body| {
            let (a, b) = (a.own_friction().expect("set"), b.own_friction().expect("set"));
            (a - b).norm() / b.norm()
        };
        assert!(relative(&turned, &fresh) < 1e-12, "{:e}", relative(&turned, &fresh));
        assert!(relative(&turned_blobs, &fresh_blobs) < 1e-4, "{:e}", relative(&turned_blobs, &fresh_blobs));
        assert!((UnitQuaternion::from_scaled_axis(turn) * Vector3::x() - Vector3::x()).norm() > 0.1, "a real turn");
        // K^T R_rpy K + delta = K^T R_stokesian K for the body alone
        system.kinematics = std::sync::Arc::new(Kinematics::with_bodies(&[false; 3], vec![turned.clone()]));
        let mut hydro = Hydrodynamics::new(Model::Rpy, &system, false, lub);
        hydro.update(&system).expect("spd");
        let r = hydro.dense_resistance().expect("dense");
        let corrected = Matrix6::from_fn(|p, q| if p >= q { r[(p, q)] } else { r[(q, p)] });
        let reference = alone(&system, &turned, Model::Stokesian, lub).expect("stokesian");
        assert!((corrected - reference).norm() < 1e-12 * reference.norm());
    }
}
