//! Background flows (docs/physics.md §1, §10): a uniform flow only shifts velocities (Galilean
//! invariance) in every model and scheme, and a free sphere in simple shear is carried by the flow and
//! spins at half the vorticity (Jeffery 1922 for a sphere), while the kinetic temperature is measured
//! relative to the flow.

use dhd::integrate::Scheme;
use dhd::scene::Scene;

/// Three unequal Brownian spheres settling close together: every hydrodynamic term is exercised.
fn scene(model: &str, scheme: Scheme, flow: &str, extra: &str) -> Scene {
    // explicit needs dt below 2 tau_min (tau_min = 0.3 tau of the small sphere = 1.7e-8 s)
    let dt = if scheme == Scheme::Explicit { 5e-9 } else { 1e-6 };
    let text = format!(
        "[fluid]\nviscosity = 1e-3\ndensity = 1000\ntemperature = 300\n{extra}\n{flow}\n\
         [gravity]\nacceleration = [0, 0, -9.81]\n\
         [hydrodynamics]\nmodel = \"{model}\"\n\
         [integrator]\nscheme = \"{}\"\ndt = {dt:e}\nsteps = 40\nseed = 7\n\
         [[particles]]\nposition = [0, 0, 0]\nradius = 1e-6\ndensity = 1100\n\
         [[particles]]\nposition = [2.3e-6, 0, 0.4e-6]\nradius = 1.2e-6\ndensity = 1100\n\
         [[particles]]\nposition = [0.5e-6, 2.1e-6, 0]\nradius = 0.8e-6\ndensity = 1100\n",
        scheme.name()
    );
    Scene::parse(&text, "flows", &[]).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_uniform_flow_only_shifts_velocities_in_every_model_and_scheme() {
    let u = [3e-5, -1e-5, 2e-5];
    for model in ["free-draining", "rpy", "rpy+lubrication", "lubrication"] {
        for scheme in Scheme::ALL {
            let still = scene(model, scheme, "", "");
            // the same motion seen from a frame moving at -u: the flow and every initial velocity shifted by u
            let mut moving = scene(
                model,
                scheme,
                &format!("[flow]\nkind = \"uniform\"\nvelocity = [{}, {}, {}]", u[0], u[1], u[2]),
                "",
            );
            moving.particles.iter_mut().for_each(|p| p.velocity = u);
            let (mut a, mut b) = (still.simulation(), moving.simulation());
            for _ in 0..still.integrator.steps {
                a.step().unwrap_or_else(|e| panic!("{model} {scheme}: {e}"));
                b.step().unwrap_or_else(|e| panic!("{model} {scheme}: {e}"));
            }
            let t = b.system.state.time;
            let (sa, sb) = (&a.system.state, &b.system.state);
            // the flow carries every sphere by u t; velocities differ by u. Round-off scale: positions
            // carry |u t| ~ 1e-9 m more than the still run, velocities ~ 1e-5 m/s
            let v_scale = sa.velocity.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-5);
            for i in 0..3 {
                for c in 0..3 {
                    let dx = sb.positions[i][c] - u[c] * t - sa.positions[i][c];
                    assert!(dx.abs() < 1e-19, "{model} {scheme}: particle {i} axis {c}: position off by {dx:e} m");
                    let dv = sb.velocity[6 * i + c] - u[c] - sa.velocity[6 * i + c];
                    assert!(
                        dv.abs() < 1e-9 * v_scale,
                        "{model} {scheme}: particle {i} axis {c}: velocity off by {dv:e}"
                    );
                    let dw = sb.velocity[6 * i + 3 + c] - sa.velocity[6 * i + 3 + c];
                    let w_scale = sa.velocity.iter().skip(3).step_by(6).fold(1.0f64, |m, v| m.max(v.abs()));
                    assert!(dw.abs() < 1e-9 * w_scale, "{model} {scheme}: particle {i} spin off by {dw:e}");
                }
            }
            // kinetic temperature from u - u_inf: the same in both runs
            let (ea, eb) = (a.system.kinetic_energy(), b.system.kinetic_energy());
            assert!((ea.0 - eb.0).abs() <= 1e-8 * ea.0, "{model} {scheme}: kinetic energy {} vs {}", ea.0, eb.0);
        }
    }
}

#[test]
fn fluid_velocity_is_the_short_form_of_a_uniform_flow() {
    let short = scene("rpy", Scheme::DragImplicit, "", "velocity = [1e-5, 0, 0]");
    let long = scene("rpy", Scheme::DragImplicit, "[flow]\nkind = \"uniform\"\nvelocity = [1e-5, 0, 0]", "");
    let (mut a, mut b) = (short.simulation(), long.simulation());
    for _ in 0..10 {
        a.step().expect("step");
        b.step().expect("step");
    }
    assert_eq!(a.system.state, b.system.state);
}

