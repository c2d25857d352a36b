//! Published correlations of the single-collector contact efficiency `eta_0`, drawn beside the filtration
//! study's results (docs/studies.md). They are fits to numerical solutions of the convective-diffusion
//! equation in Happel's cell, not exact results: they differ from each other by up to a factor ~2 below 1 um,
//! which is the honest band for a comparison. Each is written as its paper states it, in its paper's basis:
//!
//! - Rajagopalan & Tien (1976), in the form Logan et al. (1995) and Tufenkji & Elimelech use (collector area):
//!   `4 A_s^(1/3) N_Pe^(-2/3) + A_s N_Lo^(1/8) N_R^(15/8) + 0.00338 A_s N_G^1.2 N_R^-0.4`.
//! - Tufenkji & Elimelech (2004, Environ. Sci. Technol. 38, 529; collector area):
//!   `2.4 A_s^(1/3) N_R^-0.081 N_Pe^-0.715 N_vdW^0.052 + 0.55 A_s N_R^1.675 N_A^0.125
//!   + 0.22 N_R^-0.24 N_G^1.11 N_vdW^0.053`.
//! - Nelson & Ginn (2011, Water Resour. Res. 47, W05543):
//!   `gamma^2 2.4 A_s^(1/3) (N_Pe / (N_Pe + 16))^0.75 N_Pe^-0.68 N_Lo^0.015 N_Gi^0.8 + A_s N_Lo^(1/8) N_R^(15/8)
//!   + 0.7 N_R^-0.05 N_G N_Gi / (N_Gi + 0.9)`, `N_Gi = 1 / (1 + N_G)`: its diffusion term carries the cell
//!   basis' `gamma^2` (0.71 at porosity 0.4), its other terms not.
//!
//! Groups: `N_R = a_p / a_c`, `N_Pe = 2 U a_c / D`, `D = kT / (6 pi mu a_p)`, `N_vdW = A / kT`,
//! `N_A = A / (12 pi mu a_p^2 U)` (the particle's radius), `N_Lo = 4 A / (9 pi mu (2 a_p)^2 U)`,
//! `N_G = 2 a_p^2 (rho_p - rho_f) g / (9 mu U)`, `U` the approach (superficial) velocity.

use std::f64::consts::PI;

/// The dimensionless groups of one colloid and collector.
#[derive(Clone, Copy, Debug)]
pub struct Groups {
    /// Happel's `A_s` and `gamma = (1 - porosity)^(1/3)`.
    pub a_s: f64,
    pub gamma: f64,
    pub n_r: f64,
    pub n_pe: f64,
    pub n_vdw: f64,
    pub n_a: f64,
    pub n_lo: f64,
    pub n_g: f64,
}

/// The physical numbers the groups are made of (SI units).
#[derive(Clone, Copy, Debug)]
pub struct Filter {
    pub particle_radius: f64,
    pub collector_radius: f64,
    /// Happel's `A_s` and `gamma` of the bed.
    pub a_s: f64,
    pub gamma: f64,
    /// Approach velocity, m/s.
    pub speed: f64,
    pub viscosity: f64,
    /// `k_B T`, J.
    pub kt: f64,
    /// Hamaker constant, J.
    pub hamaker: f64,
    /// `(rho_p - rho_f) g` along the flow, N/m^3 (0 without gravity).
    pub buoyant_weight_density: f64,
}

impl Filter {
    /// The groups, or why the correlations do not apply (they need Brownian motion and van der Waals).
    pub fn groups(&self) -> Result<Groups, &'static str> {
        if self.kt <= 0.0 {
            return Err("the correlations need Brownian motion (a temperature)");
        }
        if self.hamaker <= 0.0 {
            return Err("the correlations need a Hamaker constant ([van_der_waals])");
        }
        let (a, mu, u) = (self.particle_radius, self.viscosity, self.speed);
        let d = self.kt / (6.0 * PI * mu * a);
        Ok(Groups {
            a_s: self.a_s,
            gamma: self.gamma,
            n_r: a / self.collector_radius,
            n_pe: 2.0 * u * self.collector_radius / d,
            n_vdw: self.hamaker / self.kt,
            n_a: self.hamaker / (12.0 * PI * mu * a * a * u),
            n_lo: 4.0 * self.hamaker / (9.0 * PI * mu * 4.0 * a * a * u),
            n_g: (2.0 * a * a * self.buoyant_weight_density / (9.0 * mu * u)).max(0.0),
        })
    }
}

