use super::*;
use crate::hydro::wall::shell::WallShell;

/// Writes `shear_table.rs` from the blob shells (about 4 minutes on 2 cores):
/// `cargo test --release -p dhd-core write_shear_table -- --ignored`.
#[test]
#[ignore]
fn write_shear_table() {
    let (fine, coarse) = (WallShell::new(4), WallShell::new(3));
    let spin = fine.bulk_rotation();
    let value = |xi: f64| {
        let h = 1.0 + xi;
        let (f4, f3) = (fine.held(h), coarse.held(h));
        (2.0 * f4.shear_force - f3.shear_force, f4.shear_torque / spin, f4.stagnation_force)
    };
    let nodes = 48;
    let (u0, u1) = (XI_MIN.ln(), XI_MAX.ln());
    let step = (u1 - u0) / (nodes - 1) as f64;
    let mut rows = String::new();
    for k in 0..nodes + 4 {
        let xi = (u0 + (k as f64 - 2.0) * step).exp();
        let (f, t, g) = value(xi);
        rows += &format!("    [{f:.7}, {t:.7}, {g:.7}], // xi = {xi:.4e}\n");
        eprintln!("{k}: xi {xi:.4e} F* {f:.6} T* {t:.6} G* {g:.6}");
    }
    let (fc, tc, gc) = value(0.0);
    let text = format!(
        "//! `F*`, `T*` (a sphere held in a shear along a wall) and `G*` (in the stagnation flow towards it; docs/physics.md\n\
         //! §10.2, [`super::shear`]),\n\
         //! written by `cargo test --release -p dhd-core write_shear_table -- --ignored` from\n\
         //! [`super::shell::WallShell`]: `F*` the Richardson extrapolation of 642 and 2562 blobs, `T*` the 2562-blob\n\
         //! value over that shell's rotational drag in bulk ({spin:.6}), `G*` the 2562-blob value.\n\n\
         // ln(10) is the grid's end, not an approximation of the constant\n\
         #![allow(clippy::approx_constant)]\n\n\
         /// Grid nodes from `xi = exp(U0)` to `exp(U1)`; `TABLE` has two more on each side.\n\
         pub const NODES: usize = {nodes};\n\
         pub const U0: f64 = {u0:?};\n\
         pub const U1: f64 = {u1:?};\n\
         /// At contact (`xi = 0`).\n\
         pub const CONTACT: [f64; 3] = [{fc:.7}, {tc:.7}, {gc:.7}];\n\
         /// `[F*, T*, G*]` at `xi = exp(U0 + (k - 2) (U1 - U0) / (NODES - 1))`.\n\
         pub const TABLE: [[f64; 3]; NODES + 4] = [\n{rows}];\n"
    );
    std::fs::write(concat!(env!("CARGO_MANIFEST_DIR"), "/src/hydro/wall/shear_table.rs"), text).unwrap();
}

#[test]
fn table_agrees_with_goldman_cox_brenner() {
    for (h, f_want, t_want) in GOLDMAN_COX_BRENNER {
        let held = held(h - 1.0).expect("inside the table");
        let (f, t) = (held.shear_force, held.shear_torque);
        // the stated accuracy (module docs): F* 1e-3; T* 3.5e-3 below a gap of 0.1 a, 1e-3 beyond
        let t_tol = if h < 1.1 { 3.5e-3 } else { 1e-3 };
        assert!((f / f_want - 1.0).abs() < 1e-3, "F* at h = {h} a: {f} vs {f_want}");
        assert!((t / t_want - 1.0).abs() < t_tol, "T* at h = {h} a: {t} vs {t_want}");
    }
    assert!(held(XI_MAX * 1.01).is_none());
}

/// The grid resolves functions of this shape: a coarse shell's values on the same grid, interpolated, match
/// that shell's direct values between the nodes.
#[test]
fn interpolation_resolves_the_functions() {
    let shell = WallShell::new(1);
    let step = (U1 - U0) / (NODES - 1) as f64;
    let row = |xi: f64| {
        let h = shell.held(1.0 + xi);
        [h.shear_force, h.shear_torque, h.stagnation_force]
    };
    let table: Vec<[f64; 3]> = (0..NODES + 4).map(|k| row((U0 + (k as f64 - 2.0) * step).exp())).collect();
    for xi in [3e-5, 2.2e-4, 3.1e-3, 4.4e-2, 0.63, 2.7, 8.9] {
        let (got, want) = (interpolate(&table, row(0.0), xi), row(xi));
        for f in 0..3 {
            assert!((got[f] / want[f] - 1.0).abs() < 2e-5, "xi {xi}: {got:?} vs {want:?}");
        }
    }
}

/// A free sphere (no force, no torque) in the shear: `R (ambient - V) + load = 0`.
fn free(xi: f64) -> (f64, f64) {
    let s = crate::hydro::wall::table::table().at(xi);
    let r = crate::hydro::wall::near::exact_resistance(&s, 1.0, 1.0);
    let h = 1.0 + xi;
    let ambient = Vector6::new(h, 0.0, 0.0, 0.0, 0.5, 0.0);
    let load = strain_load(xi, 1.0, 1.0, &r, &ambient).expect("inside the table");
    let v = ambient + r.try_inverse().expect("positive definite") * load;
    (v[0] / h, v[4] / 0.5)
}

/// Far from the wall a free sphere lags the flow at its centre by `(5/16) (a/h)^3` (Goldman, Cox & Brenner's
/// reflections; the next term is `O((a/h)^5)`). Near contact it slows like `0.7431 / (-0.2 ln xi)` (the
/// lubrication limit, whose coefficient follows from the contact values 1.7005, 0.944 and the logarithms'
/// coefficients alone); with the constants of the exact resistance (docs/physics.md §10.2) the asymptote is
/// `0.7431 / (0.4939 - 0.2 ln xi)`, to a relative `0.2 / ln(xi)^2`. A wrong sign of the coupling would give
/// the coefficient 0.617.
#[test]
fn free_sphere_lags_the_flow() {
    for h in [4.0, 6.0, 10.0] {
        let (u, _) = free(h - 1.0);
        let x: f64 = 1.0 / h;
        let want = 1.0 - 5.0 / 16.0 * x.powi(3);
        assert!((u - want).abs() < x.powi(5), "h = {h} a: U / (gamma h) = {u} vs {want}");
    }
    for xi in [1e-5, 1e-6] {
        let (u, _) = free(xi);
        let l = -f64::ln(xi);
        let want = 0.7431 / (0.4939 + 0.2 * l);
        assert!((u / want - 1.0).abs() < 0.2 / (l * l) + 5e-4, "xi {xi}: U / (gamma h) = {u} vs {want}");
    }
}
