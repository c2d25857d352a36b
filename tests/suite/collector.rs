//! The collector (`[flow] kind = "happel" | "sphere"`, docs/physics.md §10.5) through the whole program: the
//! scene, the hydrodynamics and one drag-implicit step from rest with `dt = 1e10 tau` (velocity `R^-1 Q`),
//! in a collector flow too slow to matter (1e-30 m/s), and contact with `collector_material`.

use dhd::hydro::lubrication::{exact_pair, ScalarCache};
use dhd::hydro::wall::sphere_plane::exact;
use dhd::scene::Scene;
use nalgebra::{Vector3, Vector6};
use std::f64::consts::PI;

const MU: f64 = 1e-3;
const A: f64 = 1e-6;

fn scene(model: &str, ac: f64, x: Vector3<f64>, f: Vector3<f64>, extra: &str) -> String {
    let tau = 2.0 * 1000.0 * A * A / (9.0 * MU);
    format!(
        "[fluid]\nviscosity = {MU:e}\n[hydrodynamics]\nmodel = \"{model}\"\nroughness = 1e-6\n\
         [integrator]\nscheme = \"drag-implicit\"\ndt = {:e}\nsteps = 1\n\
         [flow]\nkind = \"sphere\"\nradius = {ac:e}\nvelocity = [0, 0, -1e-30]\n{extra}\
         [[particles]]\nposition = [{:e}, {:e}, {:e}]\nradius = {A:e}\ndensity = 1000\nforce = [{:e}, {:e}, {:e}]\n",
        1e10 * tau,
        x.x,
        x.y,
        x.z,
        f.x,
        f.y,
        f.z
    )
}

fn response(model: &str, ac: f64, x: Vector3<f64>, f: Vector3<f64>) -> Vector6<f64> {
    let mut sim = Scene::parse(&scene(model, ac, x, f, ""), "collector", &[]).expect("scene").simulation();
    sim.step().expect("step");
    Vector6::from_column_slice(&sim.system.state.velocity[0..6])
}

/// A sphere next to a collector four times its size moves with the exact two-sphere resistance of a
/// sphere beside a fixed one (Jeffrey & Onishi, §3): the 11 block of the pair's, its velocity `R_11^-1 F`
/// to the table's 1e-7 and the step's 1e-10.
#[test]
fn a_sphere_beside_a_collector_has_the_exact_two_sphere_resistance() {
    let ac = 4.0 * A;
    let dir = Vector3::new(0.2, -0.3, 0.9).normalize();
    let f = Vector3::new(1e-12, -0.4e-12, 2e-12);
    let cache = ScalarCache::default();
    for gap in [1e-3, 0.05, 0.8, 3.0] {
        let x = dir * (ac + A * (1.0 + gap));
        let got = response("rpy+lubrication", ac, x, f);
        let r = exact_pair(&cache, A, ac, &x, 2.0 * gap * A / (A + ac), MU).fixed_view::<6, 6>(0, 0).into_owned();
        let want = r.try_inverse().expect("positive definite") * Vector6::new(f.x, f.y, f.z, 0.0, 0.0, 0.0);
        let err = (got - want).abs().max() / want.abs().max();
        assert!(err < 1e-6, "gap {gap}: {got} vs {want} (relative {err:e})");
    }
}

/// A particle a thousandth of the collector's size approaching it is slowed as by a plane wall (Brenner),
/// to the curvature's `O(a / a_c)`; with `rpy` it hardly feels the collector (the RPY pair's reflection,
/// below 1 % at a gap of a tenth of its radius); with `free-draining` not at all.
#[test]
fn a_small_particle_approaching_a_large_collector_is_slowed_as_by_a_wall() {
    let ac = 1000.0 * A;
    let f = 1e-12;
    for gap in [1e-2, 0.1, 1.0] {
        let x = Vector3::new(0.0, 0.0, ac + A * (1.0 + gap));
        let free = f / (6.0 * PI * MU * A);
        let got = -response("rpy+lubrication", ac, x, Vector3::new(0.0, 0.0, -f))[2];
        let want = free / exact(gap).xa;
        assert!((got / want - 1.0).abs() < 3e-3, "gap {gap}: {got:e} vs Brenner's {want:e}");
        let rpy = -response("rpy", ac, x, Vector3::new(0.0, 0.0, -f))[2];
        assert!(rpy < free && rpy > 0.99 * free, "gap {gap}: rpy {rpy:e} of {free:e}");
        let fd = -response("free-draining", ac, x, Vector3::new(0.0, 0.0, -f))[2];
        assert!((fd / free - 1.0).abs() < 1e-9, "gap {gap}: free-draining {fd:e}");
    }
}

