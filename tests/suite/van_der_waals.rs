//! Van der Waals attraction (docs/physics.md §11.2) through the whole program: two equal spheres without
//! hydrodynamic interactions drawn together from a gap of 100 nm reach each gap at the time the law
//! integrated gives, `t(h) = int_h^h0 6 pi mu a / (2 |F(g)|) dg` (each sphere moves at `F / (6 pi mu a)`).

use dhd::forces::van_der_waals::Partner;
use dhd::scene::Scene;
use std::f64::consts::PI;

const A: f64 = 1e-6;
const MU: f64 = 1e-3;

#[test]
fn two_spheres_close_at_the_rate_of_the_hamaker_force() {
    let (h0, dt) = (1e-7, 1e-6);
    let text = format!(
        "[fluid]\nviscosity = {MU:e}\n[hydrodynamics]\nmodel = \"free-draining\"\n\
         [integrator]\nscheme = \"overdamped\"\ndt = {dt:e}\nsteps = 100000\n[van_der_waals]\nhamaker = 1e-20\n\
         [[particles]]\nposition = [0, 0, 0]\nradius = {A:e}\ndensity = 1000\n\
         [[particles]]\nposition = [{:e}, 0, 0]\nradius = {A:e}\ndensity = 1000\n",
        2.0 * A + h0
    );
    let scene = Scene::parse(&text, "vdw", &[]).expect("scene");
    let law = scene.van_der_waals().expect("force");
    let zeta = 6.0 * PI * MU * A;
    // Simpson's rule in ln g (the integrand is smooth there), 2000 intervals: error far below 1e-9
    let time_to = |h: f64| {
        let (u0, u1, n) = (h.ln(), h0.ln(), 2000);
        let du = (u1 - u0) / n as f64;
        let f = |u: f64| {
            let g = u.exp();
            g * zeta / (2.0 * law.law(A, Partner::Sphere(A), g).1.abs())
        };
        (0..=n)
            .map(|k| f(u0 + k as f64 * du) * if k == 0 || k == n { 1.0 } else { 2.0 + 2.0 * (k % 2) as f64 })
            .sum::<f64>()
            * du
            / 3.0
    };
    let mut sim = scene.simulation();
    let gap = |sim: &dhd::simulation::Simulation| {
        (sim.system.state.positions[1] - sim.system.state.positions[0]).norm() - 2.0 * A
    };
    for target in [5e-8, 3e-8, 2e-8] {
        let (mut before, mut t_before) = (gap(&sim), sim.system.state.time);
        while gap(&sim) > target {
            assert!(sim.system.state.step < 1_000_000, "the spheres do not close");
            before = gap(&sim);
            t_before = sim.system.state.time;
            sim.step().expect("step");
        }
        let after = gap(&sim);
        let t = t_before + (sim.system.state.time - t_before) * (before - target) / (before - after);
        let want = time_to(target);
        // Euler's first-order error: below the last step's relative change of the gap (1.1 % at 20 nm)
        let step_change = (before - after) / target;
        assert!(
            (t / want - 1.0).abs() < step_change,
            "gap {target:e}: {t} s vs {want} s (step change {step_change:e})"
        );
    }
}
