//! Flows that meet a no-slip wall (docs/physics.md §10.2): the strain coupling `R_FE : E_inf` of a wall. Near
//! the wall such a flow is a shear along it and a stagnation flow towards it. Held at height `h` in the shear
//! `u = gamma z e_x` a sphere feels (Goldman, Cox & Brenner 1967b) `F = 6 pi mu a h gamma F*(xi) e_x` and
//! `T = 4 pi mu a^3 gamma T*(xi) e_y`, `F*, T* -> 1` far from the wall and `1.7005`, `0.944` at contact (O'Neill
//! 1968); on the axis of the stagnation flow `u = alpha (x z, y z, -z^2)` it feels `F = 6 pi mu a u_z(h) G*(xi)`
//! (Goren & O'Neill 1971), `G* -> 1 + (9/8) (a/h)` far away. At the force-torque level the resistance alone
//! gives the held sphere `R (u_inf(h), Omega_inf)`, which grows without bound at contact: a free sphere would
//! move with the flow at its centre, and be carried onto the wall by a stagnation flow with no squeeze film
//! to slow it. The difference is the one-body load of [`strain_load`], the wall's `R_FE : E_inf` written with
//! the flow's motion at the centre (near a no-slip wall that motion is the rate of strain times the height,
//! and using the flow's own value there keeps a free sphere's answer `R^-1 R_held u_inf` exact even where
//! the resistance is large: near contact a stagnation flow moves the sphere at `G* / X^A` of itself).
//!
//! The three functions are tabulated in [`super::shear_table`] from the project's own solution: the sphere as
//! a shell of blobs above the wall ([`super::shell::WallShell`]) at 642 and 2562 blobs. `F*` is their
//! Richardson extrapolation (the error falls like the blob spacing: successive differences halve, measured
//! at contact 0.0083 and 0.0040); `T*` and `G*` the 2562-blob values (`T*` over that shell's own rotational
//! drag in bulk), whose convergence is not yet in its asymptotic regime near contact. Against Goldman, Cox &
//! Brenner's table (`tests`): `F*` within 1e-3, `T*` within 3.5e-3 (at contact; 1e-3 from a gap of 0.1 a).
//! `G*`: 3.274 at contact (642 blobs: 3.277), within 1.5 % of the 3.23 quoted from Goren & O'Neill, and
//! Faxen's far field to `O((a/h)^3)`. The table holds `xi = 0` and a uniform grid in `ln xi` from 1e-4 to 10,
//! read by 4-point Lagrange interpolation (error below 1e-5, tested); below 1e-4 linear to the contact values.

use super::shear_table::{CONTACT, NODES, TABLE, U0, U1};
use super::shell::Held;
use crate::flow::Flow;
use crate::hydro::twobody::table::cubic_weights;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use std::f64::consts::PI;

/// Goldman, Cox & Brenner's (1967b) Table 1 (the contact row is O'Neill's 1968): `h/a`, `F*`, `T*` of a sphere
/// held in a shear along a wall. Published numbers for the checks (`tests`, `dhd validate wall_shear`); the
/// program's own values are [`held`]'s.
pub const GOLDMAN_COX_BRENNER: [(f64, f64, f64); 9] = [
    (10.0677, 1.0587, 0.99981),
    (3.7622, 1.1671, 0.99711),
    (2.3524, 1.2780, 0.99010),
    (1.5431, 1.4391, 0.97419),
    (1.1276, 1.6160, 0.95374),
    (1.0453, 1.6682, 0.94769),
    (1.005004, 1.6969, 0.94442),
    (1.003202, 1.6982, 0.94427),
    (1.0, 1.7005, 0.94399),
];

/// Smallest gap of the grid; below it the functions go linearly to their contact values.
pub const XI_MIN: f64 = 1e-4;
/// Largest gap of the table: beyond it the strain coupling is dropped (the free sphere's lag there,
/// `(5/16) (a/h)^3` of its velocity, is below 2.4e-4).
pub const XI_MAX: f64 = 10.0;

