//! Hydrodynamic walls (`[[walls]] hydrodynamic = true`, docs/physics.md §10) through the whole program: a
//! scene, the hydrodynamics and one drag-implicit step from rest with `dt = 1e10 tau`, so that the velocity
//! is `R^-1 Q (1 - O(1e-10))`.

use dhd::hydro::wall::near::exact_resistance;
use dhd::hydro::wall::shear::GOLDMAN_COX_BRENNER;
use dhd::hydro::wall::sphere_plane::exact;
use dhd::scene::Scene;
use nalgebra::{Matrix6, Vector3, Vector6};
use std::f64::consts::PI;

const MU: f64 = 1e-3;
const A: f64 = 1e-6;

/// Velocity and spin of one sphere at height `h` above a floor under force `f` and torque `t`.
fn response(model: &str, h: f64, f: Vector3<f64>, t: Vector3<f64>) -> Vector6<f64> {
    let tau = 2.0 * 1000.0 * A * A / (9.0 * MU);
    let text = format!(
        "[fluid]\nviscosity = {MU:e}\n[hydrodynamics]\nmodel = \"{model}\"\nroughness = 1e-6\n\
         [integrator]\nscheme = \"drag-implicit\"\ndt = {:e}\nsteps = 1\n\
         [[walls]]\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nhydrodynamic = true\n\
         [[particles]]\nposition = [0, 0, {h:e}]\nradius = {A:e}\ndensity = 1000\nforce = [{:e}, {:e}, {:e}]\n\
         torque = [{:e}, {:e}, {:e}]\n",
        1e10 * tau,
        f.x,
        f.y,
        f.z,
        t.x,
        t.y,
        t.z
    );
    let mut sim = Scene::parse(&text, "wall", &[]).expect("scene").simulation();
    sim.step().expect("step");
    Vector6::from_column_slice(&sim.system.state.velocity[0..6])
}

/// With `rpy+lubrication` a sphere alone above a wall moves with the exact sphere-plane resistance
/// (Brenner; O'Neill; Dean & O'Neill; Jeffery): the far field plus the one-body correction is
/// `R_exact` by construction. Tolerance: the table's 1e-9 and the step's 1e-10.
#[test]
fn a_sphere_near_a_wall_moves_with_the_exact_resistance() {
    let (f, t) = (Vector3::new(1e-12, -0.4e-12, 2e-12), Vector3::new(0.3e-18, 1e-18, -0.5e-18));
    for xi in [1e-3, 0.03, 0.5, 2.0] {
        let got = response("rpy+lubrication", A * (1.0 + xi), f, t);
        let r: Matrix6<f64> = exact_resistance(&exact(xi), A, MU);
        let want = r.try_inverse().expect("positive definite") * Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z);
        let err = (got - want).abs().max() / want.abs().max();
        assert!(err < 1e-8, "xi {xi}: {got} vs {want} (relative {err:e})");
    }
}

/// With `rpy` alone the sphere has the Rotne-Prager-Blake self mobility (Swan & Brady 2007): normal
/// `(1 - 9/8 x + 1/2 x^3 - 1/8 x^5) / (6 pi mu a)`, parallel `(1 - 9/16 x + 1/8 x^3 - 1/16 x^5)` (no
/// torque, so the coupling only spins it: `W_y = (3/32) x^4 F_x / (6 pi mu a^2)`).
#[test]
fn with_rpy_a_sphere_has_the_rotne_prager_blake_mobility() {
    for h in [1.05 * A, 2.0 * A, 6.0 * A] {
        let x = A / h;
        let f = 1e-12;
        let normal = response("rpy", h, Vector3::new(0.0, 0.0, f), Vector3::zeros());
        let parallel = response("rpy", h, Vector3::new(f, 0.0, 0.0), Vector3::zeros());
        let t = f / (6.0 * PI * MU * A);
        let close = |got: f64, want: f64| assert!((got - want).abs() < 1e-9 * t, "h {h:e}: {got:e} vs {want:e}");
        close(normal[2], t * (1.0 - 9.0 / 8.0 * x + x.powi(3) / 2.0 - x.powi(5) / 8.0));
        close(parallel[0], t * (1.0 - 9.0 / 16.0 * x + x.powi(3) / 8.0 - x.powi(5) / 16.0));
        close(A * parallel[4], t * 3.0 / 32.0 * x.powi(4));
    }
}

