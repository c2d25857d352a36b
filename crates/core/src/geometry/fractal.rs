//! Fractal aggregates of equal touching spheres by tunable particle-cluster aggregation (Filippov, Zurita &
//! Rosner, J. Colloid Interface Sci. 229 (2000) 261; docs/physics.md §9): every sphere added keeps the
//! fractal law `N = k_f (R_g / a)^D_f` exact, `R_g^2 = (1/N) sum |x_i - X|^2` over the centres.
//!
//! Adding sphere `N + 1` at distance `Gamma` from the centre of mass `X` of `N` gives
//! `(N + 1) R_g,N+1^2 = N R_g,N^2 + N Gamma^2 / (N + 1)`, so the law fixes
//! `Gamma^2 = (N + 1) / N [(N + 1) R_g,N+1^2 - N R_g,N^2]` (with the cluster's actual `R_g,N`, so rounding does
//! not accumulate). The new sphere goes on the circle where the sphere of radius `Gamma` about `X` meets the
//! sphere of radius `2a` about a member, at a random angle, if it overlaps no other member. Two touching
//! spheres have `R_g = a` whatever the law says, so the law holds from three spheres on.

use nalgebra::Vector3;
use rand::Rng;

/// Why an aggregate could not be built.
#[derive(Debug, Clone, PartialEq)]
pub enum FractalError {
    /// The law asks a sphere to come closer to the centre of mass than the cluster allows (`Gamma^2 <= 0`):
    /// `k_f` too large or `D_f` too small for touching spheres.
    Unreachable { size: usize },
    /// No place on any candidate circle was free after many restarts: `D_f` too large for `k_f`.
    Crowded { size: usize },
}

impl std::fmt::Display for FractalError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FractalError::Unreachable { size } => write!(
                f,
                "the fractal law cannot be met by touching spheres at {size} spheres (the new sphere would have \
                 to be closer to the centre than any member allows): lower prefactor or raise fractal_dimension"
            ),
            FractalError::Crowded { size } => write!(
                f,
                "no free place for sphere {size} on the shell the fractal law asks for: lower fractal_dimension or \
                 raise prefactor"
            ),
        }
    }
}

/// `count` centres of touching spheres of radius `a` about the origin (centre of mass at 0), with
/// `count = k_f (R_g / a)^D_f` exact (to round-off) for every size from 3 on; connected, without overlap.
pub fn tunable_particle_cluster(
    count: usize,
    a: f64,
    fractal_dimension: f64,
    prefactor: f64,
    rng: &mut impl Rng,
) -> Result<Vec<Vector3<f64>>, FractalError> {
    const RESTARTS: usize = 200;
    let mut last = FractalError::Crowded { size: 0 };
    for _ in 0..RESTARTS {
        match attempt(count, a, fractal_dimension, prefactor, rng) {
            Ok(mut x) => {
                let c = centre(&x);
                x.iter_mut().for_each(|p| *p -= c);
                return Ok(x);
            }
            Err(e @ FractalError::Unreachable { .. }) => return Err(e),
            Err(e) => last = e,
        }
    }
    Err(last)
}

fn attempt(count: usize, a: f64, df: f64, kf: f64, rng: &mut impl Rng) -> Result<Vec<Vector3<f64>>, FractalError> {
    const ANGLES: usize = 64;
    let mut x = vec![Vector3::zeros()];
    if count > 1 {
        x.push(random_unit(rng) * (2.0 * a));
    }
    let ideal_rg2 = |n: usize| a * a * (n as f64 / kf).powf(2.0 / df);
    while x.len() < count {
        let n = x.len();
        let c = centre(&x);
        let rg2 = x.iter().map(|p| (p - c).norm_squared()).sum::<f64>() / n as f64;
        let nf = n as f64;
        let gamma2 = (nf + 1.0) / nf * ((nf + 1.0) * ideal_rg2(n + 1) - nf * rg2);
        if gamma2 <= 0.0 {
            return Err(FractalError::Unreachable { size: n + 1 });
        }
        let gamma = gamma2.sqrt();
        // members whose sphere of radius 2a meets the shell of radius gamma about the centre
        let mut candidates: Vec<usize> =
            (0..n).filter(|&j| ((x[j] - c).norm() - gamma).abs() <= 2.0 * a * (1.0 - 1e-12)).collect();
        let mut placed = None;
        while placed.is_none() && !candidates.is_empty() {
            let j = candidates.swap_remove(rng.random_range(0..candidates.len()));
            for _ in 0..ANGLES {
                let Some(p) = on_circle(&c, gamma, &x[j], 2.0 * a, rng) else { break };
                if x.iter().all(|q| (p - q).norm() >= 2.0 * a * (1.0 - 1e-12)) {
                    placed = Some(p);
                    break;
                }
            }
        }
        match placed {
            Some(p) => x.push(p),
            None => return Err(FractalError::Crowded { size: n + 1 }),
        }
    }
    Ok(x)
}

