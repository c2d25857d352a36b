//! First steps with the library: a scene from a string, stepped, and a position read back.
//! `cargo run --release --example first_steps` (run by `cargo test` too, from tests/suite/examples.rs).

/// One sphere of radius 1 um and density 2000 kg/m^3 settles in water; with `dt` far above its
/// relaxation time `tau = m / (6 pi mu a)` (0.44 us) it falls at Stokes's velocity from the first step.
pub fn main() {
    let text = r#"
        [fluid]
        viscosity = 1.0e-3      # Pa s
        density = 1000.0        # kg/m^3
        [gravity]
        acceleration = [0, 0, -9.81]
        [integrator]
        dt = 1.0e-4             # s
        steps = 10
        [[particles]]
        position = [0, 0, 0]
        radius = 1.0e-6         # m
        density = 2000.0        # kg/m^3
    "#;
    let scene = dhd::scene::Scene::parse(text, "first_steps.toml", &[]).expect("a valid scene");
    let mut sim = scene.simulation();
    for _ in 0..10 {
        sim.step().expect("a stable step");
    }
    // Stokes: U = 2 (rho_p - rho_f) g a^2 / (9 mu); the lag behind it is U tau, 4e-4 of the distance
    let stokes = 2.0 * (2000.0 - 1000.0) * 9.81 * 1.0e-12 / (9.0 * 1.0e-3);
    let z = sim.system.state.positions[0].z;
    let error = z / (-stokes * 1.0e-3) - 1.0;
    assert!(error.abs() < 1e-3, "z = {z} m, {error:e} from Stokes");
    println!("after 1 ms the sphere is {:.4} um lower: Stokes's velocity to {:.1e}", -z * 1e6, error.abs());
}