/// Velocity and spin of a free sphere (no force, no torque, no gravity) at height `h` above a floor in the shear
/// `u = rate z e_x`, after one drag-implicit step from rest with `dt = 1e10 tau`.
fn in_shear(model: &str, h: f64, rate: f64) -> Vector6<f64> {
    let tau = 2.0 * 1000.0 * A * A / (9.0 * MU);
    let text = format!(
        "[fluid]\nviscosity = {MU:e}\n[hydrodynamics]\nmodel = \"{model}\"\nroughness = 1e-6\n\
         [flow]\nkind = \"shear\"\nrate = {rate}\nvelocity_direction = [1, 0, 0]\ngradient_direction = [0, 0, 1]\n\
         [integrator]\nscheme = \"drag-implicit\"\ndt = {:e}\nsteps = 1\n\
         [[walls]]\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nhydrodynamic = true\n\
         [[particles]]\nposition = [0, 0, {h:e}]\nradius = {A:e}\ndensity = 1000\n",
        1e10 * tau
    );
    let mut sim = Scene::parse(&text, "wall shear", &[]).expect("scene").simulation();
    sim.step().expect("step");
    Vector6::from_column_slice(&sim.system.state.velocity[0..6])
}

/// A free sphere in a shear along a wall lags the flow at its centre and spins slower than the flow's
/// rotation (Goldman, Cox & Brenner 1967b): with `rpy+lubrication` its motion is the exact resistance's
/// answer to their held force and torque, `V = R^-1 (F_held, T_held)`, to the program's table of `F*` and
/// `T*` (its stated accuracy, 1e-3 and 3.5e-3, carried through `R^-1`: below 4e-3 of `gamma h` and
/// `gamma / 2`). With `rpy` alone (no near field) it moves with the flow at its centre.
#[test]
fn a_free_sphere_in_wall_shear_moves_as_goldman_cox_and_brenner_say() {
    let rate = 100.0;
    // Goldman, Cox & Brenner's table from 3.76 a to 1.0032 a
    for &(ha, f_star, t_star) in &GOLDMAN_COX_BRENNER[1..8] {
        let h = ha * A;
        let got = in_shear("rpy+lubrication", h, rate);
        let r: Matrix6<f64> = exact_resistance(&exact(ha - 1.0), A, MU);
        let held = Vector6::new(
            6.0 * PI * MU * A * h * rate * f_star,
            0.0,
            0.0,
            0.0,
            4.0 * PI * MU * A.powi(3) * rate * t_star,
            0.0,
        );
        let want = r.try_inverse().expect("positive definite") * held;
        let (u, w) = (rate * h, rate / 2.0);
        assert!((got[0] - want[0]).abs() < 4e-3 * u, "h = {ha} a: U = {:e} vs {:e}", got[0], want[0]);
        assert!((got[4] - want[4]).abs() < 4e-3 * w, "h = {ha} a: W = {:e} vs {:e}", got[4], want[4]);
        assert!(got[0] < u && got[4] < w, "h = {ha} a: it lags");
        for (k, scale) in [(1, u), (2, u), (3, w), (5, w)] {
            assert!(got[k].abs() < 1e-9 * scale, "h = {ha} a: component {k} = {:e}", got[k]);
        }
        let rpy = in_shear("rpy", h, rate);
        assert!((rpy[0] - u).abs() < 1e-9 * u && (rpy[4] - w).abs() < 1e-9 * w, "rpy at h = {ha} a: {rpy}");
    }
}

/// The flow must vanish on a hydrodynamic wall: a shear whose zero plane it is.
#[test]
fn a_shear_must_vanish_on_the_wall() {
    let text = "[fluid]\nviscosity = 1e-3\n[hydrodynamics]\nmodel = \"rpy\"\n\
                [flow]\nkind = \"shear\"\nrate = 1\nvelocity_direction = [1, 0, 0]\ngradient_direction = [0, 0, 1]\n\
                [integrator]\ndt = 1e-6\nsteps = 1\n\
                [[walls]]\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nhydrodynamic = true\n\
                [[particles]]\nposition = [0, 0, 2e-6]\nradius = 1e-6\ndensity = 1000\n";
    assert!(Scene::parse(text, "ok.toml", &[]).is_ok());
    for bad in [
        text.replace("gradient_direction = [0, 0, 1]", "gradient_direction = [0, 1, 0]"),
        text.replace("gradient_direction = [0, 0, 1]\n", "gradient_direction = [0, 0, 1]\norigin = [0, 0, 1e-6]\n"),
    ] {
        let e = Scene::parse(&bad, "bad.toml", &[]).expect_err("must fail").to_string();
        assert!(e.contains("flow.origin") && e.contains("walls.0"), "{e}");
        assert_eq!(e.lines().count(), 1, "{e}");
    }
    // nor does a uniform flow, in either form
    let shear = "kind = \"shear\"\nrate = 1\nvelocity_direction = [1, 0, 0]\ngradient_direction = [0, 0, 1]\n";
    for (bad, key) in [
        (text.replace(shear, "kind = \"uniform\"\nvelocity = [1e-6, 0, 0]\n"), "flow.velocity"),
        (
            text.replace(&format!("[flow]\n{shear}"), "")
                .replace("viscosity = 1e-3\n", "viscosity = 1e-3\nvelocity = [1e-6, 0, 0]\n"),
            "fluid.velocity",
        ),
    ] {
        let e = Scene::parse(&bad, "bad.toml", &[]).expect_err("must fail").to_string();
        assert!(e.contains(key) && e.contains("walls.0"), "{e}");
        assert_eq!(e.lines().count(), 1, "{e}");
    }
}

