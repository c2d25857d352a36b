//! Two spheres against an independent solution: Wilson's Lamb's-solution values (tests/data/lamb_two_spheres.txt)
//! of the velocities, angular velocities and stresslets of two spheres (radius ratios 1 and 10, gaps 0.1 and 1.9
//! mean radii) pushed, twisted or held in a straining flow. `rpy+lubrication` is exact for two spheres at the
//! force-torque level; `stokesian` is exact for the pair's relative motions and has the far field's friction for
//! its rigid motions (docs/physics.md §2.3), and its strain coupling and stresslets are checked here too.

use dhd::flow::Flow;
use dhd::hydro::stresslet::{to_tensor, to_vector};
use dhd::hydro::{Hydrodynamics, Model};
use dhd::system::{Fluid, Particle, System};
use nalgebra::{Matrix3, Vector3};
use std::sync::Arc;

/// A pure straining flow `u = E x`.
#[derive(Debug)]
struct Strain(Matrix3<f64>);

impl Flow for Strain {
    fn name(&self) -> &'static str {
        "strain"
    }
    fn velocity(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.0 * x
    }
    fn angular_velocity(&self, _x: &Vector3<f64>) -> Vector3<f64> {
        Vector3::zeros()
    }
    fn strain_rate(&self, _x: &Vector3<f64>) -> Matrix3<f64> {
        self.0
    }
}

struct Row {
    radii: [f64; 2],
    s_dash: f64,
    case: String,
    /// U - U_inf, Omega - Omega_inf of spheres 1 and 2 (12), then the two stresslets as tensors.
    velocities: [f64; 12],
    stresslets: [Matrix3<f64>; 2],
}

fn rows() -> Vec<Row> {
    let text = std::fs::read_to_string("tests/data/lamb_two_spheres.txt").expect("data file");
    let (cp, cm) = ((3f64.sqrt() + 3.0) / 6.0, (3f64.sqrt() - 3.0) / 6.0);
    let uncondense = |c: &[f64]| {
        let (xx, yy) = (cp * c[0] + cm * c[2], cm * c[0] + cp * c[2]);
        let r2 = std::f64::consts::SQRT_2;
        let (xy, xz, yz) = (c[1] / r2, c[3] / r2, c[4] / r2);
        Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, -xx - yy)
    };
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim_start().starts_with("r1"))
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            let v: Vec<f64> = w.iter().skip(4).map(|x| x.parse().expect("number")).collect();
            Row {
                radii: [w[0].parse().expect("r1"), w[1].parse().expect("r2")],
                s_dash: w[2].parse().expect("s'"),
                case: w[3].to_string(),
                // the file orders U1, U2, Omega1, Omega2
                velocities: std::array::from_fn(|k| v[[0, 1, 2, 6, 7, 8, 3, 4, 5, 9, 10, 11][k]]),
                // the file's stresslets are those the spheres exert on the fluid (see its header)
                stresslets: [-uncondense(&v[12..17]), -uncondense(&v[17..22])],
            }
        })
        .collect()
}

/// The row's problem: the external forces and torques (12) and the two spheres in the row's flow.
fn problem(row: &Row) -> ([f64; 12], System) {
    let [a1, a2] = row.radii;
    let s = row.s_dash * 0.5 * (a1 + a2);
    let fluid = Fluid { viscosity: 1.0, density: 0.0, temperature: 0.0 };
    let spheres = vec![Particle::sphere(a1, 1.0), Particle::sphere(a2, 1.0)];
    let mut system = System::at_rest(fluid, spheres, vec![Vector3::zeros(), Vector3::new(s, 0.0, 0.0)]);
    let mut f = [0.0; 12];
    let unit = |k: usize| {
        Matrix3::from_fn(|i, j| if (i, j) == (k / 3, k % 3) || (i, j) == (k % 3, k / 3) { 1.0 } else { 0.0 })
    };
    match row.case.as_str() {
        "F11" => f[0] = 1.0,
        "F12" => f[1] = 1.0,
        "F21" => f[6] = 1.0,
        "F22" => f[7] = 1.0,
        "T11" => f[3] = 1.0,
        "T12" => f[4] = 1.0,
        "T21" => f[9] = 1.0,
        "T22" => f[10] = 1.0,
        // the file's E is the spheres' rate of strain relative to the fluid, -E_inf (see its header)
        "E1" => system.flow = Arc::new(Strain(-Matrix3::from_diagonal(&Vector3::new(1.0, -0.5, -0.5)))),
        "E3" => system.flow = Arc::new(Strain(-unit(5))),
        "E4" => system.flow = Arc::new(Strain(-unit(1))),
        c => panic!("unknown case {c}"),
    }
    (f, system)
}

/// dhd's `U - U_inf`, `Omega - Omega_inf` (12) and stresslets of the row's problem with `model`.
fn solve(row: &Row, model: Model) -> ([f64; 12], Option<[Matrix3<f64>; 2]>) {
    let (mut f, mut system) = problem(row);
    let mut h = Hydrodynamics::new(model, &system, true, Default::default());
    h.update(&system).expect("positive definite");
    h.add_strain_force(&mut f);
    h.solve_resistance(&mut f);
    let mut u = vec![0.0; 12];
    dhd::flow::fill(&*system.flow, &system.state.positions, &mut u);
    for k in 0..12 {
        system.state.velocity[k] = u[k] + f[k];
    }
    let mut st = [0.0; 10];
    let stresslets = h.stresslets(&system, &mut st).then(|| [to_tensor(&st[..5]), to_tensor(&st[5..])]);
    (f, stresslets)
}

