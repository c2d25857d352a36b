//! Reading a scene table into a [`Scene`]: every key, its default and its check.

use super::checks::{non_negative, positive, read_sphere};
use super::error::SceneError;
use super::generate;
use super::reader::Tab;
use super::*;
use dhd_core::hydro::multiblob::Shell;

pub(super) fn read(root: &Tab) -> Result<Scene, SceneError> {
    let missing = |name: &str, hint: &str| {
        SceneError::new(&root.error(name, "").source, name, None, format!("missing table [{name}]; {hint}"))
    };
    let mut budget = read_plan(root)?;
    let mut hydrodynamics = read_hydro(root, &mut budget)?;
    let dry = hydrodynamics.model == Model::None;
    let fluid = match root.table("fluid")? {
        Some(f) => {
            let viscosity = if dry {
                non_negative(&f, "viscosity", f.f64_or("viscosity", 0.0)?, "Pa s")?
            } else {
                positive(&f, "viscosity", f.f64_req("viscosity", "Pa s, e.g. 1.0e-3 for water")?, "Pa s")?
            };
            let spec = FluidSpec {
                viscosity,
                density: non_negative(&f, "density", f.f64_or("density", 0.0)?, "kg/m^3")?,
                temperature: non_negative(&f, "temperature", f.f64_or("temperature", 0.0)?, "K; 0 means non-Brownian")?,
                velocity: f.vec3_or("velocity", [0.0; 3])?,
            };
            if dry && spec.temperature > 0.0 {
                return Err(f.error(
                    "temperature",
                    "hydrodynamics.model = \"none\" has no fluid to be Brownian in; set 0 or choose a model",
                ));
            }
            f.finish()?;
            spec
        }
        None if dry => FluidSpec { viscosity: 0.0, density: 0.0, temperature: 0.0, velocity: [0.0; 3] },
        None => {
            return Err(missing(
                "fluid",
                "add [fluid] with viscosity = ... (Pa s), or hydrodynamics.model = \"none\" for dry grains",
            ))
        }
    };

    let flow = read_flow(root, &fluid)?;
    let gravity = match root.table("gravity")? {
        Some(g) => {
            let a = g.vec3_or("acceleration", [0.0; 3])?;
            g.finish()?;
            GravitySpec { acceleration: a }
        }
        None => GravitySpec { acceleration: [0.0; 3] },
    };

    let it = root.table("integrator")?.ok_or_else(|| missing("integrator", "add [integrator] with dt and steps"))?;
    let scheme_name = it.str_or("scheme", Scheme::DragImplicit.name())?;
    let scheme = match scheme_name.as_str() {
        "auto" => {
            budget.auto_scheme = true;
            // the reference the planner simplifies: exact OU for Brownian scenes (overdamped beyond 10 tau_min,
            // plan::resolve), drag-implicit otherwise
            if fluid.temperature > 0.0 {
                Scheme::Exponential
            } else {
                Scheme::DragImplicit
            }
        }
        _ => Scheme::parse(&scheme_name).ok_or_else(|| {
            it.error("scheme", format!("unknown scheme; use one of {}, or \"auto\"", Scheme::names()))
        })?,
    };
    let dt = positive(&it, "dt", it.f64_req("dt", "time step in s, e.g. 1.0e-7")?, "time step in s")?;
    let steps = it.u64_or("steps", 0)?;
    if steps == 0 {
        return Err(it.error("steps", "must be a positive whole number of steps; add e.g. `steps = 1000`"));
    }
    let seed = it.u64_or("seed", 1)?;
    if seed > i64::MAX as u64 {
        return Err(it.error("seed", "must be below 2^63"));
    }
    let substeps_per_collision = it.f64_or("substeps_per_collision", 50.0)?;
    if substeps_per_collision < 50.0 {
        return Err(it.error(
            "substeps_per_collision",
            "must be at least 50 (docs/physics.md §5.6: sub-steps of at most t_c / 50)",
        ));
    }
    let hydro_refresh = positive(&it, "hydro_refresh", it.f64_or("hydro_refresh", 0.1)?, "fraction of a radius")?;
    let drift_correction = it.bool_or("drift_correction", true)?;
    it.finish()?;
    let integrator =
        IntegratorSpec { scheme, dt, steps, seed, substeps_per_collision, hydro_refresh, drift_correction };

    let output = match root.table("output")? {
        Some(o) => {
            let every = o.u64_or("every", 100)?;
            if every == 0 {
                return Err(o.error("every", "must be at least 1 (steps between frames)"));
            }
            let network_time = match o.f64_or("network_time", -1.0)? {
                t if t < 0.0 => None,
                t => Some(t),
            };
            let checkpoint_every = o.u64_or("checkpoint_every", 1000)?;
            let format = read_formats(&o)?;
            let volume = match o.f64_or("volume", 0.0)? {
                0.0 => None,
                // `auto` keeps the stresslets the relative viscosity is made of
                v if v > 0.0 && budget.auto_model && budget.reference.is_none() => {
                    hydrodynamics.model = Model::Stokesian;
                    Some(v)
                }
                v if v > 0.0 && hydrodynamics.model != Model::Stokesian => {
                    return Err(o.error(
                        "volume",
                        "gives the relative viscosity from the particles' stresslets: set hydrodynamics.model = \"stokesian\" or remove it",
                    ))
                }
                v if v > 0.0 => Some(v),
                _ => return Err(o.error("volume", "must be > 0 (m^3: the volume of suspension the particles fill)")),
            };
            o.finish()?;
            OutputSpec { every, format, checkpoint_every, network_time, volume }
        }
        None => OutputSpec {
            every: 100,
            format: vec!["xyz".into(), "csv".into()],
            checkpoint_every: 1000,
            network_time: None,
            volume: None,
        },
    };

    let mut particles = Vec::new();
    for p in root.tables("particles")? {
        particles.push(read_particle(&p)?);
    }
    particles.extend(generate::lattices(&root.tables("lattice")?)?);
    particles.extend(generate::random(&root.tables("random")?)?);
    let (aggregates, aggregate_bodies) = generate::aggregates(&root.tables("aggregate")?)?;
    particles.extend(aggregates);
    let materials = read_materials(root)?;
    let bodies = read_bodies(root, &particles, aggregate_bodies, flow.is_some())?;
    let walls = read_walls(root, hydrodynamics.model)?;
    flow_meets_walls(root, &fluid, flow.as_ref(), &walls)?;
    let forces = read_forces(root)?;
    let double_layer = read_double_layer(root, &fluid, &materials, &particles)?;
    let van_der_waals = read_van_der_waals(root, &particles)?;
    if particles.is_empty() {
        return Err(SceneError::new(
            &root.error("particles", "").source,
            "particles",
            None,
            "the scene has no particles; add at least one [[particles]] table (or a [[lattice]] / [[random]] generator)",
        ));
    }
    if particles.iter().all(|p| p.fixed) {
        return Err(SceneError::new(
            &root.error("particles", "").source,
            "particles.0.fixed",
            Some("true".into()),
            "every sphere is fixed: nothing can move; set fixed = false on at least one",
        ));
    }
    if hydrodynamics.block_gap > 0.0 {
        let sticky = materials.values().any(|m| m.sticky);
        let brownian_near =
            fluid.temperature > 0.0 && (hydrodynamics.model.near_field() || walls.iter().any(|w| w.hydrodynamic));
        let refusal = if !bodies.is_empty() || particles.iter().any(|p| p.fixed) || sticky {
            Some("groups hold free spheres only: remove the bodies, fixed spheres and sticky materials, or set 0")
        } else if integrator.scheme == Scheme::Exponential {
            Some("the exponential scheme's modes are not formed per group: use \"overdamped\", \"drag-implicit\" or \"explicit\", or set 0")
        } else if brownian_near && integrator.scheme == Scheme::DragImplicit {
            Some("a Brownian near field with drag-implicit takes its drift at a midpoint that does not see the other groups: use \"overdamped\", or set 0")
        } else {
            None
        };
        if let Some(fix) = refusal {
            return Err(SceneError::new(
                &root.error("hydrodynamics", "").source,
                "hydrodynamics.block_gap",
                Some(hydrodynamics.block_gap.to_string()),
                fix,
            ));
        }
    }
    let needs = solver::Needs {
        model: hydrodynamics.model,
        spheres: particles.len(),
        scheme: integrator.scheme,
        bounded: walls.iter().any(|w| w.hydrodynamic) || flow.as_ref().is_some_and(|f| f.collector().is_some()),
        constrained: !bodies.is_empty() || particles.iter().any(|p| p.fixed) || materials.values().any(|m| m.sticky),
        block_gap: hydrodynamics.block_gap,
    };
    let available = crate::plan::needs::available_memory();
    let (chosen, reason) = solver::choose(hydrodynamics.solver, &needs, available).map_err(|fix| {
        SceneError::new(
            &root.error("hydrodynamics", "").source,
            "hydrodynamics.solver",
            Some("\"iterative\"".into()),
            fix,
        )
    })?;
    hydrodynamics.solver = chosen;
    hydrodynamics.solver_reason = solver::Reason(reason);
    root.finish()?;
    Ok(Scene {
        budget,
        plan: None,
        fluid,
        gravity,
        flow,
        forces,
        double_layer,
        van_der_waals,
        hydrodynamics,
        integrator,
        output,
        materials,
        walls,
        particles,
        bodies,
    })
}

