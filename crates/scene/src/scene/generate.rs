//! Particle generators: `[[lattice]]` (simple cubic block), `[[random]]` (non-overlapping random
//! placement in a box) and `[[aggregate]]` (a fractal aggregate of touching spheres). All expand into plain
//! particles in `scene.resolved.toml`.

use super::checks::read_sphere;
use super::reader::Tab;
use super::{ParticleSpec, SceneError};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn particle(
    position: [f64; 3],
    radius: f64,
    density: f64,
    material: &Option<String>,
    body: &Option<String>,
) -> ParticleSpec {
    ParticleSpec {
        position,
        radius,
        density,
        velocity: [0.0; 3],
        angular_velocity: [0.0; 3],
        force: [0.0; 3],
        torque: [0.0; 3],
        orientation: [0.0, 0.0, 0.0, 1.0],
        material: material.clone(),
        fixed: false,
        body: body.clone(),
    }
}

/// `[[lattice]]`: `origin` (m), `count = [nx, ny, nz]`, `spacing` (m, centre to centre: one number, or
/// `[sx, sy, sz]`), `radius`, `density`, optional `material` and `body`.
pub fn lattices(tabs: &[Tab]) -> Result<Vec<ParticleSpec>, SceneError> {
    let mut out = Vec::new();
    for t in tabs {
        let origin = t.vec3_or("origin", [0.0; 3])?;
        let c = t.vec3_req("count", "particles along x, y, z, e.g. [4, 4, 4]")?;
        if c.iter().any(|&x| x < 1.0 || x.fract() != 0.0) {
            return Err(t.error("count", "expected three whole numbers >= 1"));
        }
        let (radius, density) = read_sphere(t)?;
        let sp = t.f64s_or("spacing", &[])?;
        let spacing: [f64; 3] = match sp.len() {
            1 => [sp[0]; 3],
            3 => [sp[0], sp[1], sp[2]],
            0 => {
                return Err(t.error(
                    "spacing",
                    "missing; add `spacing = ...` (centre-to-centre distance in m, or [sx, sy, sz])",
                ))
            }
            n => return Err(t.error("spacing", format!("expected one number or three, found {n}"))),
        };
        let least = 2.0 * radius * (1.0 - super::MAX_INITIAL_OVERLAP);
        for (k, &s) in spacing.iter().enumerate() {
            if s < least && c[k] > 1.0 {
                return Err(t.error(
                    "spacing",
                    format!("must be at least 2 * radius (less the accepted overlap) = {least:e} m"),
                ));
            }
        }
        let material = t.opt_str("material")?;
        let body = t.opt_str("body")?;
        t.finish()?;
        let (nx, ny, nz) = (c[0] as usize, c[1] as usize, c[2] as usize);
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    let p = [i as f64 * spacing[0], j as f64 * spacing[1], k as f64 * spacing[2]];
                    out.push(particle(
                        [origin[0] + p[0], origin[1] + p[1], origin[2] + p[2]],
                        radius,
                        density,
                        &material,
                        &body,
                    ));
                }
            }
        }
    }
    Ok(out)
}

/// `[[random]]`: `count`, `box_min`, `box_max` (m, the region the centres lie in), `radius`, `density`,
/// `seed` (default 1), `min_gap` (m, default 0). Random sequential addition; fails if the box is too full.
pub fn random(tabs: &[Tab]) -> Result<Vec<ParticleSpec>, SceneError> {
    let mut out: Vec<ParticleSpec> = Vec::new();
    for t in tabs {
        let count = t.u64_or("count", 0)? as usize;
        if count == 0 {
            return Err(t.error("count", "missing or zero; give the number of particles to place"));
        }
        let lo = t.vec3_req("box_min", "lower corner of the region for centres, m")?;
        let hi = t.vec3_req("box_max", "upper corner of the region for centres, m")?;
        if (0..3).any(|k| hi[k] <= lo[k]) {
            return Err(t.error("box_max", "must exceed box_min in every component"));
        }
        let (radius, density) = read_sphere(t)?;
        let gap = t.f64_or("min_gap", 0.0)?;
        let seed = t.u64_or("seed", 1)?;
        let material = t.opt_str("material")?;
        let body = t.opt_str("body")?;
        t.finish()?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let start = out.len();
        let max_tries = 1000 * count;
        let mut tries = 0;
        while out.len() - start < count {
            tries += 1;
            if tries > max_tries {
                return Err(t.error(
                    "count",
                    format!(
                        "placed only {} of {count} spheres without overlap; enlarge the box or lower count",
                        out.len() - start
                    ),
                ));
            }
            let x = [0, 1, 2].map(|k| rng.random_range(lo[k]..hi[k]));
            let free = out.iter().all(|q| {
                let d2: f64 = (0..3).map(|k| (q.position[k] - x[k]).powi(2)).sum();
                d2 >= (q.radius + radius + gap).powi(2)
            });
            if free {
                out.push(particle(x, radius, density, &material, &body));
            }
        }
    }
    Ok(out)
}

