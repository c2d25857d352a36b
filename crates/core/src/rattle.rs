//! The seed's own distance-joint solver, HydroRattle (seed §3.2.1, eqs. 86-99; docs/physics.md §9): the
//! members stay free spheres, and after every sub-step their centre distances are restored by iterated
//! corrections along the old lines of centres (SHAKE, seed eqs. 88-93), then their relative velocities
//! along the new lines removed (RATTLE, eqs. 94-99). Both corrections are distributed by the inverse
//! masses, with the reduced mass `mu_ij^-1 = 1/m_i + 1/m_j`.
//!
//! Properties: the distances hold to the iteration's tolerance, and the corrections keep the linear
//! momentum, whatever the step. The constraint impulse ignores the drag: it is right while the drag
//! changes a velocity little within a step (`dt << tau`), and wrong when the drag dominates a step, where the
//! correct impulse is distributed by `(M_m + dt R)^-1` (`dhd chart`, `joints.png`). The default distance joint
//! ([`crate::body::Joint::Distance`]) builds the constraint into the coordinates instead and needs no
//! iteration.

use crate::system::{Particle, State};
use nalgebra::Vector3;

/// Relative tolerance on `|x_i - x_j|^2 - d_ij^2` and on `(x_i - x_j) . (u_i - u_j)`.
pub const TOLERANCE: f64 = 1e-13;
/// Iterations allowed for either correction.
pub const MAX_ITERATIONS: usize = 1000;

/// A correction that did not converge: the pair that was still off, and by how much (relative).
#[derive(Clone, Debug, PartialEq)]
pub struct RattleFailure {
    pub pair: (usize, usize),
    pub error: f64,
}

/// Distance constraints between the members of groups of free spheres, corrected by HydroRattle.
#[derive(Clone, Debug, PartialEq)]
pub struct Rattle {
    /// `(i, j, d_ij^2)` for every pair of members of a group.
    pairs: Vec<(usize, usize, f64)>,
    /// `1 / m_i` of every sphere.
    inverse_mass: Vec<f64>,
    /// Positions at the start of the sub-step (the old lines of centres).
    before: Vec<Vector3<f64>>,
}

impl Rattle {
    /// Holds every centre distance within each of `groups` at its value in `positions`.
    pub fn new(groups: &[Vec<usize>], particles: &[Particle], positions: &[Vector3<f64>]) -> Self {
        let mut pairs = Vec::new();
        for g in groups {
            for (k, &i) in g.iter().enumerate() {
                for &j in &g[k + 1..] {
                    pairs.push((i, j, (positions[i] - positions[j]).norm_squared()));
                }
            }
        }
        Rattle { pairs, inverse_mass: particles.iter().map(|p| 1.0 / p.mass()).collect(), before: Vec::new() }
    }

    /// Records the positions at the start of a sub-step.
    pub fn remember(&mut self, positions: &[Vector3<f64>]) {
        self.before.clear();
        self.before.extend_from_slice(positions);
    }