/// `[plan]`: the error budget `auto` plans by (docs/planner.md).
fn read_plan(root: &Tab) -> Result<PlanSpec, SceneError> {
    let Some(p) = root.table("plan")? else {
        return Ok(PlanSpec::default());
    };
    let tolerance = p.f64_or("tolerance", PlanSpec::default().tolerance)?;
    if !(tolerance > 0.0 && tolerance < 1.0) {
        return Err(p.error("tolerance", "must lie in (0, 1): the relative error budget, e.g. 0.01 for 1 %"));
    }
    let reference = match p.raw("reference") {
        None => None,
        Some(_) => {
            let name = p.str_or("reference", "")?;
            let model = Model::parse(&name).filter(|m| PlanSpec::REFERENCES.contains(&m.name())).ok_or_else(|| {
                p.error("reference", format!("unknown model; use one of {}", PlanSpec::REFERENCES.join(", ")))
            })?;
            Some(model)
        }
    };
    p.finish()?;
    Ok(PlanSpec { tolerance, reference, ..PlanSpec::default() })
}

fn read_hydro(root: &Tab, budget: &mut PlanSpec) -> Result<HydroSpec, SceneError> {
    let lub = LubricationParams::default();
    let hydrodynamics = match root.table("hydrodynamics")? {
        Some(h) => {
            let name = h.str_or("model", "rpy")?;
            if name == "auto" {
                budget.auto_model = true;
            }
            let mut model = match name.as_str() {
                "auto" => budget.reference.unwrap_or(Model::RpyLubrication),
                _ => Model::parse(&name).ok_or_else(|| {
                    h.error("model", format!("unknown model; use one of {}, or \"auto\"", Model::names()))
                })?,
            };
            let blobs_per_sphere = match model {
                Model::Multiblob(_) => {
                    let n = h.u64_or("blobs_per_sphere", Shell::default().blobs() as u64)?;
                    let shell = Shell::from_blobs(n as usize).ok_or_else(|| {
                        h.error("blobs_per_sphere", "must be 42, 162 or 642 (a geodesic shell; 42 is within 1 % of converged for spheres apart)")
                    })?;
                    model = Model::Multiblob(shell);
                    Some(n)
                }
                _ if h.raw("blobs_per_sphere").is_some() => {
                    return Err(
                        h.error("blobs_per_sphere", "applies to hydrodynamics.model = \"multiblob\" only; remove it")
                    )
                }
                _ => None,
            };
            let roughness = positive(
                &h,
                "roughness",
                h.f64_or("roughness", lub.roughness)?,
                "relative gap 2h/(a_i + a_j), e.g. 1e-3",
            )?;
            let cutoff = h.f64_or("lubrication_cutoff", lub.cutoff)?;
            if !(cutoff > roughness && cutoff <= XI_MAX) {
                return Err(h.error(
                    "lubrication_cutoff",
                    format!("must lie between hydrodynamics.roughness and {XI_MAX} (relative gap 2h/(a_i + a_j))"),
                ));
            }
            let reuse_distance = h.f64_or("reuse_distance", 0.0)?;
            if !(0.0..=1.0).contains(&reuse_distance) {
                return Err(
                    h.error("reuse_distance", "must lie in [0, 1] (fraction of a radius; 0 = update every step)")
                );
            }
            let block_gap = non_negative(
                &h,
                "block_gap",
                h.f64_or("block_gap", 0.0)?,
                "relative gap between groups that get dense hydrodynamics of their own; 0 = one block",
            )?;
            if block_gap > 0.0 && !matches!(model, Model::Rpy | Model::RpyLubrication) {
                return Err(h.error(
                    "block_gap",
                    format!("groups need a far-field mobility to couple them: use model \"rpy\" or \"rpy+lubrication\", or remove it (model is \"{}\")", model.name()),
                ));
            }
            if block_gap > 0.0 && model.near_field() && block_gap < cutoff {
                return Err(h.error(
                    "block_gap",
                    format!("pairs in different groups get no near field: give at least lubrication_cutoff ({cutoff})"),
                ));
            }
            let solver = solver::Solver::parse(&h.str_or("solver", "auto")?)
                .ok_or_else(|| h.error("solver", "unknown solver; use \"dense\", \"iterative\" or \"auto\""))?;
            let tolerance = h.f64_or("tolerance", 1e-6)?;
            if !(tolerance > 0.0 && tolerance < 0.1) {
                return Err(
                    h.error("tolerance", "must lie in (0, 0.1): the iterative solves' relative residual, e.g. 1e-6")
                );
            }
            let noise_tolerance = h.f64_or("noise_tolerance", 1e-3)?;
            if !(noise_tolerance > 0.0 && noise_tolerance < 0.1) {
                return Err(h.error(
                    "noise_tolerance",
                    "must lie in (0, 0.1): the Brownian square root's relative accuracy, e.g. 1e-3",
                ));
            }
            h.finish()?;
            HydroSpec {
                model,
                roughness,
                lubrication_cutoff: cutoff,
                reuse_distance,
                block_gap,
                solver,
                solver_reason: solver::Reason::default(),
                tolerance,
                noise_tolerance,
                blobs_per_sphere,
            }
        }
        None => HydroSpec {
            model: Model::Rpy,
            roughness: lub.roughness,
            lubrication_cutoff: lub.cutoff,
            reuse_distance: 0.0,
            block_gap: 0.0,
            solver: solver::Solver::Auto,
            solver_reason: solver::Reason::default(),
            tolerance: 1e-6,
            noise_tolerance: 1e-3,
            blobs_per_sphere: None,
        },
    };
    Ok(hydrodynamics)
}

