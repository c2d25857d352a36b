//! Scenes as users write them: the base scene round-trips, overrides apply, and each bad scene or override gives
//! one error line naming the source, the key and the fix.

use super::Scene;

const BASE: &str = r#"
[fluid]
viscosity = 1.0e-3
density = 1000.0
temperature = 298.15

[hydrodynamics]
model = "rpy"

[integrator]
scheme = "drag-implicit"
dt = 1.0e-7
steps = 10
seed = 1

[output]
every = 5

[[particles]]
position = [0.0, 0.0, 0.0]
radius = 1.0e-6
density = 1050.0

[[particles]]
position = [3.0e-6, 0.0, 0.0]
radius = 1.0e-6
density = 1050.0
"#;

fn err(text: &str, sets: &[&str]) -> String {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    match Scene::parse(text, "scene.toml", &sets) {
        Ok(_) => panic!("expected an error for sets {sets:?} in\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn base_scene_is_valid_and_round_trips() {
    let s = Scene::parse(BASE, "scene.toml", &[]).expect("valid");
    let again = Scene::parse(&s.to_toml(), "resolved.toml", &[]).expect("resolved scene parses");
    assert_eq!(s, again);
}

/// `multiblob` carries its shell: 42 blobs by default, 162 when asked, kept by the resolved scene.
#[test]
fn multiblob_shells_round_trip() {
    use dhd_core::hydro::{multiblob::Shell, Model};
    let default =
        Scene::parse(&BASE.replace("model = \"rpy\"", "model = \"multiblob\""), "scene.toml", &[]).expect("valid");
    assert_eq!(default.model(), Model::Multiblob(Shell::B42));
    let text = BASE.replace("model = \"rpy\"", "model = \"multiblob\"\nblobs_per_sphere = 162");
    let s = Scene::parse(&text, "scene.toml", &[]).expect("valid");
    assert_eq!(s.model(), Model::Multiblob(Shell::B162));
    let again = Scene::parse(&s.to_toml(), "resolved.toml", &[]).expect("resolved scene parses");
    assert_eq!(s, again);
}

#[test]
fn overrides_apply() {
    let sets = [
        "fluid.viscosity=2e-3",
        "particles.1.radius=0.5e-6",
        "integrator.dt=1e-6",
        "gravity.acceleration=[0, 0, -9.81]",
    ];
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let s = Scene::parse(BASE, "scene.toml", &sets).expect("valid");
    assert_eq!(s.fluid.viscosity, 2e-3);
    assert_eq!(s.particles[1].radius, 0.5e-6);
    assert_eq!(s.integrator.dt, 1e-6);
    assert_eq!(s.gravity.acceleration, [0.0, 0.0, -9.81]);
}

/// (what is wrong, scene text, overrides, substrings the one-line message must contain)
#[test]
fn bad_scenes_give_one_line_errors() {
    let no_visc = BASE.replace("viscosity = 1.0e-3\n", "");
    let neg_r = BASE.replacen("radius = 1.0e-6", "radius = -1.0e-6", 1);
    let zero_r = BASE.replacen("radius = 1.0e-6", "radius = 0.0", 1);
    let nan = BASE.replace("viscosity = 1.0e-3", "viscosity = nan");
    let inf = BASE.replace("dt = 1.0e-7", "dt = inf");
    let zero_dt = BASE.replace("dt = 1.0e-7", "dt = 0.0");
    let neg_dt = BASE.replace("dt = 1.0e-7", "dt = -1.0e-7");
    let zero_steps = BASE.replace("steps = 10", "steps = 0");
    let neg_steps = BASE.replace("steps = 10", "steps = -5");
    let frac_steps = BASE.replace("steps = 10", "steps = 2.5");
    let wrong_type = BASE.replace("viscosity = 1.0e-3", "viscosity = \"thick\"");
    let unknown = BASE.replace("viscosity = 1.0e-3", "viscosity = 1.0e-3\nviscosty = 2.0");
    let unknown_table = format!("{BASE}\n[fluidd]\nx = 1\n");
    let model = BASE.replace("model = \"rpy\"", "model = \"boundary-integral\"");
    let scheme = BASE.replace("scheme = \"drag-implicit\"", "scheme = \"leapfrog\"");
    let empty = BASE.split("[[particles]]").next().expect("head").to_string();
    let overlap = BASE.replace("position = [3.0e-6, 0.0, 0.0]", "position = [1.0e-6, 0.0, 0.0]");
    let short = BASE.replacen("position = [0.0, 0.0, 0.0]", "position = [0.0, 0.0]", 1);
    let syntax = BASE.replace("steps = 10", "steps = = 10");
    let neg_visc = BASE.replace("viscosity = 1.0e-3", "viscosity = -1.0e-3");
    let neg_temp = BASE.replace("temperature = 298.15", "temperature = -3.0");
    let zero_every = BASE.replace("every = 5", "every = 0");
    let no_pos = BASE.replacen("position = [0.0, 0.0, 0.0]\n", "", 1);
    let blobs = BASE.replace("model = \"rpy\"", "model = \"multiblob\"\nblobs_per_sphere = 100");
    let blobs_rpy = BASE.replace("model = \"rpy\"", "model = \"rpy\"\nblobs_per_sphere = 42");
    let volume_rpy = BASE.replace("every = 5", "every = 5\nvolume = 1e-15");
    let volume_neg =
        BASE.replace("every = 5", "every = 5\nvolume = -1e-15").replace("model = \"rpy\"", "model = \"stokesian\"");
    let cases: Vec<(&str, &str, Vec<&str>, Vec<&str>)> = vec![
        ("missing viscosity", &no_visc, vec![], vec!["fluid.viscosity", "missing", "Pa s"]),
        ("negative radius", &neg_r, vec![], vec!["particles.0.radius", "-0.000001", "positive"]),
        ("zero radius", &zero_r, vec![], vec!["particles.0.radius", "positive"]),
        ("NaN", &nan, vec![], vec!["fluid.viscosity", "nan", "finite"]),
        ("infinite dt", &inf, vec![], vec!["integrator.dt", "finite"]),
        ("zero dt", &zero_dt, vec![], vec!["integrator.dt", "positive"]),
        ("negative dt", &neg_dt, vec![], vec!["integrator.dt", "positive"]),
        ("zero steps", &zero_steps, vec![], vec!["integrator.steps", "positive"]),
        ("negative steps", &neg_steps, vec![], vec!["integrator.steps", "whole number"]),
        ("fractional steps", &frac_steps, vec![], vec!["integrator.steps", "whole number"]),
        ("wrong type", &wrong_type, vec![], vec!["fluid.viscosity", "\"thick\"", "expected a number", "a string"]),
        ("unknown key", &unknown, vec![], vec!["fluid.viscosty", "did you mean `fluid.viscosity`"]),
        ("unknown table", &unknown_table, vec![], vec!["fluidd", "did you mean `fluid`"]),
        ("unknown model", &model, vec![], vec!["hydrodynamics.model", "boundary-integral", "free-draining, rpy"]),
        ("unknown scheme", &scheme, vec![], vec!["integrator.scheme", "leapfrog", "drag-implicit"]),
        ("no particles", &empty, vec![], vec!["particles", "no particles"]),
        ("overlap", &overlap, vec![], vec!["particles 0 and 1 overlap", "move them apart"]),
        ("short array", &short, vec![], vec!["particles.0.position", "3 numbers"]),
        ("syntax error", &syntax, vec![], vec!["TOML syntax error", "line"]),
        ("negative viscosity", &neg_visc, vec![], vec!["fluid.viscosity", "positive"]),
        ("negative temperature", &neg_temp, vec![], vec!["fluid.temperature", "zero or positive"]),
        ("zero output interval", &zero_every, vec![], vec!["output.every", "at least 1"]),
        ("missing position", &no_pos, vec![], vec!["particles.0.position", "missing"]),
        ("odd shell", &blobs, vec![], vec!["hydrodynamics.blobs_per_sphere", "100", "42, 162 or 642"]),
        ("blobs without multiblob", &blobs_rpy, vec![], vec!["hydrodynamics.blobs_per_sphere", "multiblob\" only"]),
        ("volume without stresslets", &volume_rpy, vec![], vec!["output.volume", "stokesian"]),
        ("negative volume", &volume_neg, vec![], vec!["output.volume", "-0.000000000000001", "> 0"]),
        (
            "--set unknown key",
            BASE,
            vec!["fluid.viscositty=1"],
            vec!["--set", "fluid.viscositty", "did you mean `fluid.viscosity`"],
        ),
        (
            "--set out of range",
            BASE,
            vec!["particles.5.radius=1e-6"],
            vec!["--set", "particles.5.radius", "out of range", "2 entries"],
        ),
        ("--set without =", BASE, vec!["fluid.viscosity"], vec!["--set", "KEY=VALUE"]),
        ("--set bad value", BASE, vec!["integrator.dt=-1"], vec!["--set", "integrator.dt", "positive"]),
        ("--set through a value", BASE, vec!["fluid.viscosity.x=1"], vec!["--set", "is a value"]),
        (
            "drift correction not a bool",
            BASE,
            vec!["integrator.drift_correction=1"],
            vec!["integrator.drift_correction", "true or false"],
        ),
        (
            "reuse distance out of range",
            BASE,
            vec!["hydrodynamics.reuse_distance=2"],
            vec!["hydrodynamics.reuse_distance", "[0, 1]"],
        ),
        (
            "reuse distance NaN",
            BASE,
            vec!["hydrodynamics.reuse_distance=nan"],
            vec!["hydrodynamics.reuse_distance", "finite"],
        ),
    ];
    for (what, text, sets, want) in cases {
        let e = err(text, &sets);
        assert!(!e.contains('\n'), "{what}: error is not one line: {e}");
        for w in want {
            assert!(e.contains(w), "{what}: error `{e}` lacks `{w}`");
        }
    }
}

const DRY: &str = r#"
[hydrodynamics]
model = "none"
[integrator]
dt = 1e-5
steps = 10
[materials.glass]
young = 4.0e7
poisson = 0.4
damping = 2.5e-5
friction = 0.3
[[walls]]
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "glass"
[[particles]]
position = [0.0, 0.0, 2.0e-3]
radius = 1.0e-3
density = 2750.0
material = "glass"
"#;

#[test]
fn dry_scene_with_materials_and_walls_is_valid() {
    let s = Scene::parse(DRY, "dry.toml", &[]).expect("valid");
    assert!(s.contact().is_some());
    let again = Scene::parse(&s.to_toml(), "resolved.toml", &[]).expect("resolved scene parses");
    assert_eq!(s, again);
}

#[test]
fn bad_contact_input_gives_one_line_errors() {
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        ("negative modulus", DRY.replace("young = 4.0e7", "young = -4.0e7"), vec!["materials.glass.young", "positive"]),
        (
            "poisson too large",
            DRY.replace("poisson = 0.4", "poisson = 0.6"),
            vec!["materials.glass.poisson", "(-1, 0.5]"],
        ),
        (
            "poisson too small",
            DRY.replace("poisson = 0.4", "poisson = -1.0"),
            vec!["materials.glass.poisson", "(-1, 0.5]"],
        ),
        (
            "negative friction",
            DRY.replace("friction = 0.3", "friction = -0.1"),
            vec!["materials.glass.friction", "zero or positive"],
        ),
        (
            "inside a wall",
            DRY.replace("position = [0.0, 0.0, 2.0e-3]", "position = [0.0, 0.0, 0.5e-3]"),
            vec!["particles.0.position", "wall 0"],
        ),
        (
            "behind a wall",
            DRY.replace("position = [0.0, 0.0, 2.0e-3]", "position = [0.0, 0.0, -5.0e-3]"),
            vec!["behind wall 0"],
        ),
        (
            "unknown material",
            DRY.replace("material = \"glass\"\n[[particles]]", "material = \"glas\"\n[[particles]]"),
            vec!["walls.0.material", "did you mean \"glass\""],
        ),
        (
            "zero wall normal",
            DRY.replace("normal = [0.0, 0.0, 1.0]", "normal = [0.0, 0.0, 0.0]"),
            vec!["walls.0.normal", "non-zero"],
        ),
        (
            "Brownian without fluid",
            DRY.replace("[hydrodynamics]", "[fluid]\ntemperature = 300.0\n[hydrodynamics]"),
            vec!["fluid.temperature", "no fluid"],
        ),
        (
            "too few sub-steps",
            DRY.replace("steps = 10", "steps = 10\nsubsteps_per_collision = 10"),
            vec!["integrator.substeps_per_collision", "at least 50"],
        ),
    ];
    for (what, text, want) in cases {
        let e = err(&text, &[]);
        assert!(!e.contains('\n'), "{what}: not one line: {e}");
        for w in want {
            assert!(e.contains(w), "{what}: error `{e}` lacks `{w}`");
        }
    }
}

#[test]
fn forces_table_is_read_and_checked() {
    let trap = format!("{BASE}\n[[forces]]\nkind = \"harmonic_trap\"\nstiffness = 1e-6\n");
    let scene = Scene::parse(&trap, "scene.toml", &[]).expect("trap scene");
    assert!(scene.simulation().forces.iter().any(|f| f.name() == "harmonic trap"));
    assert_eq!(Scene::parse(&scene.to_toml(), "resolved", &[]).expect("resolved"), scene);
    for (text, want) in [
        ("[[forces]]\nstiffness = 1e-6", vec!["forces.0.kind", "missing", "harmonic_trap"]),
        ("[[forces]]\nkind = \"coulomb\"", vec!["forces.0.kind", "unknown force"]),
        ("[[forces]]\nkind = \"harmonic_trap\"", vec!["forces.0.stiffness", "missing", "N/m"]),
        ("[[forces]]\nkind = \"harmonic_trap\"\nstiffness = -1", vec!["forces.0.stiffness", "positive"]),
        ("[[forces]]\nkind = \"harmonic_trap\"\nstiffness = 1\nstifness = 2", vec!["forces.0.stifness", "unknown"]),
    ] {
        let e = err(&format!("{BASE}\n{text}\n"), &[]);
        assert!(!e.contains('\n'), "{e}");
        for w in want {
            assert!(e.contains(w), "`{text}`: `{e}` lacks `{w}`");
        }
    }
}

const AGGREGATE: &str = r#"
[fluid]
viscosity = 1.0e-3
[hydrodynamics]
model = "rpy"
[integrator]
dt = 1.0e-4
steps = 1
[[aggregate]]
count = 60
radius = 1.0e-6
density = 2500.0
centre = [1.0e-5, 0.0, 0.0]
"#;

/// `[[aggregate]]` expands into touching spheres about `centre` with the fractal law, the same for the same
/// seed, and reports what it cannot build.
#[test]
fn aggregates_expand_into_touching_spheres_with_the_fractal_law() {
    let a = 1e-6;
    for method in ["cluster-cluster", "particle-cluster"] {
        let set = format!("aggregate.0.method={method}");
        let scene = Scene::parse(AGGREGATE, "agg.toml", std::slice::from_ref(&set)).expect("aggregate scene");
        let x: Vec<nalgebra::Vector3<f64>> = scene.particles.iter().map(|p| p.position.into()).collect();
        assert_eq!(x.len(), 60);
        let c = x.iter().sum::<nalgebra::Vector3<f64>>() / 60.0;
        assert!((c - nalgebra::Vector3::new(1e-5, 0.0, 0.0)).norm() < 1e-12 * 1e-5, "{method}: centre {c}");
        let rg = (x.iter().map(|p| (p - c).norm_squared()).sum::<f64>() / 60.0).sqrt();
        assert!((1.3 * (rg / a).powf(1.8) / 60.0 - 1.0).abs() < 1e-9, "{method}: R_g = {rg}");
        let again = Scene::parse(AGGREGATE, "agg.toml", &[set]).expect("aggregate scene");
        assert!(scene.particles.iter().zip(&again.particles).all(|(p, q)| p.position == q.position));
    }
    let e = err(AGGREGATE, &["aggregate.0.prefactor=20"]);
    assert!(e.contains("aggregate.0.prefactor") && e.contains("lower prefactor"), "{e}");
    let e = err(AGGREGATE, &["aggregate.0.fractal_dimension=3.5"]);
    assert!(e.contains("aggregate.0.fractal_dimension") && e.contains("between 1 and 3"), "{e}");
    let e = err(AGGREGATE, &["aggregate.0.method=dla"]);
    assert!(e.contains("aggregate.0.method") && e.contains("cluster-cluster"), "{e}");
    let rigid = Scene::parse(&format!("{AGGREGATE}joint = \"rigid\"\n"), "agg.toml", &[]).expect("rigid aggregate");
    assert_eq!(rigid.bodies.len(), 1);
    assert!(rigid.particles.iter().all(|p| p.body.as_deref() == Some("aggregate.0")));
    assert_eq!(rigid.system().kinematics.dofs(), 6);
    let jointed = Scene::parse(&format!("{AGGREGATE}joint = \"distance\"\n"), "agg.toml", &[]).expect("jointed");
    assert_eq!(jointed.bodies["aggregate.0"].joint, "distance");
    assert_eq!(jointed.system().kinematics.dofs(), 6 + 3 * jointed.particles.len());
    let e = err(&format!("{AGGREGATE}joint = \"glued\"\n"), &[]);
    assert!(e.contains("aggregate.0.joint") && e.contains("unknown"), "{e}");
}

/// `[bodies.NAME]` with `body = "NAME"` members: one body of six degrees of freedom whose members move
/// with its velocity; and the one-line errors of a body without members, a member of an unknown body, a
/// fixed member and a member with a velocity of its own.
#[test]
fn bodies_group_their_members() {
    let dimer = BASE.replace("density = 1050.0\n", "density = 1050.0\nbody = \"dimer\"\n")
        + "\n[bodies.dimer]\njoint = \"rigid\"\nvelocity = [0.0, 0.0, -1.0e-6]\nangular_velocity = [0.0, 0.0, 0.5]\n";
    let scene = Scene::parse(&dimer, "scene.toml", &[]).expect("a dimer");
    let system = scene.system();
    assert_eq!(system.kinematics.dofs(), 6);
    // member 1 at +x from the centre: U = V + W x r
    let u1 = system.state.translational(1);
    assert!((u1 - nalgebra::Vector3::new(0.0, 0.5 * 1.5e-6, -1.0e-6)).norm() < 1e-18, "{u1}");
    let resolved =
        Scene::parse(&toml::to_string(&scene).expect("serialises"), "resolved.toml", &[]).expect("round trip");
    assert_eq!(resolved, scene);
    let e = err(&(BASE.to_string() + "\n[bodies.dimer]\njoint = \"rigid\"\n"), &[]);
    assert!(e.contains("bodies.dimer") && e.contains("no particle is a member"), "{e}");
    let e = err(&BASE.replace("density = 1050.0\n", "density = 1050.0\nbody = \"dimmer\"\n"), &[]);
    assert!(e.contains("particles.0.body") && e.contains("no [bodies.dimmer]"), "{e}");
    let e = err(&dimer.replacen("body = \"dimer\"", "body = \"dimer\"\nfixed = true", 1), &[]);
    assert!(e.contains("particles.0.body") && e.contains("remove fixed"), "{e}");
    let e = err(&dimer.replacen("body = \"dimer\"", "body = \"dimer\"\nvelocity = [1.0, 0.0, 0.0]", 1), &[]);
    assert!(e.contains("particles.0.body") && e.contains("bodies.dimer.velocity"), "{e}");
    // a distance-jointed dimer: a frame of five degrees of freedom (none about its line) and two spins,
    // each member spinning at the body's angular velocity to start
    let jointed =
        Scene::parse(&dimer.replace("joint = \"rigid\"", "joint = \"distance\""), "d.toml", &[]).expect("jointed");
    let system = jointed.system();
    assert_eq!(system.kinematics.dofs(), 11);
    assert!((system.state.translational(1) - u1).norm() < 1e-18);
    assert!((system.state.angular(1) - nalgebra::Vector3::new(0.0, 0.0, 0.5)).norm() < 1e-15);
    // the seed's solver: free spheres held by its iteration
    let seed = dimer.replace("joint = \"rigid\"", "joint = \"distance\"\njoint_solver = \"seed\"");
    let seeded = Scene::parse(&seed, "s.toml", &[]).expect("seed solver");
    assert_eq!(seeded.system().kinematics.dofs(), 12);
    assert!(seeded.simulation().rattle.is_some() && jointed.simulation().rattle.is_none());
    let e = err(&dimer.replace("joint = \"rigid\"", "joint = \"rigid\"\njoint_solver = \"seed\""), &[]);
    assert!(e.contains("bodies.dimer.joint_solver") && e.contains("only distance joints"), "{e}");
    let e = err(&seed.replace("\"seed\"", "\"shake\""), &[]);
    assert!(e.contains("bodies.dimer.joint_solver") && e.contains("unknown"), "{e}");
    // a converged own friction: rigid bodies only, no flow
    let own = dimer.replace("joint = \"rigid\"", "joint = \"rigid\"\nfriction = \"converged\"");
    let own_scene = Scene::parse(&own, "o.toml", &[]).expect("converged friction");
    assert!(own_scene.simulation().system.kinematics.bodies().all(|(_, b)| b.own_friction().is_some()));
    let e = err(&own.replace("\"rigid\"", "\"distance\""), &[]);
    assert!(e.contains("bodies.dimer.friction") && e.contains("only a rigid body"), "{e}");
    let e = err(&own.replace("\"converged\"", "\"exact\""), &[]);
    assert!(e.contains("bodies.dimer.friction") && e.contains("unknown"), "{e}");
    let e = err(&(own.clone() + "\n[flow]\nkind = \"uniform\"\nvelocity = [1e-6, 0.0, 0.0]\n"), &[]);
    assert!(e.contains("bodies.dimer.friction") && e.contains("flow"), "{e}");
    let e = err(&dimer.replace("joint = \"rigid\"", "joint = \"glued\""), &[]);
    assert!(e.contains("bodies.dimer.joint") && e.contains("unknown"), "{e}");
}

#[test]
fn collector_flows_read_and_keep_particles_in_the_cell() {
    let happel = |porosity: &str, x: f64| {
        format!(
            "[fluid]\nviscosity = 1e-3\n[integrator]\ndt = 1e-3\nsteps = 1\n[flow]\nkind = \"happel\"\nradius = 1e-4\nporosity = {porosity}\nvelocity = [0.0, 0.0, -1e-4]\n\
             [[particles]]\nposition = [{x:e}, 0.0, 0.0]\nradius = 1e-6\ndensity = 1050.0\n"
        )
    };
    let s = Scene::parse(&happel("0.4", 1.1e-4), "h.toml", &[]).expect("happel");
    let flow = s.system().flow;
    assert_eq!(flow.name(), "happel");
    // the cell radius is a_c / (1 - porosity)^(1/3) = 1.1856 a_c
    let e = err(&happel("0.4", 1.2e-4), &[]);
    assert!(e.contains("particles.0.position") && e.contains("outside Happel's cell"), "{e}");
    let e = err(&happel("0.4", 1.005e-4), &[]);
    assert!(e.contains("particles.0.position") && e.contains("overlapping the collector"), "{e}");
    for bad in ["1.0", "0.0", "-0.2"] {
        let e = err(&happel(bad, 1.1e-4), &[]);
        assert!(e.contains("flow.porosity") && e.contains("between 0 and 1"), "{e}");
    }
    let sphere = happel("0.4", 5e-4).replace("\"happel\"", "\"sphere\"").replace("porosity = 0.4\n", "");
    assert_eq!(Scene::parse(&sphere, "s.toml", &[]).expect("sphere").system().flow.name(), "sphere");
    let e = err(&sphere.replace("velocity = [0.0, 0.0, -1e-4]", "velocity = [0.0, 0.0, 0.0]"), &[]);
    assert!(e.contains("flow.velocity") && e.contains("non-zero"), "{e}");
    let e = err(&sphere.replace("radius = 1e-4\n", ""), &[]);
    assert!(e.contains("flow.radius"), "{e}");
}

/// `[van_der_waals]` reads its keys with their defaults and units, reaches every wall and the collector, and
/// names the key of a bad value.
#[test]
fn van_der_waals_reads_and_checks_its_keys() {
    let text = |extra: &str| {
        format!(
            "[fluid]\nviscosity = 1e-3\n[integrator]\ndt = 1e-3\nsteps = 1\n[flow]\nkind = \"sphere\"\nradius = 1e-4\nvelocity = [0.0, 0.0, -1e-4]\n\
             [[walls]]\npoint = [0, 0, -1e-3]\nnormal = [0, 0, 1]\nhydrodynamic = false\nmaterial = \"glass\"\n\
             [materials.glass]\nyoung = 6e10\npoisson = 0.25\n\
             [van_der_waals]\nhamaker = 1e-20\n{extra}\
             [[particles]]\nposition = [1.1e-4, 0.0, 0.0]\nradius = 1e-6\ndensity = 1050.0\n[[particles]]\nposition = [1.2e-4, 0.0, 0.0]\nradius = 2e-6\ndensity = 1050.0\n"
        )
    };
    let s = Scene::parse(&text(""), "v.toml", &[]).expect("van der Waals");
    let v = s.van_der_waals.as_ref().expect("spec");
    assert_eq!((v.hamaker, v.retardation_wavelength, v.cutoff, v.minimum_gap), (1e-20, 0.0, 8e-6, None));
    let f = s.van_der_waals().expect("force");
    assert_eq!(f.surfaces.len(), 2, "the wall and the collector");
    let s =
        Scene::parse(&text("retardation_wavelength = 1e-7\nminimum_gap = 4e-10\n"), "v.toml", &[]).expect("retarded");
    assert_eq!(s.van_der_waals().expect("force").floor(1e-6, dhd_core::forces::van_der_waals::Partner::Plane), 4e-10);
    for (extra, key) in [
        ("retardation_wavelength = -1e-7\n", "van_der_waals.retardation_wavelength"),
        ("minimum_gap = 0.0\n", "van_der_waals.minimum_gap"),
        ("cutoff = -1.0\n", "van_der_waals.cutoff"),
        ("hamaker_constant = 1.0\n", "hamaker_constant"),
    ] {
        let e = err(&text(extra), &[]);
        assert!(e.contains(key), "{extra}: {e}");
    }
    let e = err(&text("").replace("hamaker = 1e-20", "hamaker = 0.0"), &[]);
    assert!(e.contains("van_der_waals.hamaker") && e.contains("non-zero"), "{e}");
}
