//! Contact between spheres and with planar walls: viscoelastic Hertz normal force and Coulomb-limited
//! viscous friction (docs/physics.md §6; seed eqs. 50-52, 57-58, 72, 75; Brilliantov et al. 1996). Knows
//! nothing of hydrodynamics; it is a force with a time-step limit that the simulation sub-steps for.

mod material;

pub use material::{Material, Wall};

use crate::forces::Force;
use crate::hydro::neighbors::pairs_within;
use crate::system::System;
use nalgebra::Vector3;

/// One active contact of a frame (for output): `j = None` is wall `wall`.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactRecord {
    pub i: usize,
    pub j: Option<usize>,
    pub wall: usize,
    pub overlap: f64,
    /// Normal force magnitude on `i`, N (>= 0).
    pub normal: f64,
    /// Tangential force on `i`, N.
    pub tangential: Vector3<f64>,
}

/// Contact forces for a system whose particles carry materials (`None`: that particle never touches).
pub struct Contact {
    pub materials: Vec<Option<Material>>,
    pub walls: Vec<Wall>,
    /// Sub-steps per Hertz collision time (at least 50, docs/physics.md §5.6).
    pub substeps_per_collision: f64,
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

    /// Hertz collision time at approach speed `v` (§6): `2.87 (m^2 / (R E*^2 v))^(1/5)`.
    fn duration(&self, v: f64) -> f64 {
        2.87 * (self.m_eff * self.m_eff / (self.r_eff * self.e_star * self.e_star * v)).powf(0.2)
    }

    /// The approach speed whose Hertz maximum overlap is `xi`: a resting contact's time scale.
    fn speed_for_overlap(&self, xi: f64) -> f64 {
        (16.0 * self.e_star * self.r_eff.sqrt() * xi.powf(2.5) / (15.0 * self.m_eff)).sqrt()
    }
}

impl Contact {
    fn pair(&self, sys: &System, i: usize, j: usize) -> Option<Pair> {
        let (mi, mj) = (self.materials[i].as_ref()?, self.materials[j].as_ref()?);
        let (pi, pj) = (&sys.particles[i], &sys.particles[j]);
        let r_eff = pi.radius * pj.radius / (pi.radius + pj.radius);
        let m_eff = pi.mass() * pj.mass() / (pi.mass() + pj.mass());
        Some(Pair::new(mi, mj, r_eff, m_eff))
    }

    fn wall_pair(&self, sys: &System, i: usize, w: &Wall) -> Option<Pair> {
        let m = self.materials[i].as_ref()?;
        Some(Pair::new(m, &w.material, sys.particles[i].radius, sys.particles[i].mass()))
    }

    /// Sphere pairs that touch or may touch within `horizon` seconds.
    fn candidates(&self, sys: &System, horizon: f64) -> Vec<(usize, usize)> {
        let s = &sys.state;
        let radii = sys.radii();
        let vmax = (0..sys.len()).map(|i| s.translational(i).norm()).fold(0.0, f64::max);
        let margin = 2.0 * vmax * horizon;
        let amax = radii.iter().cloned().fold(0.0, f64::max);
        pairs_within(&s.positions, &radii, 2.0 * amax + margin, |a, b| a + b + margin)
            .into_iter()
            .filter(|&(i, j)| self.materials[i].is_some() && self.materials[j].is_some())
            .collect()
    }

    /// Every active contact with its forces. The force on sphere `i` of pair `(i, j)`, with `n = (x_i - x_j)/r`:
    /// normal `F_n n`, tangential `F_t` on the contact-point slip `g_t` (seed eq. 50-52); the torques are
    /// `-a_i n x F_t` on `i` and `-a_j n x F_t` on `j` (seed eqs. 57-58), and `j` gets `-F`.
    pub fn contacts(&self, sys: &System) -> Vec<ContactRecord> {
        let s = &sys.state;
        let mut out = Vec::new();
        for (i, j) in self.candidates(sys, 0.0) {
            let d = s.positions[i] - s.positions[j];
            let r = d.norm();
            let (ai, aj) = (sys.particles[i].radius, sys.particles[j].radius);
            let xi = ai + aj - r;
            if xi <= 0.0 || r == 0.0 {
                continue;
            }
            let n = d / r;
            let g = s.translational(i) - s.translational(j) - (s.angular(i) * ai + s.angular(j) * aj).cross(&n);
            let pair = self.pair(sys, i, j).expect("candidates have materials");
            out.push(record(i, Some(j), 0, &pair, xi, n, g));
        }
        for (wi, w) in self.walls.iter().enumerate() {
            for i in 0..sys.len() {
                let Some(pair) = self.wall_pair(sys, i, w) else { continue };
                let a = sys.particles[i].radius;
                let xi = a - (s.positions[i] - w.point).dot(&w.normal);
                if xi <= 0.0 {
                    continue;
                }
                let n = w.normal;
                let g = s.translational(i) - (s.angular(i) * a).cross(&n);
                out.push(record(i, None, wi, &pair, xi, n, g));
            }
        }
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
        for (i, j) in self.candidates(sys, dt) {
            let d = s.positions[i] - s.positions[j];
            let r = d.norm();
            let gap = r - sys.particles[i].radius - sys.particles[j].radius;
            let vn = -(s.translational(i) - s.translational(j)).dot(&(d / r));
            if let Some(p) = self.pair(sys, i, j) {
                consider(&p, gap, vn);
            }
        }
        for w in &self.walls {
            for i in 0..sys.len() {
                let Some(p) = self.wall_pair(sys, i, w) else { continue };
                let gap = (s.positions[i] - w.point).dot(&w.normal) - sys.particles[i].radius;
                consider(&p, gap, -s.translational(i).dot(&w.normal));
            }
        }
        tmin.is_finite().then(|| tmin / self.substeps_per_collision)
    }
}