fn read_particle(p: &Tab) -> Result<ParticleSpec, SceneError> {
    let position = p.vec3_req("position", "centre in m")?;
    let (radius, density) = read_sphere(p)?;
    let orientation = read_quaternion(p)?;
    let spec = ParticleSpec {
        position,
        radius,
        density,
        velocity: p.vec3_or("velocity", [0.0; 3])?,
        angular_velocity: p.vec3_or("angular_velocity", [0.0; 3])?,
        force: p.vec3_or("force", [0.0; 3])?,
        torque: p.vec3_or("torque", [0.0; 3])?,
        orientation,
        material: p.opt_str("material")?,
        fixed: p.bool_or("fixed", false)?,
        body: p.opt_str("body")?,
    };
    if spec.fixed {
        for (key, v) in [("velocity", spec.velocity), ("angular_velocity", spec.angular_velocity)] {
            if v != [0.0; 3] {
                return Err(p.error(key, "a fixed sphere does not move; remove the velocity or set fixed = false"));
            }
        }
    }
    p.finish()?;
    Ok(spec)
}

fn read_formats(o: &Tab) -> Result<Vec<String>, SceneError> {
    let Some(v) = o.raw("format") else { return Ok(vec!["xyz".into(), "csv".into()]) };
    let list: Vec<String> = match v {
        toml::Value::String(s) => vec![s.clone()],
        toml::Value::Array(a) => a
            .iter()
            .map(|x| x.as_str().map(str::to_string))
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| o.error("format", "expected strings, e.g. [\"xyz\", \"csv\", \"h5md\"]"))?,
        _ => return Err(o.error("format", "expected a list of formats, e.g. [\"xyz\", \"csv\", \"h5md\"]")),
    };
    for f in &list {
        match f.as_str() {
            "xyz" | "csv" => {}
            "h5md" if cfg!(feature = "hdf5") => {}
            "h5md" => {
                return Err(o.error(
                    "format",
                    "\"h5md\" needs the hdf5 feature: build with `cargo build --release --features hdf5` (needs libhdf5-dev)",
                ))
            }
            other => return Err(o.error("format", format!("unknown format \"{other}\"; use xyz, csv or h5md"))),
        }
    }
    Ok(list)
}

