//! Electrostatic double-layer repulsion (docs/physics.md §11.1) between charged spheres and between a sphere
//! and a charged wall or collector, in the linear superposition approximation (Bell, Levine & McCartney 1970; Gregory
//! 1975) with Derjaguin's approximation:
//! `U(h) = 64 pi eps (kT / (z e))^2 G_i G_j R exp(-kappa h)`, `G = tanh(z e psi / (4 kT))`,
//! `R = a_i a_j / (a_i + a_j)` for two spheres (and a sphere and the collector) and `a_i` for a sphere and a wall, `h` the surface gap,
//! `kappa` the inverse Debye length. Valid for `kappa a >> 1` and gaps beyond a Debye length or so (the
//! overlap of the two double layers is weak there), for a symmetric `z:z` electrolyte at any surface
//! potential. At overlap (`h < 0`) the force is held at its contact value. Pairs with gaps beyond
//! `CUTOFF` Debye lengths (`exp(-CUTOFF)` of the contact value) are skipped.
//!
//! [`Potential::Constant`]: Hogg, Healy & Fuerstenau's (1966) constant-potential form of the linearised
//! Poisson-Boltzmann equation, with Derjaguin's approximation and `x = exp(-kappa h)`:
//! `U = pi eps R [2 psi_1 psi_2 ln((1 + x) / (1 - x)) + (psi_1^2 + psi_2^2) ln(1 - x^2)]`, for potentials
//! below about 25 mV. Far apart both forms are `4 pi eps R psi_1 psi_2 exp(-kappa h)`; near contact the surfaces'
//! charges adjust: equal potentials repel less than by linear superposition (to `4 pi eps R psi^2 ln 2` at contact)
//! and unequal ones attract. Its energy diverges logarithmically at contact, so gaps below
//! `CONTACT_FLOOR` Debye lengths are seen as that, the force held and the energy continued linearly.

use super::gaps::{add_central, each_gap, Other};
use super::Force;
use crate::geometry::{CellList, Surface};
use crate::system::System;
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::sync::Mutex;

/// Elementary charge, C.
const E: f64 = 1.602_176_634e-19;
/// Vacuum permittivity, F/m.
const EPS0: f64 = 8.854_187_812_8e-12;
/// Boltzmann's constant, J/K, and Avogadro's number, 1/mol.
const KB: f64 = 1.380_649e-23;
const NA: f64 = 6.022_140_76e23;

/// The Debye length of a `z:z` electrolyte of ionic strength `i` (mol/m^3):
/// `1/kappa = sqrt(eps_r eps0 kT / (2 N_A e^2 I))` with `I = z^2 c`.
pub fn debye_length(i: f64, eps_r: f64, temperature: f64) -> f64 {
    (eps_r * EPS0 * KB * temperature / (2.0 * NA * E * E * i)).sqrt()
}
/// Gaps beyond `CUTOFF / kappa` are not summed (`exp(-25) = 1.4e-11` of the contact force).
pub const CUTOFF: f64 = 25.0;
/// The smallest gap the constant-potential form sees, in Debye lengths.
pub const CONTACT_FLOOR: f64 = 0.01;

/// How the surfaces' charges respond as they approach (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Potential {
    /// Linear superposition of the isolated double layers (any potential).
    #[default]
    LinearSuperposition,
    /// Constant surface potentials (Hogg, Healy & Fuerstenau; low potentials).
    Constant,
}

/// The electrolyte and the charged surfaces.
pub struct DoubleLayer {
    /// Debye length `1 / kappa`, m.
    pub debye_length: f64,
    /// Relative permittivity of the fluid (78.5 for water at 25 C).
    pub relative_permittivity: f64,
    /// Valence `z` of the symmetric electrolyte's ions.
    pub valence: f64,
    /// Temperature of the ions, K.
    pub temperature: f64,
    /// Surface potential of each sphere, V (`None`: uncharged).
    pub potentials: Vec<Option<f64>>,
    /// Charged surfaces (walls, a collector) and their surface potentials, V.
    pub walls: Vec<(Surface, f64)>,
    pub model: Potential,
    cells: Mutex<CellList>,
}