/// A jointed aggregate's body: its name and its joint (`"rigid"` or `"distance"`).
pub type JointedAggregate = (String, String);

/// `[[aggregate]]`: `count`, `radius`, `density`, `fractal_dimension` (default 1.8), `prefactor` (default 1.3),
/// `centre` (m, its centre of mass; default the origin), `seed` (default 1), `method` (`"cluster-cluster"`,
/// the default, or `"particle-cluster"`), `material`, `joint` (`"rigid"` or `"distance"`: one body, named
/// `aggregate.K` for the K-th aggregate): touching spheres with `count = prefactor (R_g /
/// radius)^fractal_dimension` (docs/physics.md §9, `dhd_core::geometry::fractal`). Returns the spheres and
/// the jointed aggregates' bodies with their joints.
pub fn aggregates(tabs: &[Tab]) -> Result<(Vec<ParticleSpec>, Vec<JointedAggregate>), SceneError> {
    use dhd_core::geometry::fractal;
    let (mut out, mut bodies) = (Vec::new(), Vec::new());
    for (k, t) in tabs.iter().enumerate() {
        let count = t.u64_or("count", 0)? as usize;
        if count == 0 {
            return Err(t.error("count", "missing or zero; give the number of primary spheres"));
        }
        let (radius, density) = read_sphere(t)?;
        let df = t.f64_or("fractal_dimension", 1.8)?;
        if !(1.0..=3.0).contains(&df) {
            return Err(t.error("fractal_dimension", "must be between 1 and 3 (1.8 for diffusion-limited aggregates)"));
        }
        let kf = super::checks::positive(t, "prefactor", t.f64_or("prefactor", 1.3)?, "k_f in N = k_f (R_g/a)^D_f")?;
        let centre = t.vec3_or("centre", [0.0; 3])?;
        let seed = t.u64_or("seed", 1)?;
        let method = t.str_or("method", "cluster-cluster")?;
        let material = t.opt_str("material")?;
        // a jointed aggregate is one body of its own (docs/scenes.md)
        let body =
            match t.opt_str("joint")? {
                None => None,
                Some(joint) if joint == "rigid" || joint == "distance" => {
                    bodies.push((format!("aggregate.{k}"), joint));
                    Some(format!("aggregate.{k}"))
                }
                Some(_) => return Err(t.error(
                    "joint",
                    "unknown; use \"rigid\" (one rigid body), \"distance\" (fixed distances, free spins) or remove \
                     the key (free spheres)",
                )),
            };
        t.finish()?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let x = match method.as_str() {
            "cluster-cluster" => fractal::tunable_cluster_cluster(count, radius, df, kf, &mut rng),
            "particle-cluster" => fractal::tunable_particle_cluster(count, radius, df, kf, &mut rng),
            _ => return Err(t.error("method", "unknown; use \"cluster-cluster\" or \"particle-cluster\"")),
        }
        .map_err(|e| t.error("prefactor", e.to_string()))?;
        for p in x {
            out.push(particle([centre[0] + p.x, centre[1] + p.y, centre[2] + p.z], radius, density, &material, &body));
        }
    }
    Ok((out, bodies))
}
