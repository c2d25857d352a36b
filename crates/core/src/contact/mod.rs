//! Contact between spheres and with fixed surfaces (plane walls, a collector ball): viscoelastic Hertz normal force and Coulomb-limited
//! viscous friction (docs/physics.md §6; seed eqs. 50-52, 57-58, 72, 75; Brilliantov et al. 1996). Knows
//! nothing of hydrodynamics; it is a force with a time-step limit that the simulation sub-steps for.

mod material;
#[cfg(test)]
mod tests;

pub use material::{Material, Wall};

use crate::forces::Force;
use crate::geometry::CellList;
use crate::system::System;
use nalgebra::Vector3;
use std::sync::Mutex;

/// One active contact of a frame (for output): `j = None` is wall `wall`.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactRecord {
    pub i: usize,
    pub j: Option<usize>,
    pub wall: usize,
    pub overlap: f64,
    /// Unit normal from `j` (or the wall) to `i`.
    pub direction: Vector3<f64>,
    /// Normal force magnitude on `i`, N (>= 0).
    pub normal: f64,
    /// Tangential force on `i`, N.
    pub tangential: Vector3<f64>,
}

impl ContactRecord {
    /// The force on `i` (`j` gets its opposite), N.
    pub fn force(&self) -> Vector3<f64> {
        self.direction * self.normal + self.tangential
    }

    /// The two ends of the contact for drawing: the centre of `i`, and the centre of `j` or the contact
    /// point on the wall.
    pub fn ends(&self, sys: &System) -> (Vector3<f64>, Vector3<f64>) {
        let xi = sys.state.positions[self.i];
        match self.j {
            Some(j) => (xi, sys.state.positions[j]),
            None => (xi, xi - self.direction * sys.particles[self.i].radius),
        }
    }
}

/// Total contact force on each of `n` particles (3 per particle), from a list of contacts.
pub fn per_particle(n: usize, contacts: &[ContactRecord]) -> Vec<f64> {
    let mut f = vec![0.0; 3 * n];
    for c in contacts {
        let v = c.force();
        for k in 0..3 {
            f[3 * c.i + k] += v[k];
            if let Some(j) = c.j {
                f[3 * j + k] -= v[k];
            }
        }
    }
    f
}

/// Contact forces for a system whose particles carry materials (`None`: that particle never touches).
pub struct Contact {
    pub materials: Vec<Option<Material>>,
    pub walls: Vec<Wall>,
    /// Sub-steps per Hertz collision time (at least 50, docs/physics.md §5.6).
    pub substeps_per_collision: f64,
    /// Neighbour search, kept from one call to the next (a force is shared, hence the lock; it is never
    /// contended, the simulation calls one force at a time).
    cells: Mutex<CellList>,
}

/// Effective contact constants of a pair (§6): `E*`, `R_eff`, `m_eff`, damping `A`, friction, `gamma_t`.
struct Pair {
    e_star: f64,
    r_eff: f64,
    m_eff: f64,
    damping: f64,
    friction: f64,
    gamma_t: f64,
}

impl Pair {
    fn new(a: &Material, b: &Material, r_eff: f64, m_eff: f64) -> Self {
        Pair {
            e_star: 1.0 / ((1.0 - a.poisson * a.poisson) / a.young + (1.0 - b.poisson * b.poisson) / b.young),
            r_eff,
            m_eff,
            damping: 0.5 * (a.damping + b.damping),
            friction: 0.5 * (a.friction + b.friction),
            gamma_t: 0.5 * (a.tangential_damping + b.tangential_damping),
        }
    }

    /// Normal force magnitude `4/3 E* sqrt(R) (xi^3/2 + A sqrt(xi) dxi/dt)`, clamped at 0 (§6).
    fn normal(&self, xi: f64, xi_dot: f64) -> f64 {
        (4.0 / 3.0 * self.e_star * self.r_eff.sqrt() * (xi.powf(1.5) + self.damping * xi.sqrt() * xi_dot)).max(0.0)
    }

    /// Hertz elastic energy `8/15 E* sqrt(R) xi^5/2` (§6).
    fn energy(&self, xi: f64) -> f64 {
        8.0 / 15.0 * self.e_star * self.r_eff.sqrt() * xi.powf(2.5)
    }

    /// Hertz collision time at approach speed `v` (§6): `2.87 (m^2 / (R E*^2 v))^(1/5)`.
    fn duration(&self, v: f64) -> f64 {
        2.87 * (self.m_eff * self.m_eff / (self.r_eff * self.e_star * self.e_star * v)).powf(0.2)
    }

    /// The approach speed whose Hertz maximum overlap is `xi`: a resting contact's time scale.
    fn speed_for_overlap(&self, xi: f64) -> f64 {
        (16.0 * self.e_star * self.r_eff.sqrt() * xi.powf(2.5) / (15.0 * self.m_eff)).sqrt()
    }