fn read_materials(root: &Tab) -> Result<std::collections::BTreeMap<String, MaterialSpec>, SceneError> {
    let mut out = std::collections::BTreeMap::new();
    let Some(t) = root.table("materials")? else { return Ok(out) };
    for (name, m) in t.any_tables()? {
        let young =
            positive(&m, "young", m.f64_req("young", "Young's modulus in Pa, e.g. 4.0e7")?, "Young's modulus in Pa")?;
        let poisson = m.f64_req("poisson", "Poisson ratio, e.g. 0.4")?;
        if !(poisson > -1.0 && poisson <= 0.5) {
            return Err(m.error("poisson", "must lie in (-1, 0.5]"));
        }
        let spec = MaterialSpec {
            young,
            poisson,
            damping: non_negative(&m, "damping", m.f64_or("damping", 0.0)?, "dissipative constant A in s")?,
            friction: non_negative(&m, "friction", m.f64_or("friction", 0.0)?, "Coulomb coefficient")?,
            tangential_damping: non_negative(&m, "tangential_damping", m.f64_or("tangential_damping", 0.0)?, "N s/m")?,
            sticky: m.bool_or("sticky", false)?,
            surface_potential: m.opt_f64("surface_potential")?,
        };
        m.finish()?;
        out.insert(name, spec);
    }
    Ok(out)
}