impl DoubleLayer {
    pub fn new(
        debye_length: f64,
        relative_permittivity: f64,
        valence: f64,
        temperature: f64,
        potentials: Vec<Option<f64>>,
        walls: Vec<(Surface, f64)>,
    ) -> Self {
        let cells = Mutex::new(CellList::new());
        DoubleLayer {
            debye_length,
            relative_permittivity,
            valence,
            temperature,
            potentials,
            walls,
            model: Potential::default(),
            cells,
        }
    }

    /// `kT` of the ions, J.
    pub fn kt(&self) -> f64 {
        KB * self.temperature
    }

    /// `G = tanh(z e psi / (4 kT))`.
    fn reduced(&self, kt: f64, psi: f64) -> f64 {
        (self.valence * E * psi / (4.0 * kt)).tanh()
    }

    /// Energy `U(h)` and repulsive force `-dU/dh` between surfaces of potentials `pi`, `pj` with Derjaguin
    /// radius `r` at gap `h` (held at contact for `h < 0`), J and N.
    pub fn law(&self, kt: f64, pi: f64, pj: f64, r: f64, h: f64) -> (f64, f64) {
        let kappa = 1.0 / self.debye_length;
        if self.model == Potential::Constant {
            let floor = CONTACT_FLOOR * self.debye_length;
            let x = (-kappa * h.max(floor)).exp();
            let (p, q) = (2.0 * pi * pj, pi * pi + pj * pj);
            let c = PI * self.relative_permittivity * EPS0 * r;
            // ln((1 + x)/(1 - x)) = 2 atanh(x), and ln(1 - x^2) by ln_1p: both keep their digits far apart
            let u = c * (2.0 * p * x.atanh() + q * (-x * x).ln_1p());
            let f = 2.0 * c * kappa * x * (p - q * x) / (1.0 - x * x);
            return if h < floor { (u - f * (h - floor), f) } else { (u, f) };
        }
        let c = 64.0 * PI * self.relative_permittivity * EPS0 * (kt / (self.valence * E)).powi(2);
        let u0 = c * self.reduced(kt, pi) * self.reduced(kt, pj) * r;
        if h < 0.0 {
            // continuous force, energy continued linearly into the overlap
            return (u0 * (1.0 - kappa * h), kappa * u0);
        }
        let u = u0 * (-kappa * h).exp();
        (u, kappa * u)
    }

    /// Calls `f(i, other, U, F, n)` for every charged sphere pair and sphere-surface pair within the cutoff,
    /// with `n` the unit normal from the other surface to sphere `i`.
    pub(crate) fn each(&self, system: &System, mut f: impl FnMut(usize, Other, f64, f64, Vector3<f64>)) {
        let kt = self.kt();
        let a = |i: usize| system.particles[i].radius;
        let reach = CUTOFF * self.debye_length;
        let surfaces: Vec<Surface> = self.walls.iter().map(|(s, _)| s.clone()).collect();
        each_gap(
            &self.cells,
            system,
            reach,
            &surfaces,
            |i| self.potentials[i].is_some(),
            |i, other, h, n| {
                let pi = self.potentials[i].expect("charged");
                let (pj, r) = match other {
                    Other::Sphere(j) => (self.potentials[j].expect("charged"), a(i) * a(j) / (a(i) + a(j))),
                    Other::Surface(k) => (self.walls[k].1, self.walls[k].0.contact_radius(a(i))),
                };
                let (u, force) = self.law(kt, pi, pj, r, h);
                f(i, other, u, force, n);
            },
        );
    }
}

