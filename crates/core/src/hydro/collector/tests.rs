use super::*;
use crate::hydro::lubrication::exact_pair;

const MU: f64 = 1e-3;

/// The correction plus the isolated sphere's drag, as a matrix.
fn r11(c: &CollectorHydro, a: f64, x: &Vector3<f64>) -> Matrix6<f64> {
    let d = c.correction(0, a, x, MU).expect("near the collector");
    let (t, r) = (6.0 * PI * MU * a, 8.0 * PI * MU * a.powi(3));
    Matrix6::from_fn(|k, l| {
        d[k][l]
            + if k != l {
                0.0
            } else if k < 3 {
                t
            } else {
                r
            }
    })
}

/// Largest difference of the five scalars, each in units of its value at contact scale (`max(|v|, 1)`).
fn worst(a: WallScalars, b: WallScalars) -> (f64, usize) {
    let (a, b) = (a.to_array(), b.to_array());
    (0..5).map(|k| ((a[k] - b[k]).abs() / b[k].abs().max(1.0), k)).fold((0.0, 0), |m, e| if e.0 > m.0 { e } else { m })
}

/// For comparable sizes the term is the exact two-sphere one: the collector's correction gives the 11 block
/// of the pair resistance of §3 (sphere 2 held), turned to any direction.
#[test]
fn comparable_sizes_see_the_exact_pair() {
    let (a, ac) = (1e-6, 3e-6);
    let centre = Vector3::new(1e-6, -2e-6, 5e-7);
    let c = CollectorHydro::new(Ball { centre, radius: ac }, true, 1e-3);
    let cache = ScalarCache::default();
    for gap in [1e-3, 0.05, 0.7, 3.0] {
        let dir = Vector3::new(0.3, -0.5, 0.8).normalize();
        let x = centre + dir * (a + ac + gap * a);
        let xi = 2.0 * gap * a / (a + ac);
        let want = exact_pair(&cache, a, ac, &(x - centre), xi, MU).fixed_view::<6, 6>(0, 0).into_owned();
        let got = r11(&c, a, &x);
        assert!((got - want).abs().max() < 1e-9 * want.abs().max(), "gap {gap}: {got} vs {want}");
    }
}

/// With `rpy` the term is the RPY pair's own, and it only adds friction (positive semi-definite).
#[test]
fn rpy_sees_the_rpy_pair() {
    let (a, ac) = (1e-6, 50e-6);
    let c = CollectorHydro::new(Ball { centre: Vector3::zeros(), radius: ac }, false, 1e-3);
    for gap in [0.01, 1.0, 30.0] {
        let x = Vector3::new(0.0, 0.6, 0.8) * (a + ac + gap * a);
        let m = rpy_pair_mobility(a, ac, &x, MU).try_inverse().unwrap();
        let got = r11(&c, a, &x);
        assert!((got - m.fixed_view::<6, 6>(0, 0)).abs().max() < 1e-12 * got.abs().max());
        let d = Matrix6::from_fn(|k, l| c.correction(0, a, &x, MU).unwrap()[k][l]);
        let smallest = d.symmetric_eigen().eigenvalues.min();
        assert!(smallest > -1e-12 * d.abs().max(), "gap {gap}: eigenvalue {smallest:e}");
    }
}

/// The curved wall against the exact functions where both exist, over gaps from 1e-4 radii to `JO_FROM a_c`:
/// each scalar's error, in units of `max(|value|, 1)`, stays within `c / lambda`, with `c` 0.2 for
/// `X^A, Y^A, Y^B, X^C` and 1 for `Y^C` (measured 0.15-0.18 and 0.94 at the switch, 0.53 at ratio 15).
#[test]
fn curved_wall_meets_the_exact_functions() {
    let c = CollectorHydro::new(Ball { centre: Vector3::zeros(), radius: 1.0 }, true, 1e-3);
    let bound = [0.2, 0.2, 0.2, 0.2, 1.0];
    for lambda in [SWITCH_RATIO, 12.0, 15.0] {
        for k in 0..=60 {
            let delta = (1e-4f64.ln() + (JO_FROM * lambda / 1e-4).ln() * k as f64 / 60.0).exp();
            let (a, b) =
                (c.curved(lambda, delta).to_array(), c.two_sphere(lambda, 2.0 * delta / (1.0 + lambda)).to_array());
            for f in 0..5 {
                let e = (a[f] - b[f]).abs() / b[f].abs().max(1.0);
                assert!(e < bound[f] / lambda, "lambda {lambda}, gap {delta:e}: scalar {f} {} vs {}", a[f], b[f]);
            }
        }
    }
}

/// The switch from the exact functions to the curved wall changes the scalars by no more than the curved
/// wall's error; the join to the exact functions at `JO_FROM a_c` is continuous.
#[test]
fn the_switches_are_measured() {
    let c = CollectorHydro::new(Ball { centre: Vector3::zeros(), radius: 1.0 }, true, 1e-3);
    for delta in [1e-3, 0.1, 0.5, 1.5] {
        let (below, above) =
            (c.scalars(SWITCH_RATIO, delta).unwrap(), c.scalars(SWITCH_RATIO * (1.0 + 1e-9), delta).unwrap());
        let (e, f) = worst(above, below);
        assert!(e < [0.2, 0.2, 0.2, 0.2, 1.0][f] / SWITCH_RATIO, "gap {delta}: jump {e:e} in scalar {f}");
        assert!(e > 0.0, "the two sides are different models");
    }
    for lambda in [30.0, 1e3, 1e4] {
        let at = JO_FROM * lambda;
        let (e, f) = worst(c.scalars(lambda, at * (1.0 - 1e-9)).unwrap(), c.scalars(lambda, at).unwrap());
        assert!(e < 1e-7, "lambda {lambda}: jump {e:e} in scalar {f} at JO_FROM");
    }
}

/// A particle much smaller than the collector sees it as a plane: at ratio 1e4 the scalars are the
/// sphere-plane ones to the curvature's `O(1 / lambda)`.
#[test]
fn a_small_particle_sees_a_plane() {
    let c = CollectorHydro::new(Ball { centre: Vector3::zeros(), radius: 1.0 }, true, 1e-3);
    let lambda = 1e4;
    for delta in [1e-3, 0.1, 1.0, 8.0] {
        let (e, f) = worst(c.scalars(lambda, delta).unwrap(), crate::hydro::wall::sphere_plane::exact(delta));
        assert!(e < 3.0 / lambda, "gap {delta}: scalar {f} off the plane's by {e:e}");
    }
}