/// `[bodies.NAME]` (`joint = "rigid"` or `"distance"`, `velocity`, `angular_velocity`), checked against the
/// particles that name them; a jointed `[[aggregate]]` brings its own body `aggregate.K` (`aggregates`).
fn read_bodies(
    root: &Tab,
    particles: &[ParticleSpec],
    aggregates: Vec<generate::JointedAggregate>,
    flow: bool,
) -> Result<std::collections::BTreeMap<String, BodySpec>, SceneError> {
    let mut out = std::collections::BTreeMap::new();
    if let Some(t) = root.table("bodies")? {
        for (name, b) in t.any_tables()? {
            let joint = b.str_or("joint", "rigid")?;
            if joint != "rigid" && joint != "distance" {
                return Err(b.error(
                    "joint",
                    "unknown; use \"rigid\" (the members glued into one rigid body) or \"distance\" (every centre \
                     distance fixed, each member spinning freely)",
                ));
            }
            let joint_solver = b.str_or("joint_solver", "frame")?;
            if joint_solver != "frame" && joint_solver != "seed" {
                return Err(b.error(
                    "joint_solver",
                    "unknown; use \"frame\" (the default, exact at any dt) or \"seed\" (the seed's HydroRattle)",
                ));
            }
            if joint_solver == "seed" && joint != "distance" {
                return Err(b.error(
                    "joint_solver",
                    "only distance joints have a solver; set joint = \"distance\" or remove it",
                ));
            }
            let friction = b.str_or("friction", "model")?;
            if friction != "model" && friction != "converged" {
                return Err(b.error(
                    "friction",
                    "unknown; use \"model\" (the default) or \"converged\" (the body's own friction from multiblob)",
                ));
            }
            if friction == "converged" && joint != "rigid" {
                return Err(b.error("friction", "only a rigid body has a friction of its own; set joint = \"rigid\""));
            }
            if friction == "converged" && flow {
                return Err(b.error(
                    "friction",
                    "a converged own friction is not available with a [flow] yet (the flow's drag would miss it); \
                     remove the flow or use friction = \"model\"",
                ));
            }
            let members = particles.iter().filter(|p| p.body.as_deref() == Some(name.as_str())).count();
            if friction == "converged" && dhd_core::hydro::own_friction::converged_shell(members).is_none() {
                return Err(b.error(
                    "friction",
                    format!("{members} members: a converged own friction is built for up to 95; use \"model\""),
                ));
            }
            let spec = BodySpec {
                joint,
                joint_solver,
                friction,
                velocity: b.vec3_or("velocity", [0.0; 3])?,
                angular_velocity: b.vec3_or("angular_velocity", [0.0; 3])?,
            };
            b.finish()?;
            if !particles.iter().any(|p| p.body.as_deref() == Some(name.as_str())) {
                return Err(b.error(
                    "joint",
                    format!(
                        "no particle is a member; add body = \"{name}\" to its particles or remove [bodies.{name}]"
                    ),
                ));
            }
            out.insert(name, spec);
        }
    }
    for (name, joint) in aggregates {
        let spec = BodySpec {
            joint,
            joint_solver: "frame".into(),
            friction: "model".into(),
            velocity: [0.0; 3],
            angular_velocity: [0.0; 3],
        };
        out.entry(name).or_insert(spec);
    }
    for (i, p) in particles.iter().enumerate() {
        let Some(name) = &p.body else { continue };
        let at = |key: &str, message: String| {
            SceneError::new(
                &root.error("particles", "").source,
                &format!("particles.{i}.{key}"),
                Some(format!("\"{name}\"")),
                message,
            )
        };
        if !out.contains_key(name) {
            let known = out.keys().map(|k| k.as_str()).collect::<Vec<_>>().join(", ");
            let other = if known.is_empty() { String::new() } else { format!(", or use one of {known}") };
            return Err(at(
                "body",
                format!("no [bodies.{name}]; define it (e.g. [bodies.{name}] joint = \"rigid\"){other}"),
            ));
        }
        if p.fixed {
            return Err(at("body", "a member of a body moves with it; remove fixed = true or the body".into()));
        }
        if p.velocity != [0.0; 3] || p.angular_velocity != [0.0; 3] {
            return Err(at(
                "body",
                format!("a member moves with its body; set bodies.{name}.velocity and angular_velocity instead of the particle's"),
            ));
        }
    }
    Ok(out)
}