/// A wall needs a material or `hydrodynamic = true`, and only `rpy` and `rpy+lubrication` see walls.
#[test]
fn wall_errors_name_the_key() {
    let base = "[fluid]\nviscosity = 1e-3\n[integrator]\ndt = 1e-6\nsteps = 1\n\
                [[particles]]\nposition = [0, 0, 2e-6]\nradius = 1e-6\ndensity = 1000\n";
    let cases = [
        ("[[walls]]\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n", vec!["walls.0.material", "hydrodynamic = true"]),
        (
            "[hydrodynamics]\nmodel = \"free-draining\"\n[[walls]]\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nhydrodynamic = true\n",
            vec!["walls.0.hydrodynamic", "free-draining", "rpy+lubrication"],
        ),
    ];
    for (extra, words) in cases {
        let e = Scene::parse(&format!("{base}{extra}"), "wall.toml", &[]).expect_err("must fail").to_string();
        for w in words {
            assert!(e.contains(w), "error {e:?} lacks {w:?}");
        }
        assert_eq!(e.lines().count(), 1, "{e}");
    }
}

/// The mobility near a wall depends on the height, so a Brownian scene needs the drift `kT div M`: the
/// hydrodynamics says so for `rpy` (whose free-space far field is divergence-free).
#[test]
fn a_wall_makes_the_mobility_diverge() {
    let text = "[fluid]\nviscosity = 1e-3\ntemperature = 300\n[hydrodynamics]\nmodel = \"rpy\"\n\
                [integrator]\nscheme = \"overdamped\"\ndt = 1e-4\nsteps = 1\n\
                [[walls]]\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nhydrodynamic = true\n\
                [[particles]]\nposition = [0, 0, 2e-6]\nradius = 1e-6\ndensity = 1000\n";
    let sim = Scene::parse(text, "wall", &[]).expect("scene").simulation();
    assert!(sim.hydro.has_divergence());
    let walls = text.find("[[walls]]").expect("walls");
    let bulk = format!("{}{}", &text[..walls], &text[text.find("[[particles]]").expect("particles")..]);
    let sim = Scene::parse(&bulk, "bulk", &[]).expect("scene").simulation();
    assert!(!sim.hydro.has_divergence(), "free-space rpy is divergence-free");
}