/// A non-Brownian sphere alone in simple shear `u_x = rate y`, released at rest at height y0: after its
/// transient (50 relaxation times, so e^-50 of it is left) it moves with the fluid, `u = rate y0 e_x`,
/// stays at y0, and spins at `Omega_inf = -rate / 2 e_z`, the exact steady motion of a free sphere.
#[test]
fn a_free_sphere_in_shear_moves_with_the_flow_and_spins_at_half_the_vorticity() {
    let (rate, y0, a) = (200.0, 3e-6, 1e-6);
    for model in ["free-draining", "rpy", "rpy+lubrication"] {
        for scheme in Scheme::ALL {
            // tau = 2 rho a^2 / (9 mu) = 2.4e-7 s, tau_r = 0.3 tau
            let dt = if scheme == Scheme::Explicit { 2e-8 } else { 2e-7 };
            let steps = (50.0 * 2.4e-7 / dt) as u64;
            let text = format!(
                "[fluid]\nviscosity = 1e-3\n[flow]\nkind = \"shear\"\nrate = {rate}\n\
                 velocity_direction = [1, 0, 0]\ngradient_direction = [0, 1, 0]\n\
                 [hydrodynamics]\nmodel = \"{model}\"\n[integrator]\nscheme = \"{}\"\ndt = {dt:e}\nsteps = {steps}\n\
                 [[particles]]\nposition = [0, {y0:e}, 0]\nradius = {a:e}\ndensity = 1100\n",
                scheme.name()
            );
            let mut sim = Scene::parse(&text, "shear", &[]).expect("scene").simulation();
            for _ in 0..steps {
                sim.step().unwrap_or_else(|e| panic!("{model} {scheme}: {e}"));
            }
            let s = &sim.system.state;
            let u = rate * y0;
            let w = -0.5 * rate;
            // overdamped has no transient; the inertial ones decay as (1 + dt/tau)^-n or faster
            assert!((s.velocity[0] - u).abs() < 1e-9 * u, "{model} {scheme}: u_x = {:e}, flow {u:e}", s.velocity[0]);
            assert!(s.velocity[1].abs() < 1e-12 * u && s.velocity[2].abs() < 1e-12 * u, "{model} {scheme}");
            assert!(
                (s.velocity[5] - w).abs() < 1e-9 * w.abs(),
                "{model} {scheme}: w_z = {:e}, Omega {w:e}",
                s.velocity[5]
            );
            assert!(
                (s.positions[0].y - y0).abs() < 1e-6 * y0,
                "{model} {scheme}: drifted to y = {:e}",
                s.positions[0].y
            );
            let (et, er) = sim.system.kinetic_energy();
            let e_lab = 0.5 * sim.system.particles[0].mass() * u * u;
            assert!(
                et < 1e-12 * e_lab && er < 1e-12 * e_lab,
                "{model} {scheme}: peculiar kinetic energy {et:e}, {er:e}"
            );
        }
    }
}

#[test]
fn bad_flows_give_one_line_errors() {
    let base = "[fluid]\nviscosity = 1e-3\n[integrator]\ndt = 1e-6\nsteps = 1\n\
                [[particles]]\nposition = [0, 0, 0]\nradius = 1e-6\ndensity = 1000\n";
    for (flow, want) in [
        ("[flow]\nrate = 1", vec!["flow.kind", "missing", "shear"]),
        ("[flow]\nkind = \"poiseuille\"", vec!["flow.kind", "unknown flow"]),
        ("[flow]\nkind = \"shear\"", vec!["flow.rate", "missing", "1/s"]),
        (
            "[flow]\nkind = \"shear\"\nrate = 1\ngradient_direction = [1, 0, 0]",
            vec!["flow.gradient_direction", "orthogonal"],
        ),
        (
            "[flow]\nkind = \"shear\"\nrate = 1\nvelocity_direction = [0, 0, 0]",
            vec!["flow.velocity_direction", "non-zero"],
        ),
        ("[flow]\nkind = \"uniform\"\nvelocity = [1, 0, 0]\nrate = 2", vec!["flow.rate", "unknown"]),
        ("[flow]\nkind = \"uniform\"", vec!["flow.velocity", "missing"]),
    ] {
        let e = Scene::parse(&format!("{base}{flow}\n"), "scene.toml", &[]).expect_err(flow).to_string();
        assert!(!e.contains('\n'), "{e}");
        for w in want {
            assert!(e.contains(w), "`{flow}`: `{e}` lacks `{w}`");
        }
    }
    let both = base.replace("viscosity = 1e-3", "viscosity = 1e-3\nvelocity = [1, 0, 0]");
    let e =
        Scene::parse(&format!("{both}[flow]\nkind = \"uniform\"\nvelocity = [1, 0, 0]\n"), "s", &[]).expect_err("both");
    assert!(e.to_string().contains("both fluid.velocity and a [flow]"), "{e}");
    // a shear scene round-trips through its resolved TOML
    let shear = Scene::parse(&format!("{base}[flow]\nkind = \"shear\"\nrate = 5\n"), "s", &[]).expect("shear");
    assert_eq!(Scene::parse(&shear.to_toml(), "resolved", &[]).expect("resolved"), shear);
}

