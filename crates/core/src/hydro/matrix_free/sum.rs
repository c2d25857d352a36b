//! `M x` by direct summation over the pairs (docs/physics.md §2, §2.1): the far form of every pair apart
//! (`r >= a_i + a_j`) in a loop without branches over structure-of-arrays data, four or eight pairs at a time so that
//! the compiler packs them into vector registers (AVX-512 or AVX2 where the processor has them, chosen at run
//! time), then
//! the self terms and the few overlapping pairs with the full regularised blocks of [`rpy::pair_blocks`].
//! Each sphere's sum runs in the same order whatever the threads: the same bits on 1 or 2 threads.

use super::super::rpy;
use crate::geometry::CellList;
use nalgebra::Vector3;
use rayon::prelude::*;
use std::f64::consts::PI;

/// The spheres as columns, and the pairs that overlap.
#[derive(Default)]
pub struct Spheres {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    a: Vec<f64>,
    a2: Vec<f64>,
    viscosity: f64,
    /// Overlapping partners of each sphere (both ways): `partners[start[i]..start[i + 1]]`.
    start: Vec<usize>,
    partners: Vec<usize>,
    cells: CellList,
    /// The loads as columns (`fx, fy, fz, tx, ty, tz`), refilled by each product.
    loads: [Vec<f64>; 6],
}

impl Spheres {
    /// Spheres of `radii` at `positions` in a fluid of `viscosity`; finds the overlapping pairs.
    pub fn set(&mut self, positions: &[Vector3<f64>], radii: impl IntoIterator<Item = f64>, viscosity: f64) {
        self.x.clear();
        self.y.clear();
        self.z.clear();
        self.x.extend(positions.iter().map(|p| p.x));
        self.y.extend(positions.iter().map(|p| p.y));
        self.z.extend(positions.iter().map(|p| p.z));
        self.a.clear();
        self.a.extend(radii);
        self.a2.clear();
        self.a2.extend(self.a.iter().map(|a| a * a));
        self.viscosity = viscosity;
        let largest = self.a.iter().cloned().fold(0.0, f64::max);
        let a = &self.a;
        let pairs = self.cells.pairs_within(positions, 2.0 * largest, |i, j| a[i] + a[j]);
        let n = positions.len();
        let mut count = vec![0usize; n + 1];
        for &(i, j) in pairs {
            count[i + 1] += 1;
            count[j + 1] += 1;
        }
        for k in 0..n {
            count[k + 1] += count[k];
        }
        self.partners.clear();
        self.partners.resize(count[n], 0);
        let mut at = count.clone();
        for &(i, j) in pairs {
            self.partners[at[i]] = j;
            at[i] += 1;
            self.partners[at[j]] = i;
            at[j] += 1;
        }
        // partners in increasing order, so the sum's order is fixed
        for i in 0..n {
            self.partners[count[i]..count[i + 1]].sort_unstable();
        }
        self.start = count;
    }

    pub fn len(&self) -> usize {
        self.a.len()
    }

    pub fn radius(&self, i: usize) -> f64 {
        self.a[i]
    }

    pub fn viscosity(&self) -> f64 {
        self.viscosity
    }

    /// `out = M x` (6N, order `(U_1, W_1, U_2, ...)` from `(F_1, T_1, F_2, ...)`).
    pub fn mul(&mut self, x: &[f64], out: &mut [f64]) {
        for (c, column) in self.loads.iter_mut().enumerate() {
            column.clear();
            column.extend(x.chunks_exact(6).map(|q| q[c]));
        }
        let s = &*self;
        let width = Width::detect();
        let row = |(i, o): (usize, &mut [f64])| {
            o.copy_from_slice(&width.far_row(s, i));
            s.add_near(i, x, o);
        };
        // a few spheres: waking the threads costs more than their rows
        if s.len() < 64 {
            out.chunks_mut(6).enumerate().for_each(row);
        } else {
            out.par_chunks_mut(6).enumerate().for_each(row);
        }
    }