/// A unit vector from `key` (default `default`), normalised; zero or non-finite vectors are errors.
fn unit_vector(t: &Tab, key: &'static str, default: [f64; 3]) -> Result<[f64; 3], SceneError> {
    let v = t.vec3_or(key, default)?;
    let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if !len.is_finite() || len <= 0.0 {
        return Err(t.error(key, "must be a non-zero direction vector"));
    }
    Ok(v.map(|c| c / len))
}

fn read_flow(root: &Tab, fluid: &FluidSpec) -> Result<Option<FlowSpec>, SceneError> {
    let Some(f) = root.table("flow")? else { return Ok(None) };
    if fluid.velocity != [0.0; 3] {
        return Err(f.error(
            "kind",
            "the scene has both fluid.velocity and a [flow] table; give the flow once (kind = \"uniform\" takes velocity)",
        ));
    }
    let spec = match f.str_or("kind", "")?.as_str() {
        "uniform" => FlowSpec::Uniform { velocity: f.vec3_req("velocity", "fluid velocity in m/s")? },
        "shear" => {
            let rate = f.f64_req("rate", "shear rate in 1/s, e.g. rate = 10.0")?;
            if !rate.is_finite() {
                return Err(f.error("rate", "must be a finite shear rate in 1/s"));
            }
            let v = unit_vector(&f, "velocity_direction", [1.0, 0.0, 0.0])?;
            let g = unit_vector(&f, "gradient_direction", [0.0, 1.0, 0.0])?;
            if (v[0] * g[0] + v[1] * g[1] + v[2] * g[2]).abs() > 1e-9 {
                return Err(f.error(
                    "gradient_direction",
                    "must be orthogonal to velocity_direction (simple shear), e.g. [1, 0, 0] and [0, 1, 0]",
                ));
            }
            FlowSpec::Shear {
                rate,
                velocity_direction: v,
                gradient_direction: g,
                origin: f.vec3_or("origin", [0.0; 3])?,
            }
        }
        kind @ ("happel" | "sphere") => {
            let centre = f.vec3_or("centre", [0.0; 3])?;
            let radius =
                positive(&f, "radius", f.f64_req("radius", "collector radius in m, e.g. radius = 2.5e-4")?, "m")?;
            let velocity = f.vec3_req("velocity", "approach (superficial) velocity in m/s, e.g. [0.0, 0.0, -1e-4]")?;
            if velocity.iter().any(|v| !v.is_finite()) || velocity == [0.0; 3] {
                return Err(f.error("velocity", "must be a finite, non-zero approach velocity in m/s"));
            }
            let collector_material = f.opt_str("collector_material")?;
            if kind == "sphere" {
                FlowSpec::Sphere { centre, radius, velocity, collector_material }
            } else {
                let porosity = f.f64_req("porosity", "bed porosity between 0 and 1, e.g. porosity = 0.4")?;
                if !(porosity > 0.0 && porosity < 1.0) {
                    return Err(f.error("porosity", "must be between 0 and 1 (exclusive), e.g. 0.4"));
                }
                FlowSpec::Happel { centre, radius, porosity, velocity, collector_material }
            }
        }
        "" => return Err(f.error("kind", "missing; use kind = \"uniform\", \"shear\", \"happel\" or \"sphere\"")),
        _ => return Err(f.error("kind", "unknown flow; use \"uniform\", \"shear\", \"happel\" or \"sphere\"")),
    };
    f.finish()?;
    Ok(Some(spec))
}

fn read_forces(root: &Tab) -> Result<Vec<ForceSpec>, SceneError> {
    let mut out = Vec::new();
    for f in root.tables("forces")? {
        let spec = match f.str_or("kind", "")?.as_str() {
            "harmonic_trap" => ForceSpec::HarmonicTrap {
                centre: f.vec3_or("centre", [0.0; 3])?,
                stiffness: positive(
                    &f,
                    "stiffness",
                    f.f64_req("stiffness", "trap stiffness in N/m, e.g. 1e-6")?,
                    "N/m",
                )?,
            },
            "" => return Err(f.error("kind", "missing; use kind = \"harmonic_trap\"")),
            _ => return Err(f.error("kind", "unknown force; use \"harmonic_trap\"")),
        };
        f.finish()?;
        out.push(spec);
    }
    Ok(out)
}

