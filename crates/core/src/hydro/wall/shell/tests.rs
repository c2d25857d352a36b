use super::*;
use crate::hydro::wall::sphere_plane::exact;

/// Translation along the wall against the exact bispherical drag (O'Neill 1964): the shell's error falls
/// with the blob spacing (halved per subdivision) and is below 1e-3 from a gap of half a radius at 162 blobs.
#[test]
fn parallel_drag_converges_to_the_exact_one() {
    let (coarse, fine) = (WallShell::new(2), WallShell::new(3));
    for h in [1.1276, 1.5431] {
        let drag = |s: &WallShell| -s.factor(Some(h)).load(|_| Vector3::x()).0.x / (6.0 * PI);
        let want = exact(h - 1.0).ya;
        let (e2, e3) = ((drag(&coarse) / want - 1.0).abs(), (drag(&fine) / want - 1.0).abs());
        assert!(e3 < 0.6 * e2, "h = {h} a: errors {e2:e} at 162 blobs, {e3:e} at 642");
        if h > 1.5 {
            assert!(e2 < 1e-3, "h = {h} a: {e2:e}");
        }
    }
}

/// Far from the wall the held sphere feels the flow at its centre with Faxen's first reflection: Goldman, Cox
/// & Brenner's `F* = 1.0587` at `h = 10.0677 a`, to the shell's error there (below 1e-4 at 162 blobs); the
/// torque carries the shell's low rotational drag, which [`WallShell::bulk_rotation`] measures. In the
/// stagnation flow Faxen's law with the wall's reflections of the force gives `(1 + x^2/3) X^A(h)`, `x = a / h`
/// (Brenner's normal resistance), to the stresslet's reflection, `O(x^3)`.
#[test]
fn held_sphere_far_from_the_wall() {
    let s = WallShell::new(2);
    let held = s.held(10.0677);
    let (f, t) = (held.shear_force, held.shear_torque);
    assert!((f / 1.0587 - 1.0).abs() < 1e-4, "F* = {f}");
    let spin = s.bulk_rotation();
    assert!((t / spin / 0.99981 - 1.0).abs() < 1e-3, "T* = {t} of a shell turning at {spin}");
    for h in [5.0, 10.0677, 30.0] {
        let x: f64 = 1.0 / h;
        let g = s.held(h).stagnation_force;
        let want = (1.0 + x * x / 3.0) * exact(h - 1.0).xa;
        assert!((g - want).abs() < 3.0 * x.powi(3), "G* = {g} vs {want} at h = {h} a");
    }
}