    /// The contact of `i` with `j` (or a wall) at overlap `xi > 0` along `n`, contact-point velocity `g`.
    /// The force on `i` is normal `F_n n` plus tangential `F_t` on the slip `g_t` (seed eqs. 50-52).
    fn record(
        &self,
        i: usize,
        j: Option<usize>,
        wall: usize,
        xi: f64,
        n: Vector3<f64>,
        g: Vector3<f64>,
    ) -> ContactRecord {
        let fnorm = self.normal(xi, -g.dot(&n));
        let gt = g - n * g.dot(&n);
        let slip = gt.norm();
        let tangential =
            if slip > 0.0 { -gt / slip * (self.gamma_t * slip).min(self.friction * fnorm) } else { Vector3::zeros() };
        ContactRecord { i, j, wall, overlap: xi, direction: n, normal: fnorm, tangential }
    }
}

impl Contact {
    pub fn new(materials: Vec<Option<Material>>, walls: Vec<Wall>, substeps_per_collision: f64) -> Self {
        Contact { materials, walls, substeps_per_collision, cells: Mutex::new(CellList::new()) }
    }

    fn pair(&self, sys: &System, i: usize, j: usize) -> Option<Pair> {
        let (mi, mj) = (self.materials[i].as_ref()?, self.materials[j].as_ref()?);
        // members of one rigid body cannot approach each other, and sticky spheres merge instead (§9)
        if sys.kinematics.body_of(i).is_some() && sys.kinematics.body_of(i) == sys.kinematics.body_of(j) {
            return None;
        }
        if self.glue(sys, i, j) {
            return None;
        }
        let (pi, pj) = (&sys.particles[i], &sys.particles[j]);
        let r_eff = pi.radius * pj.radius / (pi.radius + pj.radius);
        let m_eff = pi.mass() * pj.mass() / (pi.mass() + pj.mass());
        Some(Pair::new(mi, mj, r_eff, m_eff))
    }

    /// Whether spheres `i` and `j` merge when they touch: both sticky and neither fixed.
    fn glue(&self, sys: &System, i: usize, j: usize) -> bool {
        let sticky = |k: usize| self.materials[k].as_ref().is_some_and(|m| m.sticky) && !sys.kinematics.is_fixed(k);
        sticky(i) && sticky(j)
    }

    /// Whether any sphere has a sticky material.
    pub fn has_sticky(&self) -> bool {
        self.materials.iter().flatten().any(|m| m.sticky)
    }

    /// The pairs of sticky spheres of different bodies (or free) that touch or overlap, in a fixed order:
    /// the merges of [`crate::simulation::Simulation`].
    pub fn sticky_contacts(&self, sys: &System) -> Vec<(usize, usize)> {
        let s = &sys.state;
        let a = |i: usize| sys.particles[i].radius;
        let amax = sys.particles.iter().map(|p| p.radius).fold(0.0, f64::max);
        let mut cells = self.cells.lock().unwrap_or_else(|e| e.into_inner());
        let kin = &sys.kinematics;
        cells
            .pairs_within(&s.positions, 2.0 * amax, |i, j| a(i) + a(j))
            .iter()
            .copied()
            .filter(|&(i, j)| self.glue(sys, i, j) && (kin.body_of(i).is_none() || kin.body_of(i) != kin.body_of(j)))
            .collect()
    }

    /// The shortest Hertz collision time (§6) of sphere `i` at approach speed `v`: against a sphere like it
    /// and against each contact wall; `None` if it has no material. What `dt` must resolve where it collides.
    pub fn shortest_collision(&self, sys: &System, i: usize, v: f64) -> Option<f64> {
        let m = self.materials[i].as_ref()?;
        let (a, mass) = (sys.particles[i].radius, sys.particles[i].mass());
        let like = Pair::new(m, m, a / 2.0, mass / 2.0).duration(v);
        Some(self.walls.iter().filter_map(|w| self.wall_pair(sys, i, w)).map(|p| p.duration(v)).fold(like, f64::min))
    }

    fn wall_pair(&self, sys: &System, i: usize, w: &Wall) -> Option<Pair> {
        let m = self.materials[i].as_ref()?;
        let a = sys.particles[i].radius;
        Some(Pair::new(m, &w.material, w.surface.contact_radius(a), sys.particles[i].mass()))
    }

    /// Calls `f(i, j, pair)` for the sphere pairs with materials that touch or may touch within `horizon`
    /// seconds, in a fixed order.
    fn for_candidates(&self, sys: &System, horizon: f64, mut f: impl FnMut(usize, usize, Pair)) {
        let s = &sys.state;
        let vmax = (0..sys.len()).map(|i| s.translational(i).norm()).fold(0.0, f64::max);
        let margin = 2.0 * vmax * horizon;
        let a = |i: usize| sys.particles[i].radius;
        let amax = sys.particles.iter().map(|p| p.radius).fold(0.0, f64::max);
        let mut cells = self.cells.lock().unwrap_or_else(|e| e.into_inner());
        for &(i, j) in cells.pairs_within(&s.positions, 2.0 * amax + margin, |i, j| a(i) + a(j) + margin) {
            if let Some(p) = self.pair(sys, i, j) {
                f(i, j, p);
            }
        }
    }