/// One correlation's name and value.
pub struct Correlation {
    pub name: &'static str,
    pub eta: f64,
}

impl Groups {
    pub fn rajagopalan_tien(&self) -> f64 {
        let g = self;
        4.0 * g.a_s.cbrt() * g.n_pe.powf(-2.0 / 3.0)
            + g.a_s * g.n_lo.powf(1.0 / 8.0) * g.n_r.powf(15.0 / 8.0)
            + 0.00338 * g.a_s * g.n_g.powf(1.2) * g.n_r.powf(-0.4)
    }

    pub fn tufenkji_elimelech(&self) -> f64 {
        let g = self;
        2.4 * g.a_s.cbrt() * g.n_r.powf(-0.081) * g.n_pe.powf(-0.715) * g.n_vdw.powf(0.052)
            + 0.55 * g.a_s * g.n_r.powf(1.675) * g.n_a.powf(0.125)
            + 0.22 * g.n_r.powf(-0.24) * g.n_g.powf(1.11) * g.n_vdw.powf(0.053)
    }

    pub fn nelson_ginn(&self) -> f64 {
        let g = self;
        let n_gi = 1.0 / (1.0 + g.n_g);
        g.gamma
            * g.gamma
            * 2.4
            * g.a_s.cbrt()
            * (g.n_pe / (g.n_pe + 16.0)).powf(0.75)
            * g.n_pe.powf(-0.68)
            * g.n_lo.powf(0.015)
            * n_gi.powf(0.8)
            + g.a_s * g.n_lo.powf(1.0 / 8.0) * g.n_r.powf(15.0 / 8.0)
            + 0.7 * g.n_r.powf(-0.05) * g.n_g * n_gi / (n_gi + 0.9)
    }

    /// All three, in the order they are drawn.
    pub fn all(&self) -> [Correlation; 3] {
        [
            Correlation { name: "Rajagopalan & Tien (1976)", eta: self.rajagopalan_tien() },
            Correlation { name: "Tufenkji & Elimelech (2004)", eta: self.tufenkji_elimelech() },
            Correlation { name: "Nelson & Ginn (2011)", eta: self.nelson_ginn() },
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 1 um colloid of density 1050 at 298.15 K on a 0.5 mm grain, porosity 0.4, 0.1 mm/s, A = 1e-20 J
    /// (configs/filtration_collector.toml). The groups and the three sums were worked independently (a few
    /// lines of Python from the papers' formulas): A_s = 37.979, N_Pe = 1.14478e5, N_R = 2e-3,
    /// N_vdW = 2.4293, N_A = 1.06103e-2, N_Lo = 1.41471e-2, N_G = 2.725e-4; RT 5.9782e-3, TE 3.8459e-3,
    /// NG 2.2854e-3.
    #[test]
    fn the_correlations_for_the_ready_filtration_scene() {
        let gamma = 0.6f64.cbrt();
        let w = 2.0 - 3.0 * gamma + 3.0 * gamma.powi(5) - 2.0 * gamma.powi(6);
        let kt = 1.380649e-23 * 298.15;
        let f = Filter {
            particle_radius: 0.5e-6,
            collector_radius: 0.25e-3,
            a_s: 2.0 * (1.0 - gamma.powi(5)) / w,
            gamma,
            speed: 1e-4,
            viscosity: 1e-3,
            kt,
            hamaker: 1e-20,
            buoyant_weight_density: 50.0 * 9.81,
        };
        let g = f.groups().unwrap();
        let groups = [(g.a_s, 37.979), (g.n_pe, 1.14478e5), (g.n_r, 2e-3), (g.n_vdw, 2.4293), (g.n_a, 1.06103e-2)];
        for (got, want) in groups.into_iter().chain([(g.n_lo, 1.41471e-2), (g.n_g, 2.725e-4)]) {
            assert!((got / want - 1.0).abs() < 1e-4, "{got} vs {want}");
        }
        let sums =
            [(g.rajagopalan_tien(), 5.9782e-3), (g.tufenkji_elimelech(), 3.8459e-3), (g.nelson_ginn(), 2.2854e-3)];
        for (got, want) in sums {
            assert!((got / want - 1.0).abs() < 1e-4, "{got} vs {want}");
        }
        assert!(Filter { kt: 0.0, ..f }.groups().is_err() && Filter { hamaker: 0.0, ..f }.groups().is_err());
    }
}