/// `[double_layer]`: the Debye length of 1 mM of a 1:1 salt at 25 C is 9.61 nm (`0.304 nm / sqrt(I / M)`),
/// and bad input names the key.
#[test]
fn double_layer_keys() {
    let base = "[fluid]\nviscosity = 1e-3\ntemperature = 298.15\n[integrator]\ndt = 1e-6\nsteps = 1\n\
                [materials.s]\nyoung = 1e9\npoisson = 0.3\nsurface_potential = -0.05\n\
                [[particles]]\nposition = [0, 0, 2e-6]\nradius = 1e-6\ndensity = 1000\nmaterial = \"s\"\n";
    let sc = Scene::parse(&format!("{base}[double_layer]\nionic_strength = 1.0\n"), "dl.toml", &[]).expect("scene");
    let l = sc.double_layer.as_ref().expect("double layer").debye_length;
    assert!((l / 9.61e-9 - 1.0).abs() < 2e-3, "{l:e}");
    let cases = [
        ("[double_layer]\n", vec!["double_layer.debye_length", "ionic_strength"]),
        (
            "[double_layer]\ndebye_length = 1e-8\nionic_strength = 1.0\n",
            vec!["double_layer.ionic_strength", "not both"],
        ),
        ("[double_layer]\ndebye_length = -1e-8\n", vec!["double_layer.debye_length"]),
        (
            "[double_layer]\ndebye_length = 1e-8\nmodel = \"constant\"\n",
            vec!["double_layer.model", "constant_potential"],
        ),
    ];
    for (extra, words) in cases {
        let e = Scene::parse(&format!("{base}{extra}"), "dl.toml", &[]).expect_err("must fail").to_string();
        for w in words {
            assert!(e.contains(w), "error {e:?} lacks {w:?}");
        }
        assert_eq!(e.lines().count(), 1, "{e}");
    }
    let sc = Scene::parse(
        &format!("{base}[double_layer]\ndebye_length = 1e-8\nmodel = \"constant_potential\"\n"),
        "dl.toml",
        &[],
    )
    .expect("constant potential");
    let force = sc.double_layer().expect("force");
    assert_eq!(force.model, dhd::forces::double_layer::Potential::Constant);
    let uncharged = base.replace("surface_potential = -0.05\n", "");
    let e = Scene::parse(&format!("{uncharged}[double_layer]\ndebye_length = 1e-8\n"), "dl.toml", &[])
        .expect_err("no charge")
        .to_string();
    assert!(e.contains("surface_potential"), "{e}");
}

/// `dhd check` warns of Brownian spheres at a bare hydrodynamic wall with the exact near field (they can be
/// stepped through it, docs/physics.md §10.3), and not once a double layer holds them off.
#[test]
fn check_warns_of_a_bare_wall() {
    let text = "[fluid]\nviscosity = 1e-3\ntemperature = 300\n[hydrodynamics]\nmodel = \"rpy+lubrication\"\n\
                [integrator]\nscheme = \"overdamped\"\ndt = 1e-3\nsteps = 1\n\
                [[walls]]\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nhydrodynamic = true\n\
                [[particles]]\nposition = [0, 0, 2e-6]\nradius = 1e-6\ndensity = 1100\n";
    let warned = |t: &str| {
        let sc = Scene::parse(t, "bare.toml", &[]).expect("scene");
        dhd::runner::plan(&sc).iter().any(|l| l.starts_with("warning: Brownian spheres at a hydrodynamic wall"))
    };
    assert!(warned(text));
    let charged = text
        .replace("hydrodynamic = true\n", "hydrodynamic = true\nmaterial = \"s\"\n")
        .replace("density = 1100\n", "density = 1100\nmaterial = \"s\"\n")
        + "[double_layer]\ndebye_length = 1e-8\n[materials.s]\nyoung = 1e9\npoisson = 0.3\nsurface_potential = -0.05\n";
    assert!(!warned(&charged));
}

/// An overdamped sphere driven onto a contact wall within its first step is sub-stepped into contact as in
/// later steps (the state's velocity, the last step's mean, is zero before the first: the scheme predicts it
/// from the forces). Without that the first step carries it 0.23 um (240 Hertz overlaps of its weight) into
/// the wall.
#[test]
fn an_overdamped_first_step_is_sub_stepped_into_contact() {
    let text = "[fluid]\nviscosity = 1e-3\ndensity = 1000\n[gravity]\nacceleration = [0, 0, -9.81]\n\
                [hydrodynamics]\nmodel = \"free-draining\"\n[integrator]\nscheme = \"overdamped\"\ndt = 1e-3\nsteps = 1\n\
                [materials.soft]\nyoung = 1e6\npoisson = 0.3\n\
                [[walls]]\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nmaterial = \"soft\"\n\
                [[particles]]\nposition = [0, 0, 1.01e-5]\nradius = 1e-5\ndensity = 2500\nmaterial = \"soft\"\n";
    let mut sim = Scene::parse(text, "first step", &[]).expect("scene").simulation();
    sim.step().expect("step");
    let overlap = 1e-5 - sim.system.state.positions[0].z;
    // Hertz: the buoyant weight 6.2e-11 N on E* = 5.5e5 Pa, R = a: 1e-9 m
    let (w, e_star, r): (f64, f64, f64) = (4.0 / 3.0 * PI * 1e-15 * 1500.0 * 9.81, 1e6 / (1.0 - 0.09) / 2.0, 1e-5);
    let hertz = (3.0 * w / (4.0 * e_star * r.sqrt())).powf(2.0 / 3.0);
    assert!(sim.substeps > 100, "{} sub-steps", sim.substeps);
    assert!(overlap < 3.0 * hertz, "overlap {overlap:e} against Hertz's {hertz:e}");
}