/// `[double_layer]`: `debye_length` (m) or `ionic_strength` (mol/m^3 of a z:z electrolyte), with
/// `relative_permittivity`, `valence` and `temperature` (default the fluid's); some particle's material must
/// carry a `surface_potential`.
fn read_double_layer(
    root: &Tab,
    fluid: &FluidSpec,
    materials: &std::collections::BTreeMap<String, MaterialSpec>,
    particles: &[ParticleSpec],
) -> Result<Option<DoubleLayerSpec>, SceneError> {
    let Some(d) = root.table("double_layer")? else { return Ok(None) };
    let relative_permittivity =
        positive(&d, "relative_permittivity", d.f64_or("relative_permittivity", 78.5)?, "dimensionless")?;
    let valence = positive(&d, "valence", d.f64_or("valence", 1.0)?, "the ions' charge number")?;
    let model = d.str_or("model", "linear_superposition")?;
    if !matches!(model.as_str(), "linear_superposition" | "constant_potential") {
        return Err(d.error(
            "model",
            "unknown; use \"linear_superposition\" (any potential) or \"constant_potential\" (below ~25 mV)",
        ));
    }
    let temperature = d.f64_or("temperature", fluid.temperature)?;
    if temperature.is_nan() || temperature <= 0.0 {
        return Err(d.error(
            "temperature",
            "the ions need a temperature, K: set [fluid] temperature or double_layer.temperature (e.g. 298.15)",
        ));
    }
    let debye_length = match (d.opt_f64("debye_length")?, d.opt_f64("ionic_strength")?) {
        (Some(l), None) => positive(&d, "debye_length", l, "m, e.g. 1e-8")?,
        (None, Some(i)) => {
            let i = positive(&d, "ionic_strength", i, "mol/m^3 (= mM)")?;
            dhd_core::forces::double_layer::debye_length(i, relative_permittivity, temperature)
        }
        (Some(_), Some(_)) => return Err(d.error("ionic_strength", "give debye_length or ionic_strength, not both")),
        (None, None) => {
            return Err(d.error("debye_length", "missing; the Debye length in m (or ionic_strength in mol/m^3)"))
        }
    };
    d.finish()?;
    let charged = particles
        .iter()
        .any(|p| p.material.as_ref().is_some_and(|m| materials.get(m).is_some_and(|m| m.surface_potential.is_some())));
    if !charged {
        return Err(d.error(
            "debye_length",
            "no particle is charged: give its material a surface_potential (V), or remove [double_layer]",
        ));
    }
    Ok(Some(DoubleLayerSpec { debye_length, relative_permittivity, valence, temperature, model }))
}

/// `[van_der_waals]`: `hamaker` (J), `retardation_wavelength` (m, 0), `cutoff` (m, four times the largest radius) and
/// `minimum_gap` (m, from the roughness).
fn read_van_der_waals(root: &Tab, particles: &[ParticleSpec]) -> Result<Option<VanDerWaalsSpec>, SceneError> {
    let Some(v) = root.table("van_der_waals")? else { return Ok(None) };
    let hamaker = v.f64_req("hamaker", "Hamaker constant in J, e.g. hamaker = 1e-20")?;
    if !hamaker.is_finite() || hamaker == 0.0 {
        return Err(v.error("hamaker", "must be a finite, non-zero Hamaker constant in J, e.g. 1e-20"));
    }
    let wavelength = v.f64_or("retardation_wavelength", 0.0)?;
    if !(wavelength >= 0.0 && wavelength.is_finite()) {
        return Err(v.error("retardation_wavelength", "must be 0 (unretarded) or a wavelength in m, e.g. 1e-7"));
    }
    let largest = particles.iter().map(|p| p.radius).fold(0.0, f64::max);
    let cutoff = positive(&v, "cutoff", v.f64_or("cutoff", 4.0 * largest)?, "m")?;
    let minimum_gap = match v.opt_f64("minimum_gap")? {
        Some(g) => Some(positive(&v, "minimum_gap", g, "m, e.g. 4e-10")?),
        None => None,
    };
    v.finish()?;
    Ok(Some(VanDerWaalsSpec { hamaker, retardation_wavelength: wavelength, cutoff, minimum_gap }))
}

