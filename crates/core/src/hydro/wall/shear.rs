//! A sphere in a shear flow along a wall (docs/physics.md §10.2): the strain coupling `R_FE : E_inf` of a
//! no-slip wall. Held at height `h` in `u = gamma z e_x`, a sphere feels (Goldman, Cox & Brenner 1967b)
//! `F = 6 pi mu a h gamma F*(xi) e_x` and `T = 4 pi mu a^3 gamma T*(xi) e_y`, with `F*, T* -> 1` far from the
//! wall and `1.7005`, `0.944` at contact (O'Neill 1968). At the force-torque level the resistance alone gives
//! the held sphere `R (u_inf(h), Omega_inf)`, which grows without bound at contact; the difference is the
//! one-body strain load of [`strain_load`].
//!
//! `F*` and `T*` are tabulated in [`super::shear_table`] from the project's own solution: the sphere as a
//! shell of blobs above the wall ([`super::shell::WallShell`]) at 642 and 2562 blobs. `F*` is their
//! Richardson extrapolation (the error falls like the blob spacing: successive differences halve, measured
//! at contact 0.0083 and 0.0040); `T*` the 2562-blob value over that shell's own rotational drag in bulk.
//! Against Goldman, Cox & Brenner's table (`tests`): `F*` within 1e-3, `T*` within 3.5e-3 (at contact; 1e-3
//! from a gap of 0.1 a). The table holds `xi = 0` and a uniform grid in `ln xi` from 1e-4 to 10, read by
//! 4-point Lagrange interpolation (error below 1e-5, tested); below 1e-4 linear to the contact value.

use super::shear_table::{CONTACT, NODES, TABLE, U0, U1};
use crate::hydro::twobody::table::cubic_weights;
use nalgebra::{Matrix6, Vector3, Vector6};
use std::f64::consts::PI;

/// Smallest gap of the grid; below it the functions go linearly to their contact values.
pub const XI_MIN: f64 = 1e-4;
/// Largest gap of the table: beyond it the strain coupling is dropped (the free sphere's lag there,
/// `(5/16) (a/h)^3` of its velocity, is below 2.4e-4).
pub const XI_MAX: f64 = 10.0;

/// `(F*, T*)` of a sphere held at gap `xi = (h - a)/a` in a shear flow along the wall (Goldman, Cox & Brenner's
/// normalisation, see the module); `None` beyond [`XI_MAX`].
pub fn held(xi: f64) -> Option<(f64, f64)> {
    (xi <= XI_MAX).then(|| interpolate(&TABLE, CONTACT, xi))
}

/// The functions at `xi` from `table` (the layout of [`super::shear_table`]) and the contact values.
fn interpolate(table: &[[f64; 2]], contact: (f64, f64), xi: f64) -> (f64, f64) {
    let step = (U1 - U0) / (NODES - 1) as f64;
    let at = |x: f64| -> (f64, f64) {
        let p = (x.ln() - U0) / step + 2.0;
        let i = (p.floor() as usize).clamp(1, NODES + 1);
        let w = cubic_weights(p - i as f64);
        let v = |f: usize| w.iter().enumerate().map(|(k, wk)| wk * table[i - 1 + k][f]).sum::<f64>();
        (v(0), v(1))
    };
    if xi < XI_MIN {
        let (f, t) = at(XI_MIN);
        let s = xi.max(0.0) / XI_MIN;
        return (contact.0 + s * (f - contact.0), contact.1 + s * (t - contact.1));
    }
    at(xi)
}

/// The force and torque (rows of a 6-vector, on the sphere, in the wall's frame: normal `+z`) that a shear
/// along the wall exerts on a sphere of radius `a` at gap `xi` beyond what its resistance `r` (6x6, the one the
/// dynamics uses, rows `F, T` and columns `U, W`) gives for the ambient motion at its centre. `shear` is the
/// wall shear rate vector `2 (I - n n) E_inf n` (tangential, 1/s); the ambient velocity at the centre is then
/// `h shear` and the ambient rotation `(n x shear) / 2`. A held sphere then feels exactly `F*` and `T*`, and a
/// free one moves as Goldman, Cox & Brenner's does.
pub fn strain_load(xi: f64, a: f64, mu: f64, r: &Matrix6<f64>, shear: &Vector3<f64>) -> Option<Vector6<f64>> {
    let (f, t) = held(xi)?;
    let h = a * (1.0 + xi);
    let spin = Vector3::z().cross(shear);
    let exact_f = shear * (6.0 * PI * mu * a * h * f);
    let exact_t = spin * (4.0 * PI * mu * a.powi(3) * t);
    let ambient = Vector6::new(h * shear.x, h * shear.y, 0.0, spin.x / 2.0, spin.y / 2.0, 0.0);
    let resisted = r * ambient;
    Some(Vector6::new(
        exact_f.x - resisted[0],
        exact_f.y - resisted[1],
        -resisted[2],
        exact_t.x - resisted[3],
        exact_t.y - resisted[4],
        -resisted[5],
    ))
}

#[cfg(test)]
mod tests;