/// `count` centres as [`tunable_particle_cluster`], built the way FracVAL does (Moran et al., Comput. Phys.
/// Commun. 239 (2019) 225): particle-cluster subclusters of about `SUBCLUSTER` spheres, then merged pairwise,
/// the two closest in size first, by tunable cluster-cluster aggregation (Filippov et al. 2000). Each merge of
/// `N_1` and `N_2` spheres puts the centres of mass at the distance `Gamma` that keeps the law for
/// `N = N_1 + N_2`, `N R_g^2 = N_1 R_g,1^2 + N_2 R_g,2^2 + (N_1 N_2 / N) Gamma^2`, with the clusters touching and
/// not overlapping. The law then holds for every subcluster and merged cluster, and the structure is
/// self-similar: particle-cluster growth alone matches `R_g` with a denser core and a stringy rim.
pub fn tunable_cluster_cluster(
    count: usize,
    a: f64,
    fractal_dimension: f64,
    prefactor: f64,
    rng: &mut impl Rng,
) -> Result<Vec<Vector3<f64>>, FractalError> {
    const SUBCLUSTER: usize = 8;
    if count <= SUBCLUSTER {
        return tunable_particle_cluster(count, a, fractal_dimension, prefactor, rng);
    }
    let groups = count.div_ceil(SUBCLUSTER);
    let mut clusters = Vec::with_capacity(groups);
    for g in 0..groups {
        let size = count / groups + usize::from(g < count % groups);
        clusters.push(tunable_particle_cluster(size, a, fractal_dimension, prefactor, rng)?);
    }
    while clusters.len() > 1 {
        clusters.sort_by_key(|c| std::cmp::Reverse(c.len()));
        let mut next = Vec::with_capacity(clusters.len().div_ceil(2));
        let mut it = clusters.into_iter();
        while let Some(first) = it.next() {
            match it.next() {
                Some(second) => next.push(merge(&first, &second, a, fractal_dimension, prefactor, rng)?),
                None => next.push(first),
            }
        }
        clusters = next;
    }
    Ok(clusters.pop().expect("one cluster"))
}

/// Two clusters (each about its centre of mass) joined at the distance the law asks for, about the new
/// centre of mass.
fn merge(
    one: &[Vector3<f64>],
    two: &[Vector3<f64>],
    a: f64,
    df: f64,
    kf: f64,
    rng: &mut impl Rng,
) -> Result<Vec<Vector3<f64>>, FractalError> {
    const TRIES: usize = 400;
    const SPINS: usize = 24;
    let (n1, n2) = (one.len() as f64, two.len() as f64);
    let n = n1 + n2;
    let (r1, r2) = (radius_of_gyration(one), radius_of_gyration(two));
    let ideal = a * (n / kf).powf(1.0 / df);
    let gamma2 = n / (n1 * n2) * (n * ideal * ideal - n1 * r1 * r1 - n2 * r2 * r2);
    let size = one.len() + two.len();
    if gamma2 <= 0.0 {
        return Err(FractalError::Unreachable { size });
    }
    let gamma = gamma2.sqrt();
    let touch = 2.0 * a;
    for _ in 0..TRIES {
        // a pair (i of one, j of two) that can touch with the centres gamma apart: sphere j's centre p must
        // be 2a from x_i, and e_j from the second centre c, which is gamma from the origin
        let i = rng.random_range(0..one.len());
        let j = rng.random_range(0..two.len());
        let (d, e) = (one[i].norm(), two[j].norm());
        let lo = (d - touch).abs().max((gamma - e).abs());
        let hi = (d + touch).min(gamma + e);
        if lo >= hi {
            continue;
        }
        let rho = rng.random_range(lo..hi);
        let Some(p) = on_circle(&Vector3::zeros(), rho, &one[i], touch, rng) else { continue };
        let Some(c) = on_circle(&Vector3::zeros(), gamma, &p, e, rng) else { continue };
        // turn the second cluster so that its sphere j lands on p, then spin it about that axis
        let want = p - c;
        let base = if e > 0.0 {
            nalgebra::Rotation3::rotation_between(&two[j], &want).unwrap_or_else(|| {
                nalgebra::Rotation3::from_axis_angle(&perpendicular_axis(&two[j]), std::f64::consts::PI)
            })
        } else {
            nalgebra::Rotation3::identity()
        };
        let axis = nalgebra::Unit::new_normalize(if e > 0.0 { want } else { Vector3::z() });
        for _ in 0..SPINS {
            let spin = nalgebra::Rotation3::from_axis_angle(&axis, rng.random_range(0.0..std::f64::consts::TAU));
            let turn = spin * base;
            let placed: Vec<Vector3<f64>> = two.iter().map(|y| c + turn * y).collect();
            let free = placed.iter().all(|q| one.iter().all(|x| (q - x).norm() >= touch * (1.0 - 1e-12)));
            if free {
                let mut all: Vec<Vector3<f64>> = one.iter().copied().chain(placed).collect();
                let g = centre(&all);
                all.iter_mut().for_each(|x| *x -= g);
                return Ok(all);
            }
        }
    }
    Err(FractalError::Crowded { size })
}

