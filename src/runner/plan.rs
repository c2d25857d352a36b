//! What a scene needs before it runs: the plan printed by `dhd check` and `dhd run` ("model no more than a
//! scene needs") and the memory its dense matrices take.

use crate::hydro::stokes;
use crate::hydro::{Hydrodynamics, Model};
use crate::planner::needs::{block_sizes, brownian_stress, drift_needed, largest_close_cluster, matrix_bytes, sticky};
use crate::scene::Scene;

/// What the scene needs and what is skipped (printed before a run: "model no more than a scene needs").
pub fn plan(scene: &Scene) -> Vec<String> {
    let n = scene.particles.len();
    let mut p = vec![format!(
        "{n} particles, hydrodynamics `{}`, scheme `{}`, dt = {:e} s, {} steps",
        scene.hydrodynamics.model, scene.integrator.scheme, scene.integrator.dt, scene.integrator.steps
    )];
    if let Some(plan) = &scene.plan {
        p.extend(plan.table());
    }
    if !scene.bodies.is_empty() {
        let system = scene.system();
        let mut line = format!(
            "{} bod{} ({} degrees of freedom in all; members do not contact each other; bodies.csv):",
            scene.bodies.len(),
            if scene.bodies.len() == 1 { "y" } else { "ies" },
            system.kinematics.dofs()
        );
        let framed = scene.bodies.iter().filter(|(_, b)| b.joint_solver != "seed");
        for ((name, _), (_, body)) in framed.zip(system.kinematics.bodies()).take(5) {
            let j = body.moments();
            let (joint, frame) = match body.joint() {
                crate::body::Joint::Rigid => ("rigid", "principal moments"),
                crate::body::Joint::Distance => ("distance joint, members spin freely", "frame's orbital moments"),
            };
            line.push_str(&format!(
                " {name} ({joint}): {} spheres, mass {:.3e} kg, {frame} ({:.3e}, {:.3e}, {:.3e}) kg m^2;",
                body.members.len(),
                body.mass(),
                j.x,
                j.y,
                j.z
            ));
        }
        if scene.bodies.len() > 5 {
            line.push_str(" ...");
        }
        p.push(line);
        let converged: Vec<&str> =
            scene.bodies.iter().filter(|(_, b)| b.friction == "converged").map(|(n, _)| n.as_str()).collect();
        if !converged.is_empty() {
            p.push(format!(
                "friction = \"converged\" ({}): each body's own friction computed once, alone, with multiblob (162 \
                 blobs per sphere, 42 from 25 members) and turned with it; the model couples it to the rest \
                 (docs/physics.md §9)",
                converged.join(", ")
            ));
        }
        let seed: Vec<&str> =
            scene.bodies.iter().filter(|(_, b)| b.joint_solver == "seed").map(|(n, _)| n.as_str()).collect();
        if !seed.is_empty() {
            p.push(format!(
                "joint_solver = \"seed\" ({}): members are free spheres whose distances the seed's HydroRattle \
                 restores after every sub-step, its impulses weighted by mass alone: right for dt << tau, wrong \
                 beyond (dhd chart, joints.png); not in bodies.csv",
                seed.join(", ")
            ));
        }
    }
    if sticky(scene) {
        p.push(
            "sticky materials: free spheres and bodies that touch merge into one rigid body, momentum kept \
             (events.csv, bodies.csv, clusters.csv; docs/physics.md §9)"
                .into(),
        );
    }
    if let Some((_, radius, cell, _)) = scene.flow.as_ref().and_then(crate::scene::FlowSpec::collector) {
        let form = if cell.is_finite() {
            format!("Happel's sphere-in-cell flow (cell radius {cell:.4e} m)")
        } else {
            "Stokes flow past a fixed sphere".to_string()
        };
        let model = scene.model();
        let seen = match model {
            Model::RpyLubrication => {
                "the particles feel it as a fixed sphere, exactly (two-sphere functions up to \
                 a size ratio of 10, a curved wall beyond; docs/physics.md §10.5)"
            }
            Model::Rpy => "the particles feel it as a fixed sphere at the RPY pair's level (docs/physics.md §10.5)",
            _ => {
                "this model does not see it: the particles feel its flow but not its friction (use rpy or \
                 rpy+lubrication)"
            }
        };
        let touch = if scene.flow.as_ref().and_then(crate::scene::FlowSpec::collector_material).is_some() {
            "particles with a material touch it (collector_material)"
        } else {
            "no collector_material: particles pass into it"
        };
        p.push(format!(
            "flow: {form} around a collector of radius {radius:.4e} m (docs/physics.md §10); {seen}; {touch}. One \
             that leaves the cell or reaches the collector is reported (a note, and collector_events in run.json)"
        ));
    }
    let model = scene.model();
    if model.near_field() {
        p.push(format!(
            "near field: exact two-sphere corrections for gaps 2h/(a_i + a_j) < {} (roughness {})",
            scene.hydrodynamics.lubrication_cutoff, scene.hydrodynamics.roughness
        ));
    }
    if model == Model::Lubrication {
        p.push("lubrication: pairwise-additive resistance, no many-body far field (an approximation)".into());
    }
    if matches!(model, Model::RpyLubrication | Model::Lubrication) {
        let largest = largest_close_cluster(scene);
        if largest >= 3 {
            p.push(format!(
                "warning: {largest} spheres in one close cluster (gaps below a tenth of the radii): `{}` adds pair \
                 corrections that over-count inside clusters (touching chains of 3/5/10 are 5/11/19 % too resistant, \
                 a fractal aggregate of 150 settles at half its speed; docs/physics.md §2.3); hydrodynamics.model = \
                 \"stokesian\" is within 2 % at about 3 times the cost",
                scene.hydrodynamics.model
            ));
        }
    }
    let mb = matrix_bytes(scene) as f64 / 1e6;
    let sizes = block_sizes(scene);
    // with blocks, the largest group's matrices
    let dim = 6 * sizes.iter().copied().max().unwrap_or(n);
    match model {
        Model::None => p.push("no fluid: dry granular matter, no drag".into()),
        Model::FreeDraining if !scene.bodies.is_empty() || sticky(scene) => p.push(format!(
            "free-draining: Stokes drag per sphere; the bodies' friction K^T R K makes it dense ({mb:.1} MB of matrices)"
        )),
        Model::FreeDraining => p.push("free-draining: diagonal resistance, no dense linear algebra".into()),
        Model::Lubrication => {
            p.push(format!("dense {0} x {0} resistance, no mobility inversion ({mb:.1} MB of matrices)", 6 * n))
        }
        Model::Rpy if scene.hydrodynamics.solver == crate::scene::solver::Solver::Iterative => p.push(format!(
            "rpy: matrix-free, no {0} x {0} matrix ({1}): mobility products by direct summation, Lanczos for the \
             noise (to {3:e}), conjugate gradients for the solves (to {2:e}; at most {mb:.0} MB of Krylov vectors)",
            6 * n,
            scene.hydrodynamics.solver_reason,
            scene.hydrodynamics.tolerance,
            scene.hydrodynamics.noise_tolerance
        )),
        Model::Rpy => p.push(format!(
            "rpy: dense {0} x {0} mobility, Cholesky of M each step, no inverse and no factor of R ({mb:.1} MB of matrices; {1})",
            dim, scene.hydrodynamics.solver_reason
        )),
        Model::RpyLubrication if scene.hydrodynamics.solver == crate::scene::solver::Solver::Iterative => {
            p.push(format!(
                "rpy+lubrication: matrix-free, no {0} x {0} matrix ({1}): the pair corrections as a sparse near field \
                 (1.2 kB per pair within the cutoff), solves by conjugate gradients preconditioned with the far field \
                 (to {2:e}; iterations grow with the close pairs, run.json counts them), Lanczos and the pairs' own \
                 factors for the noise (to {3:e}; at most {mb:.0} MB of Krylov vectors)",
                6 * n,
                scene.hydrodynamics.solver_reason,
                scene.hydrodynamics.tolerance,
                scene.hydrodynamics.noise_tolerance
            ))
        }
        Model::RpyLubrication => p.push(format!(
            "rpy+lubrication: dense {0} x {0} mobility, Cholesky + SPD inverse + near field each step ({mb:.1} MB of matrices; {1})",
            dim, scene.hydrodynamics.solver_reason
        )),
        Model::Stokesian => p.push(format!(
            "stokesian: RPY at the stresslet level, Cholesky of the {0} x {0} strain block and of the {1} x {1} Schur complement, SPD inverse + near field each step ({mb:.1} MB of matrices)",
            5 * n,
            6 * n
        )),
        Model::Multiblob(shell) => p.push(format!(
            "multiblob: {} blobs per sphere, Cholesky of the {1} x {1} blob mobility and a triangular solve each update ({mb:.1} MB of matrices)",
            shell.blobs(),
            3 * n * shell.blobs()
        )),
    }
    if !sizes.is_empty() {
        p.push(format!(
            "in blocks (block_gap {}): {} groups at the start, largest {} spheres; each group's matrices are its own \
             ({mb:.1} MB in all), the other groups' far field reaches it as a flow, regrouped at every update \
             (docs/planner.md §3)",
            scene.hydrodynamics.block_gap,
            sizes.len(),
            sizes.iter().max().unwrap_or(&0)
        ));
    }
    if model == Model::Stokesian {
        p.push(if brownian_stress(scene) {
            "stresslets at every frame (one hydrodynamic update each; docs/physics.md §12); the particle stress in \
             observables.csv by Brady's split: stresslets of the noise-free velocities plus the Brownian stress \
             -kT div(R_SU R_FU^-1) by a random finite difference (two more updates per frame, a second copy of the matrices)"
                .into()
        } else {
            "stresslets at every frame (one hydrodynamic update each; docs/physics.md §12)".into()
        });
    }
    let walls = scene.walls.iter().filter(|w| w.hydrodynamic).count();
    if walls > 0 {
        p.push(format!(
            "{walls} hydrodynamic wall{}: Rotne-Prager-Blake images in the mobility{}{} (docs/physics.md §10)",
            if walls > 1 { "s" } else { "" },
            if model == Model::RpyLubrication {
                "; the exact sphere-wall resistance within the lubrication cutoff"
            } else {
                "; no sphere-wall near field (rpy+lubrication adds it)"
            },
            if walls > 1 {
                "; several walls: each pair sees the wall nearest it, each sphere the superposed resistances of all"
            } else {
                ""
            }
        ));
    }
    let exact_wall = scene.walls.iter().any(|w| w.hydrodynamic) && model == Model::RpyLubrication;
    if exact_wall && scene.fluid.temperature > 0.0 && scene.double_layer.is_none() && scene.contact().is_none() {
        p.push(
            "warning: Brownian spheres at a hydrodynamic wall with neither a double layer nor contact: the exact \
             near field makes the normal mobility vanish at the wall, Euler steps cross it and nothing brings \
             them back (docs/physics.md §10.3); add [double_layer] with surface potentials, or materials"
                .into(),
        );
    }
    if let Some(v) = &scene.van_der_waals {
        p.push(format!(
            "van der Waals: Hamaker constant {:e} J, {}, between every sphere pair, wall and collector within a gap \
             of {:e} m (docs/physics.md §11.2); sub-steps move an approaching sphere at most a tenth of its gap",
            v.hamaker,
            if v.retardation_wavelength > 0.0 {
                format!("retarded (Gregory, wavelength {:e} m)", v.retardation_wavelength)
            } else {
                "unretarded (Hamaker's full expressions)".to_string()
            },
            v.cutoff
        ));
    }
    p.extend(super::dlvo::profiles(scene));
    let fixed = scene.particles.iter().filter(|q| q.fixed).count();
    if fixed > 0 && Hydrodynamics::dense_matrices(model, false, false) > 0 {
        p.push(format!(
            "{fixed} fixed spheres: R of all spheres is formed, reduced to the {} free ones and factored (it sets the flow they see)",
            n - fixed
        ));
    }
    let scheme = scene.integrator.scheme.build();
    if scene.fluid.temperature == 0.0 {
        p.push("temperature = 0: no Brownian force, no factor of R".into());
    } else if drift_needed(scene) {
        match scheme.drift_method() {
            None => p.push("drift kT div M (docs/physics.md §5.5): none needed (the scheme resolves tau)".into()),
            Some(m) if scene.integrator.drift_correction => {
                p.push(format!("drift kT div M (docs/physics.md §5.5): {}", m.description))
            }
            Some(_) => p.push(
                "drift correction OFF (integrator.drift_correction = false): the equilibrium is wrong once dt > tau"
                    .into(),
            ),
        }
    }
    let sys = scene.system();
    let (tau, tau_min) = (stokes::tau(&sys), stokes::tau_min(&sys));
    let dt = scene.integrator.dt;
    p.push(format!(
        "dt / tau = {:.3e} (tau = {tau:e} s, translational relaxation of the fastest sphere); dt / tau_min = {:.3e} \
         (tau_min = {tau_min:e} s, its rotational relaxation)",
        dt / tau,
        dt / tau_min
    ));
    p
}
