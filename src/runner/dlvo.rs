//! The colloidal energy profiles that `dhd check` and `dhd run` print (docs/physics.md §11): for each kind of
//! particle (radius and surface potential) against its own kind, each wall and the collector, the sum of the
//! van der Waals and double-layer energies over the gap, with the barrier's height and the secondary
//! minimum's depth in kT.

use crate::forces::double_layer::DoubleLayer;
use crate::forces::van_der_waals::{Partner, VanDerWaals};
use crate::scene::{FlowSpec, Scene};

/// Gaps sampled, log-spaced from the floor to the reach of the forces.
const SAMPLES: usize = 2000;

/// One line per profile, or none without colloidal forces.
pub fn profiles(scene: &Scene) -> Vec<String> {
    let (vdw, dl) = (scene.van_der_waals(), scene.double_layer());
    if vdw.is_none() && dl.is_none() {
        return Vec::new();
    }
    let kt = kt(scene, dl.as_ref());
    let psi = |m: Option<&str>| m.and_then(|m| scene.materials[m].surface_potential);
    let mut kinds: Vec<(f64, Option<f64>)> = Vec::new();
    for p in &scene.particles {
        let k = (p.radius, psi(p.material.as_deref()));
        if !kinds.contains(&k) {
            kinds.push(k);
        }
    }
    let mut partners: Vec<(String, Partner, Option<f64>)> = Vec::new();
    for (k, w) in scene.walls.iter().enumerate() {
        partners.push((format!("wall {k}"), Partner::Plane, psi(w.material.as_deref())));
    }
    if let Some(flow) = &scene.flow {
        if let Some(ball) = flow.ball() {
            partners.push((
                "the collector".into(),
                Partner::Ball(ball.radius),
                psi(FlowSpec::collector_material(flow)),
            ));
        }
    }
    let mut out = Vec::new();
    for &(a, pa) in kinds.iter().take(3) {
        let mut others = vec![("a sphere like it".to_string(), Partner::Sphere(a), pa)];
        others.extend(partners.iter().cloned());
        for (name, partner, pb) in others {
            let e = |h: f64| energy(vdw.as_ref(), dl.as_ref(), kt, a, pa, partner, pb, h);
            let profile = Profile::of(&e, kt, a, vdw.as_ref(), dl.as_ref(), partner);
            out.push(format!("colloidal energy, sphere of radius {a:e} m against {name}: {}", profile.describe()));
        }
    }
    out
}

#[allow(clippy::too_many_arguments)]
fn energy(
    vdw: Option<&VanDerWaals>,
    dl: Option<&DoubleLayer>,
    kt: f64,
    a: f64,
    pa: Option<f64>,
    partner: Partner,
    pb: Option<f64>,
    h: f64,
) -> f64 {
    let mut v = vdw.map_or(0.0, |f| f.law(a, partner, h).0);
    if let (Some(d), Some(pa), Some(pb)) = (dl, pa, pb) {
        let r = match partner {
            Partner::Sphere(b) | Partner::Ball(b) => a * b / (a + b),
            Partner::Plane => a,
        };
        v += d.law(kt, pa, pb, r, h).0;
    }
    v
}

/// The shape of one colloidal energy profile (energies in kT, gaps in m).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Profile {
    /// The energy at the floor, and the floor.
    pub floor: (f64, f64),
    /// The largest energy, if positive and short of the reach, and its gap.
    pub barrier: Option<(f64, f64)>,
    /// The lowest energy beyond the barrier, if negative, and its gap.
    pub secondary: Option<(f64, f64)>,
    /// Where, beyond the secondary minimum, the energy climbs back above -1 kT: the well's outer edge.
    pub well_edge: Option<f64>,
}

