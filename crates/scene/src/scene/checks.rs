//! Checks on single values shared by the readers of the scene ([`super::parse`]) and of its generators
//! ([`super::generate`]), so that neither depends on the other.

use super::error::SceneError;
use super::reader::Tab;

pub fn positive(t: &Tab, key: &'static str, v: f64, what: &str) -> Result<f64, SceneError> {
    if v > 0.0 {
        Ok(v)
    } else {
        Err(t.error(key, format!("must be positive ({what})")))
    }
}

pub fn non_negative(t: &Tab, key: &'static str, v: f64, what: &str) -> Result<f64, SceneError> {
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(t.error(key, format!("must be zero or positive ({what})")))
    }
}

/// The keys of one sphere shared by `[[particles]]` and the generators: radius (m) and density (kg/m^3).
pub fn read_sphere(p: &Tab) -> Result<(f64, f64), SceneError> {
    let radius = positive(p, "radius", p.f64_req("radius", "sphere radius in m, e.g. 1.0e-6")?, "radius in m")?;
    let density = positive(p, "density", p.f64_req("density", "kg/m^3, e.g. 1050.0")?, "kg/m^3")?;
    Ok((radius, density))
}