/// A random point at distance `r1` from `c1` and `r2` from `c2`, if the two spheres meet.
fn on_circle(c1: &Vector3<f64>, r1: f64, c2: &Vector3<f64>, r2: f64, rng: &mut impl Rng) -> Option<Vector3<f64>> {
    let d = c2 - c1;
    let dn = d.norm();
    if dn == 0.0 {
        return None;
    }
    let e = d / dn;
    let t = (r1 * r1 - r2 * r2 + dn * dn) / (2.0 * dn);
    let rho2 = r1 * r1 - t * t;
    if rho2 < 0.0 {
        return None;
    }
    let (u, v) = perpendiculars(&e);
    let phi = rng.random_range(0.0..std::f64::consts::TAU);
    Some(c1 + e * t + (u * phi.cos() + v * phi.sin()) * rho2.sqrt())
}

fn perpendicular_axis(e: &Vector3<f64>) -> nalgebra::Unit<Vector3<f64>> {
    nalgebra::Unit::new_normalize(perpendiculars(&e.normalize()).0)
}

/// The mean of the centres.
pub fn centre(x: &[Vector3<f64>]) -> Vector3<f64> {
    x.iter().sum::<Vector3<f64>>() / x.len() as f64
}

/// The radius of gyration of the centres, `sqrt((1/N) sum |x_i - X|^2)`.
pub fn radius_of_gyration(x: &[Vector3<f64>]) -> f64 {
    let c = centre(x);
    (x.iter().map(|p| (p - c).norm_squared()).sum::<f64>() / x.len() as f64).sqrt()
}

fn random_unit(rng: &mut impl Rng) -> Vector3<f64> {
    let z: f64 = rng.random_range(-1.0..1.0);
    let phi = rng.random_range(0.0..std::f64::consts::TAU);
    let s = (1.0 - z * z).sqrt();
    Vector3::new(s * phi.cos(), s * phi.sin(), z)
}

/// Two unit vectors perpendicular to `e` and to each other.
fn perpendiculars(e: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let helper = if e.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let u = e.cross(&helper).normalize();
    (u, e.cross(&u))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn law_holds_at_every_size_without_overlap_and_connected() {
        let a = 1e-6;
        for (df, kf) in [(1.8, 1.3), (2.2, 1.1), (2.6, 0.9)] {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
            let x = tunable_particle_cluster(150, a, df, kf, &mut rng).expect("aggregate");
            // the law at every size: the first n spheres are the aggregate of n
            for n in 3..=x.len() {
                let rg = radius_of_gyration(&x[..n]);
                let law = kf * (rg / a).powf(df);
                assert!((law / n as f64 - 1.0).abs() < 1e-10, "D_f {df}: N = {n}, k_f (R_g/a)^D_f = {law}");
            }
            let mut touching = vec![false; x.len()];
            touching[0] = true;
            for i in 0..x.len() {
                for j in 0..i {
                    let r = (x[i] - x[j]).norm() / (2.0 * a);
                    assert!(r >= 1.0 - 1e-10, "D_f {df}: spheres {i} and {j} overlap, r / 2a = {r}");
                    if r < 1.0 + 1e-9 && touching[j] {
                        touching[i] = true;
                    }
                }
            }
            // each sphere touches an earlier one (in the order of addition), so the aggregate is connected
            assert!(touching.iter().all(|&t| t), "D_f {df}: not connected");
        }
    }

    #[test]
    fn impossible_laws_are_reported() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        // k_f = 10 asks 3 spheres to sit inside R_g < a
        assert!(matches!(
            tunable_particle_cluster(10, 1.0, 1.8, 10.0, &mut rng),
            Err(FractalError::Unreachable { size: 3 })
        ));
    }
}