    /// Adds to sphere `i`'s velocities its self mobility and its overlapping partners' full blocks (§2.1).
    fn add_near(&self, i: usize, x: &[f64], o: &mut [f64]) {
        let (ai, mu) = (self.a[i], self.viscosity);
        let (st, sr) = rpy::self_mobility(ai, mu);
        for k in 0..3 {
            o[k] += st * x[6 * i + k];
            o[3 + k] += sr * x[6 * i + 3 + k];
        }
        let xi = Vector3::new(self.x[i], self.y[i], self.z[i]);
        for &j in &self.partners[self.start[i]..self.start[i + 1]] {
            let d = xi - Vector3::new(self.x[j], self.y[j], self.z[j]);
            let b = rpy::pair_blocks(ai, self.a[j], &d, mu);
            let f = Vector3::new(x[6 * j], x[6 * j + 1], x[6 * j + 2]);
            let t = Vector3::new(x[6 * j + 3], x[6 * j + 4], x[6 * j + 5]);
            let (u, w) = (b.tt * f + b.tr * t, b.rt * f + b.rr * t);
            for k in 0..3 {
                o[k] += u[k];
                o[3 + k] += w[k];
            }
        }
    }
}

/// The vector width the processor offers, found at run time: 8 lanes of f64 with AVX-512, 4 with AVX2 or
/// without either. The lanes fix the order of each sphere's sum, so results are the same bits on any number
/// of threads on one machine (and may differ in the last bits between processors of different widths).
#[derive(Clone, Copy)]
enum Width {
    Plain,
    #[cfg(target_arch = "x86_64")]
    Avx2,
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

impl Width {
    fn detect() -> Width {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return Width::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Width::Avx2;
            }
        }
        Width::Plain
    }

    fn far_row(self, s: &Spheres, i: usize) -> [f64; 6] {
        #[cfg(target_arch = "x86_64")]
        {
            #[target_feature(enable = "avx2")]
            unsafe fn avx2(s: &Spheres, i: usize) -> [f64; 6] {
                far_row::<4>(s, i)
            }
            #[target_feature(enable = "avx512f")]
            unsafe fn avx512(s: &Spheres, i: usize) -> [f64; 6] {
                far_row::<8>(s, i)
            }
            match self {
                // SAFETY: `detect` found the feature on this processor
                Width::Avx512 => return unsafe { avx512(s, i) },
                Width::Avx2 => return unsafe { avx2(s, i) },
                Width::Plain => {}
            }
        }
        far_row::<4>(s, i)
    }
}

/// Sphere `i`'s velocities from the far form of every pair apart (§2): with `d = x_i - x_j`, `r = |d|`,
/// `c = 1 / (8 pi mu r)` and `s = (a_i^2 + a_j^2) / r^2`,
/// `U_i += c (1 + s/3) F + c (1 - s) (d.F) d / r^2 + c (T x d) / r^2`,
/// `W_i += -c T / (2 r^2) + 3 c (d.T) d / (2 r^4) + c (F x d) / r^2`;
/// pairs closer than `a_i + a_j` (the sphere itself included) count zero here.
#[inline(always)]
fn far_row<const LANES: usize>(s: &Spheres, i: usize) -> [f64; 6] {
    let n = s.len();
    let (xi, yi, zi, ai, ai2) = (s.x[i], s.y[i], s.z[i], s.a[i], s.a2[i]);
    let k = 1.0 / (8.0 * PI * s.viscosity);
    let [fx, fy, fz, tx, ty, tz] = &s.loads;
    let full = n / LANES * LANES;
    let mut acc = [[0.0f64; LANES]; 6];
    // LANES pairs at a time: straight-line arithmetic on [f64; 4] that the compiler packs
    fn lanes<const LANES: usize>(v: &[f64], full: usize) -> impl Iterator<Item = [f64; LANES]> + '_ {
        v[..full].chunks_exact(LANES).map(|c| <[f64; LANES]>::try_from(c).unwrap_or([0.0; LANES]))
    }
    let lane = |v| lanes::<LANES>(v, full);
    let columns = lane(&s.x).zip(lane(&s.y)).zip(lane(&s.z)).zip(lane(&s.a)).zip(lane(&s.a2));
    let loads = lane(fx).zip(lane(fy)).zip(lane(fz)).zip(lane(tx)).zip(lane(ty)).zip(lane(tz));
    for (((((x, y), z), a), a2), (((((f0, f1), f2), t0), t1), t2)) in columns.zip(loads) {
        let v = pairs([xi, yi, zi, ai, ai2, k], Lanes { x, y, z, a, a2, f: [f0, f1, f2], t: [t0, t1, t2] });
        for c in 0..6 {
            for l in 0..LANES {
                acc[c][l] += v[c][l];
            }
        }
    }
    // the last n mod LANES, padded with a far, unloaded sphere
    if full < n {
        let pad = |v: &Vec<f64>, fill: f64| std::array::from_fn(|l| v.get(full + l).copied().unwrap_or(fill));
        let far = xi + 1.0;
        let v = pairs::<LANES>(
            [xi, yi, zi, ai, ai2, k],
            Lanes {
                x: pad(&s.x, far),
                y: pad(&s.y, yi),
                z: pad(&s.z, zi),
                a: pad(&s.a, 0.0),
                a2: pad(&s.a2, 0.0),
                f: [pad(fx, 0.0), pad(fy, 0.0), pad(fz, 0.0)],
                t: [pad(tx, 0.0), pad(ty, 0.0), pad(tz, 0.0)],
            },
        );
        for c in 0..6 {
            for l in 0..LANES {
                acc[c][l] += v[c][l];
            }
        }
    }
    acc.map(|lanes| lanes.iter().sum())
}

