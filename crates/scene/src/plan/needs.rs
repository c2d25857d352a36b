//! What a scene needs that can be told before it runs, from the scene alone: the size of its largest close
//! cluster, whether its mobility has a divergence, whether it merges, and the memory its dense matrices take.

use crate::scene::Scene;
use dhd_core::hydro::{Hydrodynamics, Model};

/// The size of the largest group of spheres linked by gaps below a tenth of their mean radius.
pub fn largest_close_cluster(scene: &Scene) -> usize {
    let ps = &scene.particles;
    let mut parent: Vec<usize> = (0..ps.len()).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    // members of one body with a converged own friction do not over-count each other
    let converged = |i: usize| {
        ps[i].body.as_ref().filter(|b| scene.bodies.get(b.as_str()).is_some_and(|s| s.friction == "converged"))
    };
    for i in 0..ps.len() {
        for j in 0..i {
            if converged(i).is_some() && converged(i) == converged(j) {
                continue;
            }
            let d2: f64 = (0..3).map(|k| (ps[i].position[k] - ps[j].position[k]).powi(2)).sum();
            let (a, b) = (ps[i].radius, ps[j].radius);
            if d2.sqrt() - a - b < 0.05 * (a + b) {
                let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
                parent[ri] = rj;
            }
        }
    }
    let mut size = vec![0usize; ps.len()];
    for i in 0..ps.len() {
        size[root(&mut parent, i)] += 1;
    }
    size.into_iter().max().unwrap_or(0)
}

/// Bytes of the dense matrices a scene allocates, before allocating them: the hydrodynamics' own
/// ([`Hydrodynamics::dense_matrices`]), the copies a drift correction keeps ([`dhd_core::integrate::DriftMethod`]) and the
/// scheme's own (the exponential scheme's eigenvectors).
pub fn matrix_bytes(scene: &Scene) -> u64 {
    let model = scene.model();
    let n = 6 * scene.particles.len() as u64;
    if scene.hydrodynamics.solver == crate::scene::solver::Solver::Iterative {
        // no matrix: the Krylov vectors at their most
        return dhd_core::hydro::matrix_free::MatrixFree::bytes_bound(scene.particles.len());
    }
    let scheme = scene.integrator.scheme.build();
    let brownian = scene.fluid.temperature > 0.0;
    // K is not the identity with fixed spheres and with rigid bodies (present, or made by sticky merges)
    let bodies = !scene.bodies.is_empty() || sticky(scene);
    let fixed = scene.particles.iter().any(|p| p.fixed) || bodies;
    let mut count = Hydrodynamics::dense_matrices(model, brownian || scheme.solves_with_resistance(), fixed);
    if model == Model::FreeDraining && bodies {
        // the bodies' 6x6 blocks make it dense: R of the spheres, R of the degrees of freedom, its factor
        // and the shifted factor
        count += 4;
    }
    if drift_needed(scene) && brownian && scene.integrator.drift_correction {
        if let Some(m) = scheme.drift_method() {
            count += m.copies as u64 * Hydrodynamics::dense_matrices(model, m.copies_factor_r, fixed);
        }
    }
    let own = if Hydrodynamics::dense_matrices(model, false, false) > 0 { scheme.own_matrices() as u64 } else { 0 };
    let mut far = Hydrodynamics::far_field_bytes(model, scene.particles.len());
    if brownian_stress(scene) {
        // the Brownian stress's random finite difference keeps a displaced copy
        count += Hydrodynamics::dense_matrices(model, true, fixed);
        far *= 2;
    }
    // with blocks, each group's matrices at the start (groups that merge later grow them)
    let sizes = block_sizes(scene);
    let squares = if sizes.is_empty() { n * n } else { sizes.iter().map(|&k| (6 * k as u64).pow(2)).sum() };
    count * 8 * squares + own * 8 * n * n + far
}

/// The sizes of the groups `hydrodynamics.block_gap` makes at the start (docs/planner.md §3); empty without blocks.
pub fn block_sizes(scene: &Scene) -> Vec<usize> {
    let gap = scene.hydrodynamics.block_gap;
    if gap <= 0.0 {
        return Vec::new();
    }
    let system = scene.system();
    let mut cells = dhd_core::geometry::CellList::new();
    let of = dhd_core::hydro::blocks::partition(&system.state.positions, &system.radii(), gap, &mut cells);
    let mut sizes = vec![0; of.iter().max().map_or(0, |m| m + 1)];
    of.iter().for_each(|&g| sizes[g] += 1);
    sizes
}

/// Whether the run computes the Brownian stress at its frames: `stokesian` with `kT > 0`, writing
/// `observables.csv` (docs/physics.md §12).
pub fn brownian_stress(scene: &Scene) -> bool {
    scene.model() == Model::Stokesian && scene.fluid.temperature > 0.0 && scene.output.format.iter().any(|f| f == "csv")
}

/// Memory available to this process, bytes (Linux `MemAvailable`), if known.
pub fn available_memory() -> Option<u64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kb: u64 = info.lines().find(|l| l.starts_with("MemAvailable:"))?.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Refuses a scene whose matrices cannot fit in memory, before anything is allocated.
pub fn check_memory(scene: &Scene) -> Result<(), String> {
    let need = matrix_bytes(scene);
    match available_memory() {
        Some(avail) if need > avail => Err(format!(
            "{} particles with hydrodynamics.model = \"{}\" need {:.1} GB of dense matrices, but only {:.1} GB of memory \
             is available; use fewer particles, hydrodynamics.model = \"free-draining\", or with \"rpy\" \
             hydrodynamics.solver = \"iterative\" (no matrix)",
            scene.particles.len(),
            scene.hydrodynamics.model,
            need as f64 / 1e9,
            avail as f64 / 1e9
        )),
        _ => Ok(()),
    }
}

/// Whether some particle has a sticky material (its merges make rigid bodies during the run).
/// Whether the mobility of the scene's degrees of freedom has a divergence, the scene-level mirror of
/// `integrate::drift::needed`: a near field, a hydrodynamic wall (the mobility depends on the height), or a
/// body frame of two or more members that turns its `K` (present, or made by sticky merges; the seed's
/// HydroRattle keeps free spheres).
pub fn drift_needed(scene: &Scene) -> bool {
    let model = scene.model();
    let mut members = std::collections::HashMap::new();
    for p in &scene.particles {
        if let Some(b) = p.body.as_ref().filter(|b| scene.bodies[b.as_str()].joint_solver != "seed") {
            *members.entry(b.as_str()).or_insert(0usize) += 1;
        }
    }
    let turning = members.values().any(|&n| n > 1) || sticky(scene);
    let walls = scene.walls.iter().any(|w| w.hydrodynamic);
    model.near_field() || walls || (turning && model != Model::None)
}

pub fn sticky(scene: &Scene) -> bool {
    scene.particles.iter().any(|p| p.material.as_ref().is_some_and(|m| scene.materials[m].sticky))
}