/// With `collector_material` the particle rests on the collector: pushed onto it for 2 ms it stops at the Hertz overlap of its push (`(3 F / (4 E* sqrt(R)))^(2/3)` = 36 nm for this soft
/// material), not inside the collector.
#[test]
fn a_particle_pushed_onto_the_collector_rests_on_it() {
    let ac = 20.0 * A;
    let materials = "collector_material = \"glass\"\n[materials.glass]\nyoung = 1e5\npoisson = 0.25\n";
    let text =
        scene("rpy+lubrication", ac, Vector3::new(0.0, 0.0, ac + 1.05 * A), Vector3::new(0.0, 0.0, -1e-9), materials)
            .replace("radius = 1e-6\ndensity = 1000\n", "radius = 1e-6\ndensity = 1000\nmaterial = \"glass\"\n")
            .replace("scheme = \"drag-implicit\"\ndt = ", "scheme = \"drag-implicit\"\ndt = 1e-5\n#")
            .replace("steps = 1", "steps = 200")
            // a roughness of 1e-2 radii lets the lubricated sphere reach contact within the run
            .replace("roughness = 1e-6", "roughness = 1e-2");
    let mut sim = Scene::parse(&text, "collector", &[]).expect("scene").simulation();
    for _ in 0..200 {
        sim.step().expect("step");
    }
    let gap = sim.system.state.positions[0].norm() - ac - A;
    let e_star = 1e5 / (2.0 * (1.0 - 0.25f64.powi(2)));
    let hertz = (3.0 * 1e-9 / (4.0 * e_star * (A * ac / (A + ac)).sqrt())).powf(2.0 / 3.0);
    assert!((gap + hertz).abs() < 1e-3 * hertz, "gap {gap:e} m, Hertz overlap {hertz:e} m");
}

/// A collector material that is not defined is a one-line error naming the key and the known materials.
#[test]
fn an_unknown_collector_material_is_an_error() {
    let text = scene(
        "rpy",
        5.0 * A,
        Vector3::new(0.0, 0.0, 8.0 * A),
        Vector3::zeros(),
        "collector_material = \"glas\"\n[materials.glass]\nyoung = 6e10\npoisson = 0.25\n",
    );
    let e = Scene::parse(&text, "collector", &[]).expect_err("an error").to_string();
    assert!(e.contains("flow.collector_material") && e.contains("glass"), "{e}");
}

/// A free particle a thousandth of the collector's size near its equator in Stokes flow past it: the flow is
/// a shear along the surface there, and the particle lags the flow at its centre as a sphere in a shear along
/// a plane wall does (Goldman, Cox & Brenner 1967b: `V = R^-1 (F_held, T_held)` from their table and the
/// exact sphere-plane resistance), to the table's 4e-3 and the curvature's `O(a / a_c)` (3e-3 at 1000).
/// Without the strain coupling it would move with the flow at its centre (ratio 1).
#[test]
fn a_particle_near_the_collector_lags_the_flow_as_near_a_wall() {
    use dhd::hydro::wall::near::exact_resistance;
    let (ac, u0) = (1e3 * A, 1e-3);
    for &(ha, f_star, t_star) in &dhd::hydro::wall::shear::GOLDMAN_COX_BRENNER[3..6] {
        let x = Vector3::new(ac + A * ha, 0.0, 0.0);
        let tau = 2.0 * 1000.0 * A * A / (9.0 * MU);
        let text = format!(
            "[fluid]\nviscosity = {MU:e}\n[hydrodynamics]\nmodel = \"rpy+lubrication\"\nroughness = 1e-6\n\
             [integrator]\nscheme = \"drag-implicit\"\ndt = {:e}\nsteps = 1\n\
             [flow]\nkind = \"sphere\"\nradius = {ac:e}\nvelocity = [0, 0, {:e}]\n\
             [[particles]]\nposition = [{:e}, 0, 0]\nradius = {A:e}\ndensity = 1000\n",
            1e10 * tau,
            -u0,
            x.x
        );
        let mut sim = Scene::parse(&text, "collector shear", &[]).expect("scene").simulation();
        sim.step().expect("step");
        let got = sim.system.state.velocity[2];
        // Stokes flow past a sphere at its equator: u = B(r) U, B = 1 - 3/(4 r) - 1/(4 r^3)
        let r = x.x / ac;
        let flow = -u0 * (1.0 - 0.75 / r - 0.25 / r.powi(3));
        let s = exact_resistance(&exact(ha - 1.0), 1.0, 1.0);
        let held = Vector6::new(6.0 * PI * ha * f_star, 0.0, 0.0, 0.0, 4.0 * PI * t_star, 0.0);
        let lag = (s.try_inverse().expect("positive definite") * held)[0] / ha;
        assert!((got / flow - lag).abs() < 7e-3, "h = {ha} a: V / u_inf = {} vs the wall's {lag}", got / flow);
        assert!(lag < 0.95, "the check discriminates: {lag}");
    }
}