fn read_walls(root: &Tab, model: Model) -> Result<Vec<WallSpec>, SceneError> {
    let mut out = Vec::new();
    for w in root.tables("walls")? {
        let point = w.vec3_req("point", "a point of the plane, m")?;
        let n = w.vec3_req("normal", "normal pointing into the particles' region")?;
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if len.is_nan() || len <= 0.0 {
            return Err(w.error("normal", "must be a non-zero vector"));
        }
        let material = w.opt_str("material")?;
        let hydrodynamic = w.bool_or("hydrodynamic", false)?;
        if material.is_none() && !hydrodynamic {
            return Err(w.error(
                "material",
                "missing; a wall needs a material (contact), hydrodynamic = true (a no-slip plane the \
                 hydrodynamics sees), or both",
            ));
        }
        if hydrodynamic && !model.sees_walls() {
            return Err(w.error(
                "hydrodynamic",
                format!(
                    "hydrodynamics.model = \"{model}\" does not see walls; use \"rpy\" or \"rpy+lubrication\", \
                     or remove hydrodynamic"
                ),
            ));
        }
        w.finish()?;
        out.push(WallSpec { point, normal: n.map(|c| c / len), material, hydrodynamic });
    }
    Ok(out)
}

/// A hydrodynamic wall is a no-slip plane at rest, so the flow must vanish on it (docs/physics.md §10.4): a
/// simple shear whose zero plane it is. A uniform flow or a collector's flow does not vanish on any plane,
/// and a simple shear on one plane only (a channel in shear would need a moving wall).
fn flow_meets_walls(
    root: &Tab,
    fluid: &FluidSpec,
    flow: Option<&FlowSpec>,
    walls: &[WallSpec],
) -> Result<(), SceneError> {
    let Some((k, _)) = walls.iter().enumerate().find(|(_, w)| w.hydrodynamic) else { return Ok(()) };
    if fluid.velocity != [0.0; 3] {
        let Some(f) = root.table("fluid")? else { return Ok(()) };
        return Err(f.error(
            "velocity",
            format!(
                "a uniform flow does not vanish on the hydrodynamic wall walls.{k} (a no-slip plane at rest); use                  [flow] kind = \"shear\" with the wall as its zero plane, or drive the particles by a force"
            ),
        ));
    }
    let Some(spec) = flow else { return Ok(()) };
    let Some(f) = root.table("flow")? else { return Ok(()) };
    let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    match spec {
        FlowSpec::Uniform { velocity } if *velocity != [0.0; 3] => Err(f.error(
            "velocity",
            format!(
                "a uniform flow does not vanish on the hydrodynamic wall walls.{k} (a no-slip plane at rest); use                  kind = \"shear\" with the wall as its zero plane, or drive the particles by a force"
            ),
        )),
        FlowSpec::Shear { gradient_direction: g, origin, .. } => {
            for (k, w) in walls.iter().enumerate().filter(|(_, w)| w.hydrodynamic) {
                let offset = [origin[0] - w.point[0], origin[1] - w.point[1], origin[2] - w.point[2]];
                let scale = dot(origin, origin).sqrt().max(dot(&w.point, &w.point).sqrt()).max(1e-6);
                let parallel = (dot(g, &w.normal).abs() - 1.0).abs() < 1e-9;
                if !parallel || dot(&offset, &w.normal).abs() > 1e-9 * scale {
                    return Err(f.error(
                        "origin",
                        format!(
                            "the shear must vanish on the hydrodynamic wall walls.{k} (a no-slip plane at rest):                              set gradient_direction = {:?} (its normal) and origin on it, e.g. origin = {:?}; a                              simple shear vanishes on one plane only",
                            w.normal, w.point
                        ),
                    ));
                }
            }
            Ok(())
        }
        FlowSpec::Happel { .. } | FlowSpec::Sphere { .. } => Err(f.error(
            "kind",
            format!(
                "a collector's flow does not vanish on the hydrodynamic wall walls.{k}; remove hydrodynamic = true                  from the wall (a contact wall is fine) or the collector"
            ),
        )),
        _ => Ok(()),
    }
}

fn read_quaternion(p: &Tab) -> Result<[f64; 4], SceneError> {
    let key = "orientation";
    let v = p.f64s_or(key, &[0.0, 0.0, 0.0, 1.0])?;
    if v.len() != 4 {
        return Err(p.error(key, format!("expected 4 numbers [x, y, z, w], found {}", v.len())));
    }
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if norm.is_nan() || norm <= 0.0 {
        return Err(p.error(key, "a zero quaternion is not an orientation; use [0, 0, 0, 1] for none"));
    }
    Ok([v[0] / norm, v[1] / norm, v[2] / norm, v[3] / norm])
}
