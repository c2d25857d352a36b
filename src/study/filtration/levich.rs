//! The Levich boundary layer of diffusing point colloids on a collector (docs/studies.md derives it): the
//! limit the filtration study is checked against, and the local deposition flux its map is drawn beside.

/// `Gamma(4/3)`.
const GAMMA_4_3: f64 = 0.892_979_511_569_249_2;

/// The Levich constant `C = (3 pi)^(2/3) / (2^(1/3) Gamma(4/3)) = 3.966` of `eta = C A_s^(1/3) N_Pe^(-2/3)`.
pub fn levich_constant() -> f64 {
    (3.0 * std::f64::consts::PI).powf(2.0 / 3.0) / (2f64.cbrt() * GAMMA_4_3)
}

/// `eta_0 = C A_s^(1/3) N_Pe^(-2/3)`, `N_Pe = 2 U a_c / D`.
pub fn efficiency(a_s: f64, speed: f64, collector_radius: f64, diffusivity: f64) -> f64 {
    levich_constant() * a_s.cbrt() * (2.0 * speed * collector_radius / diffusivity).powf(-2.0 / 3.0)
}

/// The local flux `j(theta) / (U C_0)` at the polar angle `theta` from the front stagnation point:
/// `D^(2/3) (beta U)^(1/3) sin(theta) / (Gamma(4/3) 9^(1/3) a_c^(2/3) J(theta)^(1/3) U)`, `beta = 3 A_s / 2`
/// the wall shear's coefficient, `J = (theta - sin(theta) cos(theta)) / 2`.
pub fn local_flux(theta: f64, a_s: f64, speed: f64, collector_radius: f64, diffusivity: f64) -> f64 {
    let j = 0.5 * (theta - theta.sin() * theta.cos());
    diffusivity.powf(2.0 / 3.0) * (1.5 * a_s * speed).cbrt() * theta.sin()
        / (GAMMA_4_3 * 9f64.cbrt() * collector_radius.powf(2.0 / 3.0) * j.cbrt() * speed)
}

/// The layer's thickness at `theta`: the gap over which the far concentration would fall at the wall's
/// gradient, `D C_0 / j(theta)`.
pub fn thickness(theta: f64, a_s: f64, speed: f64, collector_radius: f64, diffusivity: f64) -> f64 {
    diffusivity / (speed * local_flux(theta, a_s, speed, collector_radius, diffusivity))
}

#[cfg(test)]
mod tests {
    /// The local flux integrates over the collector to the total: `2 int_0^pi j sin(theta) dtheta = eta`.
    #[test]
    fn the_local_flux_integrates_to_the_efficiency() {
        let (a_s, u, ac, d) = (37.98, 1e-4, 1e-4, 2e-14);
        let n = 200_000;
        let h = std::f64::consts::PI / n as f64;
        let total: f64 =
            (0..n).map(|k| (k as f64 + 0.5) * h).map(|t| 2.0 * super::local_flux(t, a_s, u, ac, d) * t.sin() * h).sum();
        let want = super::efficiency(a_s, u, ac, d);
        assert!((total / want - 1.0).abs() < 1e-4, "{total} vs {want}");
        assert!((super::levich_constant() - 3.9657).abs() < 1e-4);
    }
}