impl Profile {
    /// Samples `e` (J) from the floor out.
    fn of(
        e: &dyn Fn(f64) -> f64,
        kt: f64,
        a: f64,
        vdw: Option<&VanDerWaals>,
        dl: Option<&DoubleLayer>,
        partner: Partner,
    ) -> Self {
        let floor = vdw.map_or(1e-3 * a, |v| v.floor(a, partner));
        let reach = vdw.map_or(0.0, |v| v.cutoff).max(dl.map_or(0.0, |d| 10.0 * d.debye_length));
        let h = |k: usize| floor * (reach / floor).powf(k as f64 / (SAMPLES - 1) as f64);
        let v: Vec<f64> = (0..SAMPLES).map(|k| e(h(k)) / kt).collect();
        let top = (0..SAMPLES).fold(0, |m, k| if v[k] > v[m] { k } else { m });
        let mut p = Profile { floor: (v[0], h(0)), barrier: None, secondary: None, well_edge: None };
        if v[top] > 0.0 && top + 1 < SAMPLES {
            p.barrier = Some((v[top], h(top)));
            let low = (top..SAMPLES).fold(top, |m, k| if v[k] < v[m] { k } else { m });
            if v[low] < 0.0 {
                p.secondary = Some((v[low], h(low)));
                p.well_edge = (low..SAMPLES).find(|&k| v[k] > -1.0).map(h).filter(|_| v[low] < -1.0);
            }
        }
        p
    }

    fn describe(&self) -> String {
        let mut line = format!("{:.3} kT at the floor ({:.2e} m)", self.floor.0, self.floor.1);
        if let Some((e, h)) = self.barrier {
            line.push_str(&format!(", barrier {e:.3} kT at {h:.2e} m"));
            if let Some((e, h)) = self.secondary {
                line.push_str(&format!(", secondary minimum {e:.3} kT at {h:.2e} m"));
            }
        } else if self.floor.0 < 0.0 {
            line.push_str(", no barrier (favourable)");
        }
        line
    }
}

/// The profile of the first particle against the collector, if the scene has one and colloidal forces.
pub fn collector_profile(scene: &Scene) -> Option<Profile> {
    let (vdw, dl) = (scene.van_der_waals(), scene.double_layer());
    if vdw.is_none() && dl.is_none() {
        return None;
    }
    let ball = scene.flow.as_ref()?.ball()?;
    let p = scene.particles.first()?;
    let psi = |m: Option<&str>| m.and_then(|m| scene.materials[m].surface_potential);
    let (pa, pb) = (psi(p.material.as_deref()), psi(scene.flow.as_ref().and_then(FlowSpec::collector_material)));
    let kt = kt(scene, dl.as_ref());
    let partner = Partner::Ball(ball.radius);
    let e = |h: f64| energy(vdw.as_ref(), dl.as_ref(), kt, p.radius, pa, partner, pb, h);
    Some(Profile::of(&e, kt, p.radius, vdw.as_ref(), dl.as_ref(), partner))
}

fn kt(scene: &Scene, dl: Option<&DoubleLayer>) -> f64 {
    match (dl, scene.fluid.temperature) {
        (Some(d), _) => d.kt(),
        (None, t) if t > 0.0 => crate::system::K_B * t,
        _ => crate::system::K_B * 298.15,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(extra: &str) -> Scene {
        let text = format!(
            "[fluid]\nviscosity = 1e-3\ntemperature = 298.15\n[integrator]\ndt = 1e-3\nsteps = 1\n\
             [[walls]]\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nmaterial = \"glass\"\n\
             [materials.glass]\nyoung = 6e10\npoisson = 0.25\nsurface_potential = -0.04\n\
             [van_der_waals]\nhamaker = 1e-20\n{extra}\
             [[particles]]\nposition = [0, 0, 2e-6]\nradius = 1e-6\ndensity = 1050\nmaterial = \"glass\"\n"
        );
        Scene::parse(&text, "dlvo", &[]).expect("scene")
    }

    /// With the double layer the profile has a barrier and a secondary minimum, whose heights are the summed
    /// laws' at the printed gaps; van der Waals alone has no barrier.
    #[test]
    fn profiles_find_the_barrier_and_the_secondary_minimum() {
        let s = scene("[double_layer]\ndebye_length = 1e-8\n");
        let lines = profiles(&s);
        assert_eq!(lines.len(), 2, "a sphere like it, and the wall: {lines:?}");
        assert!(lines.iter().all(|l| l.contains("barrier") && l.contains("secondary minimum")), "{lines:?}");
        let lines = profiles(&scene(""));
        assert!(lines.iter().all(|l| l.contains("no barrier (favourable)")), "{lines:?}");
    }
}