    /// Calls `f(i, wall, pair, gap)` for every sphere with a material and every wall (gap: surface to wall).
    fn for_walls(&self, sys: &System, mut f: impl FnMut(usize, usize, Pair, f64)) {
        for (wi, w) in self.walls.iter().enumerate() {
            for i in 0..sys.len() {
                let Some(pair) = self.wall_pair(sys, i, w) else { continue };
                f(i, wi, pair, w.surface.height(&sys.state.positions[i]) - sys.particles[i].radius);
            }
        }
    }

    /// Calls `f` on every active contact with its forces. For pair `(i, j)`, with `n = (x_i - x_j)/r`, `g`
    /// is the velocity of the contact point of `i` relative to `j`; the torques are `-a_i n x F_t` on `i`
    /// and `-a_j n x F_t` on `j` (seed eqs. 57-58), and `j` gets `-F`.
    fn each_contact(&self, sys: &System, mut f: impl FnMut(ContactRecord)) {
        let s = &sys.state;
        self.for_candidates(sys, 0.0, |i, j, pair| {
            let d = s.positions[i] - s.positions[j];
            let r = d.norm();
            let (ai, aj) = (sys.particles[i].radius, sys.particles[j].radius);
            let xi = ai + aj - r;
            if xi > 0.0 && r > 0.0 {
                let n = d / r;
                let g = s.translational(i) - s.translational(j) - (s.angular(i) * ai + s.angular(j) * aj).cross(&n);
                f(pair.record(i, Some(j), 0, xi, n, g));
            }
        });
        self.for_walls(sys, |i, wi, pair, gap| {
            if gap < 0.0 {
                let n = self.walls[wi].surface.normal(&s.positions[i]);
                let g = s.translational(i) - (s.angular(i) * sys.particles[i].radius).cross(&n);
                f(pair.record(i, None, wi, -gap, n, g));
            }
        });
    }

    /// Every active contact with its forces (see [`Contact::each_contact`] for the conventions).
    pub fn contacts(&self, sys: &System) -> Vec<ContactRecord> {
        let mut out = Vec::new();
        self.each_contact(sys, |c| out.push(c));
        out
    }

    /// Largest step that resolves every contact active or starting within `dt`: `t_c / substeps_per_collision`
    /// for the shortest collision, `t_c` from the Hertz estimate at the pair's approach speed (or, for a
    /// resting contact, the speed whose Hertz overlap equals its overlap). `None` if no contact is near.
    pub fn step_limit(&self, sys: &System, dt: f64) -> Option<f64> {
        let s = &sys.state;
        let mut tmin = f64::INFINITY;
        let mut consider = |pair: &Pair, gap: f64, vn: f64| {
            // vn > 0: approaching
            if gap > 0.0 && vn * dt < gap {
                return;
            }
            let v = vn.abs().max(pair.speed_for_overlap((-gap).max(0.0))).max(1e-12);
            tmin = tmin.min(pair.duration(v));
        };
        self.for_candidates(sys, dt, |i, j, pair| {
            let d = s.positions[i] - s.positions[j];
            let r = d.norm();
            let gap = r - sys.particles[i].radius - sys.particles[j].radius;
            consider(&pair, gap, -(s.translational(i) - s.translational(j)).dot(&(d / r)));
        });
        self.for_walls(sys, |i, wi, pair, gap| {
            consider(&pair, gap, -s.translational(i).dot(&self.walls[wi].surface.normal(&s.positions[i])))
        });
        tmin.is_finite().then(|| tmin / self.substeps_per_collision)
    }
}

impl Force for Contact {
    fn name(&self) -> &'static str {
        "contact"
    }

    /// Each pair is computed once and its forces applied with opposite signs: Newton's third law holds
    /// exactly.
    fn add(&self, sys: &System, q: &mut [f64]) {
        self.each_contact(sys, |c| {
            let f = c.force();
            let t = -c.direction.cross(&c.tangential);
            let ti = t * sys.particles[c.i].radius;
            for k in 0..3 {
                q[6 * c.i + k] += f[k];
                q[6 * c.i + 3 + k] += ti[k];
            }
            if let Some(j) = c.j {
                let tj = t * sys.particles[j].radius;
                for k in 0..3 {
                    q[6 * j + k] -= f[k];
                    q[6 * j + 3 + k] += tj[k];
                }
            }
        });
    }

    /// Hertz elastic energy `8/15 E* sqrt(R) xi^5/2` summed over the active contacts (§6); the
    /// viscoelastic damping and friction are dissipative and have none.
    fn energy(&self, sys: &System) -> f64 {
        let s = &sys.state;
        let mut e = 0.0;
        self.for_candidates(sys, 0.0, |i, j, pair| {
            let xi = sys.particles[i].radius + sys.particles[j].radius - (s.positions[i] - s.positions[j]).norm();
            if xi > 0.0 {
                e += pair.energy(xi);
            }
        });
        self.for_walls(sys, |_, _, pair, gap| {
            if gap < 0.0 {
                e += pair.energy(-gap);
            }
        });
        e
    }

    fn step_limit(&self, sys: &System, dt: f64) -> Option<f64> {
        Contact::step_limit(self, sys, dt)
    }
}