/// The loads on a sphere held at gap `xi = (h - a)/a` in the shear along the wall and in the stagnation flow
/// towards it (the normalisations of [`Held`]); `None` beyond [`XI_MAX`].
pub fn held(xi: f64) -> Option<Held> {
    (xi <= XI_MAX).then(|| {
        let [f, t, g] = interpolate(&TABLE, CONTACT, xi);
        Held { shear_force: f, shear_torque: t, stagnation_force: g }
    })
}

/// The functions at `xi` from `table` (the layout of [`super::shear_table`]) and the contact values.
fn interpolate<const K: usize>(table: &[[f64; K]], contact: [f64; K], xi: f64) -> [f64; K] {
    let step = (U1 - U0) / (NODES - 1) as f64;
    let at = |x: f64| -> [f64; K] {
        let p = (x.ln() - U0) / step + 2.0;
        let i = (p.floor() as usize).clamp(1, NODES + 1);
        let w = cubic_weights(p - i as f64);
        std::array::from_fn(|f| w.iter().enumerate().map(|(k, wk)| wk * table[i - 1 + k][f]).sum::<f64>())
    };
    if xi < XI_MIN {
        let v = at(XI_MIN);
        let s = xi.max(0.0) / XI_MIN;
        return std::array::from_fn(|f| contact[f] + s * (v[f] - contact[f]));
    }
    at(xi)
}

/// The force and torque (rows of a 6-vector, on the sphere, in the wall's frame: normal `+z`) that a flow
/// meeting the wall with no slip exerts on a sphere of radius `a` at gap `xi`, beyond what its resistance `r`
/// (6x6, the one the dynamics uses, rows `F, T` and columns `U, W`) gives for the flow's motion at its centre,
/// `ambient = (u_inf, Omega_inf)` there. Near the wall such a flow is, to first order in the distance, a shear
/// along it and a stagnation flow towards it, and a held sphere feels `6 pi mu a F* u_t` and
/// `8 pi mu a^3 T* Omega_t` (the shear's rotation `gamma / 2`) and `6 pi mu a G* u_n`: what this adds makes the
/// sphere's load the held one, `R (ambient - V) + load = R_held ambient - R V`, so a free sphere moves at
/// `R^-1 R_held ambient`. The flow's rotation about the normal keeps the resistance's answer.
pub fn strain_load(xi: f64, a: f64, mu: f64, r: &Matrix6<f64>, ambient: &Vector6<f64>) -> Option<Vector6<f64>> {
    let held = held(xi)?;
    let resisted = r * ambient;
    let (t, rot) = (6.0 * PI * mu * a, 8.0 * PI * mu * a.powi(3));
    let mut load = resisted;
    load[0] = t * held.shear_force * ambient[0];
    load[1] = t * held.shear_force * ambient[1];
    load[2] = t * held.stagnation_force * ambient[2];
    load[3] = rot * held.shear_torque * ambient[3];
    load[4] = rot * held.shear_torque * ambient[4];
    Some(load - resisted)
}

/// [`strain_load`] of a surface with frame `q` (columns `t1, t2, n`, as [`super::blake::frame`]) for the flow
/// `flow` at the centre `x`, as the force and torque in the lab frame; `r` is the resistance in the surface's
/// frame.
#[allow(clippy::too_many_arguments)]
pub fn surface_flow_force(
    q: &Matrix3<f64>,
    flow: &dyn Flow,
    x: &Vector3<f64>,
    xi: f64,
    a: f64,
    mu: f64,
    r: &Matrix6<f64>,
) -> Option<[f64; 6]> {
    if flow.is_zero() {
        return None;
    }
    let (u, w) = (q.transpose() * flow.velocity(x), q.transpose() * flow.angular_velocity(x));
    let load = strain_load(xi, a, mu, r, &Vector6::new(u.x, u.y, u.z, w.x, w.y, w.z))?;
    let (f, t) = (q * load.fixed_rows::<3>(0), q * load.fixed_rows::<3>(3));
    Some([f.x, f.y, f.z, t.x, t.y, t.z])
}

#[cfg(test)]
mod tests;