    /// Restores the distances after a sub-step of `h` (positions, and the velocities that moved them), then
    /// removes the relative velocities along the lines of centres. Returns the iterations of both.
    pub fn correct(&self, state: &mut State, h: f64) -> Result<(usize, usize), RattleFailure> {
        let w = &self.inverse_mass;
        let mut shake = 0;
        loop {
            let mut worst = (0.0, (0, 0));
            for &(i, j, d2) in &self.pairs {
                let s = state.positions[i] - state.positions[j];
                let off = s.norm_squared() - d2;
                if off.abs() <= TOLERANCE * d2 {
                    continue;
                }
                worst = if off.abs() / d2 > worst.0 { (off.abs() / d2, (i, j)) } else { worst };
                // seed eq. 90: lambda dt^2 = (|s|^2 - d^2) / (mu^-1 s . s_old), applied along the old line
                let old = self.before[i] - self.before[j];
                let g = off / (2.0 * (w[i] + w[j]) * s.dot(&old));
                state.positions[i] -= old * (g * w[i]);
                state.positions[j] += old * (g * w[j]);
                let (ui, uj) =
                    (state.translational(i) - old * (g * w[i] / h), state.translational(j) + old * (g * w[j] / h));
                set_translational(state, i, &ui);
                set_translational(state, j, &uj);
            }
            if worst.0 == 0.0 {
                break;
            }
            shake += 1;
            if shake >= MAX_ITERATIONS || !worst.0.is_finite() {
                return Err(RattleFailure { pair: worst.1, error: worst.0 });
            }
        }
        let mut rattle = 0;
        loop {
            let mut worst = (0.0, (0, 0));
            for &(i, j, d2) in &self.pairs {
                let s = state.positions[i] - state.positions[j];
                let (ui, uj) = (state.translational(i), state.translational(j));
                let along = s.dot(&(ui - uj));
                let scale = d2.sqrt() * (ui.norm() + uj.norm());
                if along.abs() <= TOLERANCE * scale {
                    continue;
                }
                worst = if along.abs() / scale > worst.0 { (along.abs() / scale, (i, j)) } else { worst };
                // seed eq. 99: kappa dt = s . (u_i - u_j) / (d^2 mu^-1)
                let k = along / (d2 * (w[i] + w[j]));
                set_translational(state, i, &(ui - s * (k * w[i])));
                set_translational(state, j, &(uj + s * (k * w[j])));
            }
            if worst.0 == 0.0 {
                break;
            }
            rattle += 1;
            if rattle >= MAX_ITERATIONS || !worst.0.is_finite() {
                return Err(RattleFailure { pair: worst.1, error: worst.0 });
            }
        }
        Ok((shake, rattle))
    }
}

fn set_translational(state: &mut State, i: usize, u: &Vector3<f64>) {
    state.velocity[6 * i..6 * i + 3].copy_from_slice(u.as_slice());
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    /// An unequal dimer and an L-trimer stepped freely with arbitrary velocities: after the corrections
    /// every distance is back to 1e-13, no velocity has a component along a line of centres, and the
    /// total momentum is what it was.
    #[test]
    fn corrections_restore_the_distances_and_keep_the_momentum() {
        let p = vec![Particle::sphere(1.0, 2750.0), Particle::sphere(1.5, 2750.0), Particle::sphere(1.0, 1000.0)];
        let x = vec![Vector3::new(0.0, 0.0, 0.0), Vector3::new(2.6, 0.0, 0.0), Vector3::new(0.0, 2.2, 0.3)];
        for groups in [vec![vec![0, 1]], vec![vec![0, 1, 2]]] {
            let mut rattle = Rattle::new(&groups, &p, &x);
            let mut state = State {
                positions: x.clone(),
                orientations: vec![UnitQuaternion::identity(); 3],
                velocity: (0..18).map(|k| ((k * 7 % 11) as f64 - 5.0) / 7.0).collect(),
                step: 0,
                time: 0.0,
            };
            let momentum = |s: &State| (0..3).map(|i| s.translational(i) * p[i].mass()).sum::<Vector3<f64>>();
            let h = 0.05;
            rattle.remember(&state.positions);
            for i in 0..3 {
                let u = state.translational(i);
                state.positions[i] += u * h;
            }
            let p0 = momentum(&state);
            let (shake, _) = rattle.correct(&mut state, h).expect("converges");
            assert!(shake > 0);
            for g in &groups {
                for (k, &i) in g.iter().enumerate() {
                    for &j in &g[k + 1..] {
                        let (d, d0) = ((state.positions[i] - state.positions[j]).norm(), (x[i] - x[j]).norm());
                        assert!((d / d0 - 1.0).abs() < 1e-13, "distance {i}-{j} off by {:e}", d / d0 - 1.0);
                        let along = (state.positions[i] - state.positions[j])
                            .dot(&(state.translational(i) - state.translational(j)));
                        assert!(along.abs() < 1e-12 * d0, "relative velocity along {i}-{j}: {along:e}");
                    }
                }
            }
            assert!((momentum(&state) - p0).norm() < 1e-12 * p0.norm(), "momentum kept");
        }
    }
}