/// Shear-enhanced diffusion, an exact result for a Brownian sphere in simple shear `u_x = rate y`
/// (overdamped limit; e.g. San Miguel & Sancho 1979): over a time `t`, displacements are Gaussian with
/// `<dy^2> = 2 D t` and `<dx^2> = 2 D t (1 + (rate t)^2 / 3)`, `<dx dy> = rate D t^2`, `D = kT / zeta`.
/// 1000 independent free-draining spheres, `rate t = 5`, `dt / tau = 11` (inertial corrections O(tau / t) = 4e-5);
/// the sample variance of N Gaussian samples has a relative standard error sqrt(2 / N) = 4.5 %: 4 SE.
#[test]
fn brownian_spheres_in_shear_disperse_as_t_cubed() {
    let (rate, a, mu, temp) = (1000.0, 1e-6, 1e-3, 300.0);
    let d = dhd::system::K_B * temp / (6.0 * std::f64::consts::PI * mu * a);
    for scheme in [Scheme::DragImplicit, Scheme::Overdamped, Scheme::Exponential] {
        // tau = 2 rho a^2 / (9 mu) = 2.2e-7 s
        let (dt, steps) = (2.5e-6, 2000u64);
        let text = format!(
            "[fluid]\nviscosity = {mu}\ntemperature = {temp}\n[flow]\nkind = \"shear\"\nrate = {rate}\n\
             [hydrodynamics]\nmodel = \"free-draining\"\n[integrator]\nscheme = \"{}\"\ndt = {dt:e}\nsteps = {steps}\nseed = 3\n\
             [[lattice]]\ncount = [10, 10, 10]\nspacing = 1e-5\nradius = {a:e}\ndensity = 1000\n",
            scheme.name()
        );
        let mut sim = Scene::parse(&text, "shear-diffusion", &[]).expect("scene").simulation();
        let x0 = sim.system.state.positions.clone();
        for _ in 0..steps {
            sim.step().expect("step");
        }
        let t = sim.system.state.time;
        let n = x0.len() as f64;
        let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
        for (x, x0) in sim.system.state.positions.iter().zip(&x0) {
            // the mean drift of each sphere is rate y0 t along x: subtract it
            let (dx, dy) = (x.x - x0.x - rate * x0.y * t, x.y - x0.y);
            sxx += dx * dx / n;
            syy += dy * dy / n;
            sxy += dx * dy / n;
        }
        let (want_xx, want_yy, want_xy) =
            (2.0 * d * t * (1.0 + (rate * t).powi(2) / 3.0), 2.0 * d * t, rate * d * t * t);
        let se = (2.0 / n).sqrt();
        assert!((sxx / want_xx - 1.0).abs() < 4.0 * se, "{scheme}: <dx^2> = {sxx:e}, exact {want_xx:e}");
        assert!((syy / want_yy - 1.0).abs() < 4.0 * se, "{scheme}: <dy^2> = {syy:e}, exact {want_yy:e}");
        // Var(dx dy) = sxx syy + sxy^2 per sample
        let se_xy = ((want_xx * want_yy + want_xy * want_xy) / n).sqrt();
        assert!((sxy - want_xy).abs() < 4.0 * se_xy, "{scheme}: <dx dy> = {sxy:e}, exact {want_xy:e} +- {se_xy:e}");
        eprintln!(
            "{scheme}: <dx^2>/exact = {:.4}, <dy^2>/exact = {:.4}, <dxdy>/exact = {:.4} (rate t = {:.3})",
            sxx / want_xx,
            syy / want_yy,
            sxy / want_xy,
            rate * t
        );
    }
}