fn record(
    i: usize,
    j: Option<usize>,
    wall: usize,
    pair: &Pair,
    xi: f64,
    n: Vector3<f64>,
    g: Vector3<f64>,
) -> ContactRecord {
    let xi_dot = -g.dot(&n);
    let fnorm = pair.normal(xi, xi_dot);
    let gt = g - n * g.dot(&n);
    let slip = gt.norm();
    let tangential =
        if slip > 0.0 { -gt / slip * (pair.gamma_t * slip).min(pair.friction * fnorm) } else { Vector3::zeros() };
    ContactRecord { i, j, wall, overlap: xi, normal: fnorm, tangential }
}

impl Contact {
    /// Normal directions of a record (from `j` or the wall to `i`).
    fn normal_of(&self, sys: &System, c: &ContactRecord) -> Vector3<f64> {
        match c.j {
            Some(j) => (sys.state.positions[c.i] - sys.state.positions[j]).normalize(),
            None => self.walls[c.wall].normal,
        }
    }
}

impl Contact {
    /// Total contact force on each particle (3 per particle), from a list of contacts.
    pub fn per_particle(&self, sys: &System, contacts: &[ContactRecord]) -> Vec<f64> {
        let mut f = vec![0.0; 3 * sys.len()];
        for c in contacts {
            let v = self.normal_of(sys, c) * c.normal + c.tangential;
            for k in 0..3 {
                f[3 * c.i + k] += v[k];
                if let Some(j) = c.j {
                    f[3 * j + k] -= v[k];
                }
            }
        }
        f
    }

    /// Positions of the two ends of a contact for drawing: centre of `i`, and centre of `j` or the
    /// contact point on the wall.
    pub fn ends(&self, sys: &System, c: &ContactRecord) -> (Vector3<f64>, Vector3<f64>) {
        let xi = sys.state.positions[c.i];
        match c.j {
            Some(j) => (xi, sys.state.positions[j]),
            None => (xi, xi - self.walls[c.wall].normal * sys.particles[c.i].radius),
        }
    }
}

impl Force for Contact {
    fn name(&self) -> &'static str {
        "contact"
    }

    /// Each pair is computed once and its forces applied with opposite signs: Newton's third law holds
    /// exactly.
    fn add(&self, sys: &System, q: &mut [f64]) {
        for c in self.contacts(sys) {
            let n = self.normal_of(sys, &c);
            let f = n * c.normal + c.tangential;
            let ti = -n.cross(&c.tangential) * sys.particles[c.i].radius;
            for k in 0..3 {
                q[6 * c.i + k] += f[k];
                q[6 * c.i + 3 + k] += ti[k];
            }
            if let Some(j) = c.j {
                let tj = -n.cross(&c.tangential) * sys.particles[j].radius;
                for k in 0..3 {
                    q[6 * j + k] -= f[k];
                    q[6 * j + 3 + k] += tj[k];
                }
            }
        }
    }

    /// Hertz elastic energy `8/15 E* sqrt(R) xi^5/2` summed over the active contacts (§6); the
    /// viscoelastic damping and friction are dissipative and have none.
    fn energy(&self, sys: &System) -> f64 {
        let s = &sys.state;
        let hertz = |p: &Pair, xi: f64| 8.0 / 15.0 * p.e_star * p.r_eff.sqrt() * xi.powf(2.5);
        let mut e = 0.0;
        for (i, j) in self.candidates(sys, 0.0) {
            let xi = sys.particles[i].radius + sys.particles[j].radius - (s.positions[i] - s.positions[j]).norm();
            if xi > 0.0 {
                e += hertz(&self.pair(sys, i, j).expect("candidates have materials"), xi);
            }
        }
        for w in &self.walls {
            for i in 0..sys.len() {
                let Some(pair) = self.wall_pair(sys, i, w) else { continue };
                let xi = sys.particles[i].radius - (s.positions[i] - w.point).dot(&w.normal);
                if xi > 0.0 {
                    e += hertz(&pair, xi);
                }
            }
        }
        e
    }

    fn step_limit(&self, sys: &System, dt: f64) -> Option<f64> {
        Contact::step_limit(self, sys, dt)
    }
}
