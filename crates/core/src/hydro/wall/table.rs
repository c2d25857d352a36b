//! The sphere-plane scalars ([`super::sphere_plane`]) tabulated once per process: the singular parts
//! (`1/xi - ln(xi)/5` normal, `-(8/15) ln xi` parallel, `(2/15) ln xi` coupling, `-(2/5) ln xi` rotation) are
//! evaluated exactly and only the smooth remainder is interpolated, on a uniform grid in `u = ln xi` with
//! 4-point Lagrange (cubic) interpolation, as the two-sphere table does. The interpolation error is below
//! 1e-9 of the values, of the self scalars for the coupling (tested against the direct solution). Gaps beyond the table are solved directly (few
//! terms there); below `XI_MIN` the remainders are held at their last value, the lubrication limit.

use super::super::twobody::table::cubic_weights;
use super::sphere_plane::{exact, WallScalars};
use std::sync::OnceLock;

/// Smallest tabulated gap `xi = (h - a) / a`; the roughness regularisation keeps gaps above it.
pub const XI_MIN: f64 = 1e-6;
/// Largest tabulated gap.
pub const XI_MAX: f64 = 10.0;
const NODES: usize = 800;
/// Below this gap the normal series loses digits to the cancellation of `1/xi` (its remainder is held).
const XI_NORMAL: f64 = 1e-5;

pub struct WallTable {
    u0: f64,
    h: f64,
    rem: Vec<[f64; 5]>,
}

/// The table, built on first use (about a second).
pub fn table() -> &'static WallTable {
    static TABLE: OnceLock<WallTable> = OnceLock::new();
    TABLE.get_or_init(WallTable::new)
}

/// The exact singular parts of the five scalars at gap `xi`.
fn singular(xi: f64) -> [f64; 5] {
    let l = xi.ln();
    [1.0 / xi - l / 5.0, -8.0 / 15.0 * l, 2.0 / 15.0 * l, 0.0, -0.4 * l]
}

fn remainder(xi: f64) -> [f64; 5] {
    let (v, s) = (exact(xi).to_array(), singular(xi));
    std::array::from_fn(|k| v[k] - s[k])
}

impl WallTable {
    fn new() -> Self {
        let (u0, u1) = (XI_MIN.ln(), XI_MAX.ln());
        let h = (u1 - u0) / (NODES - 1) as f64;
        let normal_floor = remainder(XI_NORMAL)[0];
        // two extra nodes on each side keep the stencil inside the table
        let rem = (0..NODES + 4)
            .map(|k| {
                let xi = (u0 + (k as f64 - 2.0) * h).exp();
                let mut r = remainder(xi);
                if xi < XI_NORMAL {
                    r[0] = normal_floor;
                }
                r
            })
            .collect();
        WallTable { u0, h, rem }
    }

    /// The five scalars at gap `xi` (below `XI_MIN`: the lubrication forms with the table's constants).
    pub fn at(&self, xi: f64) -> WallScalars {
        if xi > XI_MAX {
            return exact(xi);
        }
        let xi = xi.max(XI_MIN);
        let x = (xi.ln() - self.u0) / self.h + 2.0;
        let i = (x.floor() as usize).clamp(1, NODES + 1);
        let t = x - i as f64;
        let w = cubic_weights(t);
        let s = singular(xi);
        WallScalars::from_array(std::array::from_fn(|f| {
            s[f] + w.iter().enumerate().map(|(k, wk)| wk * self.rem[i - 1 + k][f]).sum::<f64>()
        }))
    }
}