/// LANES partners `j` of one sphere: positions, radii, squared radii, forces and torques.
struct Lanes<const LANES: usize> {
    x: [f64; LANES],
    y: [f64; LANES],
    z: [f64; LANES],
    a: [f64; LANES],
    a2: [f64; LANES],
    f: [[f64; LANES]; 3],
    t: [[f64; LANES]; 3],
}

/// The far-form velocities of sphere `i` (`[x_i, y_i, z_i, a_i, a_i^2, 1/(8 pi mu)]`) from LANES partners.
#[inline(always)]
fn pairs<const LANES: usize>(me: [f64; 6], j: Lanes<LANES>) -> [[f64; LANES]; 6] {
    let [xi, yi, zi, ai, ai2, k] = me;
    let mut out = [[0.0; LANES]; 6];
    for l in 0..LANES {
        let (dx, dy, dz) = (xi - j.x[l], yi - j.y[l], zi - j.z[l]);
        let r2 = dx * dx + dy * dy + dz * dz;
        let sum = ai + j.a[l];
        let apart = r2 >= sum * sum;
        // an overlapping pair counts zero, at a harmless finite distance
        let r2 = if apart { r2 } else { sum * sum };
        let on = if apart { 1.0 } else { 0.0 };
        let ir = 1.0 / r2.sqrt();
        let ir2 = ir * ir;
        let c = on * k * ir;
        let q = (ai2 + j.a2[l]) * ir2;
        let (ft, gt) = (c * (1.0 + q / 3.0), c * (1.0 - q) * ir2);
        let cp = c * ir2;
        let (fr, gr) = (-0.5 * cp, 1.5 * cp * ir2);
        let (f, t) = ([j.f[0][l], j.f[1][l], j.f[2][l]], [j.t[0][l], j.t[1][l], j.t[2][l]]);
        let df = dx * f[0] + dy * f[1] + dz * f[2];
        let dt = dx * t[0] + dy * t[1] + dz * t[2];
        let d = [dx, dy, dz];
        let txd = [t[1] * dz - t[2] * dy, t[2] * dx - t[0] * dz, t[0] * dy - t[1] * dx];
        let fxd = [f[1] * dz - f[2] * dy, f[2] * dx - f[0] * dz, f[0] * dy - f[1] * dx];
        for c in 0..3 {
            out[c][l] = ft * f[c] + gt * df * d[c] + cp * txd[c];
            out[3 + c][l] = fr * t[c] + gr * dt * d[c] + cp * fxd[c];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The vector widths sum the same pairs: 43 spheres (a remainder for 4 and 8 lanes), unequal, some
    /// overlapping, agree between the plain and the detected width to round-off.
    #[test]
    fn every_width_gives_the_same_product() {
        let n = 43;
        let x: Vec<Vector3<f64>> = (0..n)
            .map(|k| Vector3::new((k % 5) as f64 * 2.1e-6, (k / 5 % 3) as f64 * 2.3e-6, (k / 15) as f64 * 1.9e-6))
            .collect();
        let mut s = Spheres::default();
        s.set(&x, (0..n).map(|k| 0.6e-6 + 0.1e-6 * (k % 7) as f64), 1e-3);
        let q: Vec<f64> = (0..6 * n).map(|k| ((k * 37) % 11) as f64 - 5.0).collect();
        let mut out = vec![0.0; 6 * n];
        s.mul(&q, &mut out);
        for i in 0..n {
            let (plain, wide) = (far_row::<4>(&s, i), Width::detect().far_row(&s, i));
            for c in 0..6 {
                let scale = plain.iter().map(|v| v.abs()).fold(0.0, f64::max);
                assert!((plain[c] - wide[c]).abs() <= 1e-13 * scale, "sphere {i}: {plain:?} against {wide:?}");
            }
        }
        assert!(!s.partners.is_empty(), "the test has overlapping pairs");
    }
}