/// Largest difference over the largest reference value (or over `floor` where the reference vanishes by
/// symmetry: no stresslet for a twist about the line of centres, no motion in a strain about it).
fn error(got: &[f64], want: &[f64], floor: f64) -> f64 {
    let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(floor);
    got.iter().zip(want).map(|(g, w)| (g - w).abs()).fold(0.0, f64::max) / scale
}

fn label(row: &Row) -> String {
    format!("{} radii {:?} s' = {}", row.case, row.radii, row.s_dash)
}

/// The worst of `f` over `rows`, with where it occurs.
fn worst<'a>(rows: impl Iterator<Item = &'a Row>, f: impl Fn(&Row) -> f64) -> (f64, String) {
    rows.map(|r| (f(r), label(r))).fold((0.0, String::new()), |w, x| if x.0 > w.0 { x } else { w })
}

/// The twelve strain scalars in the exact pair's stresslet rows (`G`, `H`, `M`): with Lamb's velocities they
/// give Lamb's stresslets, for equal spheres and a size ratio of 10, at gaps of 0.1 and 1.9 mean radii.
#[test]
fn the_exact_pair_gives_lambs_stresslets_from_lambs_velocities() {
    use dhd::hydro::lubrication::ScalarCache;
    use dhd::hydro::strain_pair::exact_pair_fts;
    use nalgebra::SMatrix;
    let cache = ScalarCache::default();
    let rows = rows();
    let (e, at) = worst(rows.iter(), |row| {
        let [a1, a2] = row.radii;
        let rij = Vector3::new(-row.s_dash * 0.5 * (a1 + a2), 0.0, 0.0);
        let m = exact_pair_fts(&cache, a1, a2, &rij, row.s_dash - 2.0, 1.0);
        let (_, system) = problem(row);
        let ev = to_vector(&system.flow.strain_rate(&Vector3::zeros()));
        let e2 = SMatrix::<f64, 10, 1>::from_iterator(ev.iter().chain(ev.iter()).copied());
        let v = SMatrix::<f64, 12, 1>::from_column_slice(&row.velocities);
        let s = m.fixed_view::<10, 10>(12, 12) * e2 - m.fixed_view::<10, 12>(12, 0) * v;
        let want: Vec<f64> = row.stresslets.iter().flat_map(to_vector).collect();
        error(s.as_slice(), &want, 1e-2)
    });
    // measured 5.3e-4 (F11 at a size ratio of 10 and s' = 2.1, where the stresslet is a small difference);
    // elsewhere 1e-7 .. 7e-5, the file's seven figures and the series' truncation
    assert!(e < 1e-3, "worst {e:.2e} at {at}");
}

/// At the force-torque level two spheres are exact (docs/physics.md §3): `rpy+lubrication` has Lamb's
/// velocities for every force and torque.
#[test]
fn rpy_lubrication_has_lambs_velocities() {
    let rows = rows();
    let (e, at) = worst(rows.iter().filter(|r| !r.case.starts_with('E')), |row| {
        error(&solve(row, Model::RpyLubrication).0, &row.velocities, 1e-2)
    });
    // measured 2.5e-5 (F21 at a size ratio of 10, s' = 2.1)
    assert!(e < 1e-4, "worst {e:.2e} at {at}");
}

/// `stokesian` on the same problems. Its pair motions split into relative ones, exact, and rigid ones, which
/// carry the far field's friction and stresslets (docs/physics.md §2.3). The bounds below are its measured
/// errors, guarded against regression; docs/validation.md tabulates them.
#[test]
fn stokesian_against_lambs_solution() {
    let rows = rows();
    let solved: Vec<_> = rows.iter().map(|r| solve(r, Model::Stokesian)).collect();
    let index = |row: &Row| rows.iter().position(|r| std::ptr::eq(r, row)).expect("row");
    let stresslet_error = |row: &Row| {
        let got: Vec<f64> = solved[index(row)].1.expect("stresslets").iter().flat_map(to_vector).collect();
        let want: Vec<f64> = row.stresslets.iter().flat_map(to_vector).collect();
        error(&got, &want, 1e-2)
    };
    let velocities = worst(rows.iter(), |row| error(&solved[index(row)].0, &row.velocities, 1e-2));
    let strained = worst(rows.iter().filter(|r| r.case.starts_with('E')), stresslet_error);
    let pushed = worst(rows.iter().filter(|r| !r.case.starts_with('E')), stresslet_error);
    let pushed_far = worst(rows.iter().filter(|r| !r.case.starts_with('E') && r.s_dash > 3.0), stresslet_error);
    // measured: velocities 5.1e-2 (T12, size ratio 10, s' = 2.1; with equal weights in the rigid projector the
    // small sphere of F12 spun 4x too fast, 67 %); force-free pairs in strain, stresslets 1.6e-3; pushed or
    // twisted pairs, stresslets 0.21 at s' = 2.1 and 4.7e-2 at s' = 3.9
    assert!(velocities.0 < 6e-2, "velocities: worst {:.2e} at {}", velocities.0, velocities.1);
    assert!(strained.0 < 2e-3, "stresslets in strain: worst {:.2e} at {}", strained.0, strained.1);
    assert!(pushed.0 < 0.25, "stresslets of pushed pairs: worst {:.2e} at {}", pushed.0, pushed.1);
    assert!(
        pushed_far.0 < 6e-2,
        "stresslets of pushed pairs at s' = 3.9: worst {:.2e} at {}",
        pushed_far.0,
        pushed_far.1
    );
}