impl Force for DoubleLayer {
    fn name(&self) -> &'static str {
        "double layer"
    }
    fn add(&self, system: &System, q: &mut [f64]) {
        self.each(system, |i, other, _, force, n| add_central(q, i, other, force, &n));
    }
    /// The sum of `U(h)` (zero at infinite separation).
    fn energy(&self, system: &System) -> f64 {
        let mut total = 0.0;
        self.each(system, |_, _, u, _, _| total += u);
        total
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The force is minus the energy's gradient (central differences), for two unequal spheres and a wall.
    #[test]
    fn force_is_the_energy_gradient() {
        let floor = Surface::Plane(crate::geometry::Plane { point: Vector3::zeros(), normal: Vector3::z() });
        let ball = Surface::Ball(crate::geometry::Ball { centre: Vector3::new(0.0, 2.0e-6, 0.0), radius: 1.2e-6 });
        let walls = vec![(floor, -0.04), (ball, -0.02)];
        let dl = DoubleLayer::new(1e-8, 78.5, 1.0, 298.15, vec![Some(-0.03), Some(-0.05)], walls);
        let x = vec![Vector3::new(0.0, 0.0, 1.03e-6), Vector3::new(1.55e-6, 0.2e-6, 0.55e-6)];
        let s = crate::forces::spheres_at(x, &[1e-6, 0.5e-6], 298.15);
        crate::forces::assert_minus_gradient(&dl, &s, 1e-11, 1e-6);
    }

    /// The constant-potential form: its force is `-dU/dh` (differences), far apart it is the linear
    /// superposition's low-potential limit, and near contact unequal potentials attract while equal ones repel
    /// less than linear superposition says (constant potential is the lower bound of the repulsion), reaching
    /// `4 pi eps R psi^2 ln 2` at contact.
    #[test]
    fn constant_potential_form() {
        let mut dl = DoubleLayer::new(1e-8, 78.5, 1.0, 298.15, vec![], vec![]);
        dl.model = Potential::Constant;
        let kt = dl.kt();
        let (a, k) = (1e-6, 1e8f64);
        for (p1, p2) in [(-0.02, -0.02), (-0.02, -0.005), (0.01, -0.015)] {
            for h in [2e-10, 3e-9, 2e-8] {
                let (_, f) = dl.law(kt, p1, p2, a, h);
                let d = 1e-6 * h;
                let want = -(dl.law(kt, p1, p2, a, h + d).0 - dl.law(kt, p1, p2, a, h - d).0) / (2.0 * d);
                assert!((f - want).abs() < 1e-6 * f.abs(), "{p1} {p2} at {h:e}: {f:e} vs {want:e}");
            }
            let h: f64 = 2e-7;
            let far = 4.0 * PI * 78.5 * EPS0 * a * p1 * p2 * (-k * h).exp();
            // next order: exp(-2 kappa h) = 4e-9 of the leading term
            assert!((dl.law(kt, p1, p2, a, h).0 / far - 1.0).abs() < 1e-8);
        }
        let lsa = DoubleLayer::new(1e-8, 78.5, 1.0, 298.15, vec![], vec![]);
        let h = 1e-9;
        assert!(dl.law(kt, -0.02, -0.005, a, h).1 < 0.0, "unequal potentials attract at contact");
        assert!(dl.law(kt, -0.02, -0.02, a, h).0 < lsa.law(kt, -0.02, -0.02, a, h).0, "equal ones repel less");
        let contact = 4.0 * PI * 78.5 * EPS0 * a * 0.02f64.powi(2) * 2f64.ln();
        assert!((dl.law(kt, -0.02, -0.02, a, 0.0).0 / contact - 1.0).abs() < 0.02, "the floor is 1e-2 Debye lengths");
    }

    /// At low potentials `64 (kT/e)^2 G^2 -> 4 psi^2`, so the sphere-wall energy is the low-potential
    /// linear superposition `4 pi eps a psi_1 psi_2 exp(-kappa h)` (Hogg, Healy & Fuerstenau's far limit).
    #[test]
    fn low_potential_limit() {
        let dl = DoubleLayer::new(1e-8, 78.5, 1.0, 298.15, vec![], vec![]);
        let kt = dl.kt();
        let (psi1, psi2, a, h) = (1e-4, 2e-4, 1e-6, 3e-8);
        let (u, f) = dl.law(kt, psi1, psi2, a, h);
        let want = 4.0 * PI * 78.5 * EPS0 * a * psi1 * psi2 * (-h / 1e-8).exp();
        // tanh(x) = x (1 - x^2/3 + ...) with x = e psi / 4kT below 2e-3: 1.5e-6 of the energy
        assert!((u / want - 1.0).abs() < 2e-6, "{u:e} vs {want:e}");
        assert!((f / (u / 1e-8) - 1.0).abs() < 1e-14);
    }
}
