//! `observables.csv`: scalar time series, one row per frame.

use super::{at, create, Result};
use dhd_core::contact::ContactRecord;
use dhd_core::system::{System, K_B};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

pub const HEADER: &str = "step,time,kinetic_translational,kinetic_rotational,temperature_kinetic,\
temperature_translational,temperature_rotational,com_x,com_y,com_z,com_vx,com_vy,com_vz";

/// Units of the columns of [`HEADER`], in order.
pub const UNITS: &str = "1,s,J,J,K,K,K,m,m,m,m/s,m/s,m/s";

/// Columns after [`HEADER`] for models with stresslets (`stokesian`): the sum of the particles' stresslets
/// (the particle stress times the volume) and the intrinsic viscosity; `relative_viscosity` with `output.volume`.
pub const STRESS_HEADER: &str = "stresslet_xx,stresslet_yy,stresslet_zz,stresslet_xy,stresslet_xz,stresslet_yz,\
intrinsic_viscosity";

/// Units of the columns of [`STRESS_HEADER`], in order.
pub const STRESS_UNITS: &str = "N m,N m,N m,N m,N m,N m,1";

/// Last columns with a contact model (any hydrodynamics): the contact stress times the volume, N m.
pub const CONTACT_HEADER: &str = "contact_xx,contact_yy,contact_zz,contact_xy,contact_xz,contact_yz";

/// Columns with `kT > 0`: the Brownian part of the `stresslet_*` columns (docs/physics.md §12), N m.
pub const BROWNIAN_HEADER: &str = "brownian_xx,brownian_yy,brownian_zz,brownian_xy,brownian_xz,brownian_yz";

/// Which columns a run's `observables.csv` has beyond [`HEADER`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StressColumns {
    /// The model carries stresslets: the columns of [`STRESS_HEADER`].
    pub stresslets: bool,
    /// `output.volume` (m^3): a column `relative_viscosity`.
    pub volume: Option<f64>,
    /// `kT > 0`: the columns of [`BROWNIAN_HEADER`].
    pub brownian: bool,
    /// A contact model: the columns of [`CONTACT_HEADER`] last.
    pub contacts: bool,
}

pub struct ObservablesWriter {
    path: PathBuf,
    out: BufWriter<File>,
    columns: StressColumns,
}

/// The stress observables of a frame from the particles' stresslets `s` (6N: `xx, yy, zz, xy, xz, yz`): their
/// sum (6), the intrinsic viscosity `sum_i S_i : E_i / (2 mu sum_i V_i E_i : E_i)` (`E_i` the ambient rate of
/// strain at sphere `i`; 5/2 for dilute rigid spheres, Einstein 1906), and with `volume` the relative
/// viscosity `1 + (sum_i S_i : E_i + W_c) / (2 mu V <E : E>)`, `W_c` the work rate of the `contact` stress
/// ([`contact_stress`]). NaN without a straining flow.
pub fn stress(system: &System, s: &[f64], contact: Option<&ContactStress>, volume: Option<f64>) -> Vec<f64> {
    let mut out = sum_tensors(s).to_vec();
    let (mut work, mut strain_volume, mut strain) = (0.0, 0.0, 0.0);
    for (i, x) in system.state.positions.iter().enumerate() {
        let si = &s[6 * i..6 * i + 6];
        let e = system.flow.strain_rate(x);
        let ee = e.component_mul(&e).sum();
        work += si[0] * e[(0, 0)]
            + si[1] * e[(1, 1)]
            + si[2] * e[(2, 2)]
            + 2.0 * (si[3] * e[(0, 1)] + si[4] * e[(0, 2)] + si[5] * e[(1, 2)]);
        strain_volume += system.particles[i].volume() * ee;
        strain += ee;
    }
    let two_mu = 2.0 * system.fluid.viscosity;
    let ratio = |num: f64, den: f64| if den > 0.0 { num / den } else { f64::NAN };
    out.push(ratio(work, two_mu * strain_volume));
    if let Some(v) = volume {
        let work = work + contact.map_or(0.0, |c| c.work);
        out.push(1.0 + ratio(work, two_mu * v * strain / system.len() as f64));
    }
    out
}

/// The contact stress of a frame: `-sum sym(r_ij F_ij)` over sphere-sphere contacts, `r_ij = x_i - x_j` and
/// `F_ij` the contact force on `i` (docs/physics.md §12), as `(xx, yy, zz, xy, xz, yz)` (N m, the stress times
/// the volume); wall contacts are boundary tractions, not part of it.
pub struct ContactStress {
    pub tensor: [f64; 6],
    /// Its work rate against the ambient rate of strain at each contact's midpoint, `sum C_ij : E`, W.
    pub work: f64,
}

/// [`ContactStress`] of `contacts` in `system`.
pub fn contact_stress(system: &System, contacts: &[ContactRecord]) -> ContactStress {
    let (mut tensor, mut work) = ([0.0; 6], 0.0);
    let x = &system.state.positions;
    for c in contacts {
        let Some(j) = c.j else { continue };
        let (r, f) = (x[c.i] - x[j], c.force());
        let m = -(r * f.transpose() + f * r.transpose()) / 2.0;
        let t = [m[(0, 0)], m[(1, 1)], m[(2, 2)], m[(0, 1)], m[(0, 2)], m[(1, 2)]];
        tensor.iter_mut().zip(&t).for_each(|(o, v)| *o += v);
        work += m.component_mul(&system.flow.strain_rate(&((x[c.i] + x[j]) / 2.0))).sum();
    }
    ContactStress { tensor, work }
}

/// The sum of per-sphere tensors `(xx, yy, zz, xy, xz, yz)` (6N).
pub fn sum_tensors(s: &[f64]) -> [f64; 6] {
    let mut out = [0.0; 6];
    for si in s.chunks(6) {
        out.iter_mut().zip(si).for_each(|(o, v)| *o += v);
    }
    out
}

/// The observables of one frame, in the order of [`HEADER`] after step and time.
pub fn observe(system: &System) -> [f64; 11] {
    let (et, er) = system.kinetic_energy();
    let n = system.free_count().max(1) as f64;
    let t_tr = 2.0 * et / (3.0 * n * K_B);
    let t_rot = 2.0 * er / (3.0 * n * K_B);
    let mut mass = 0.0;
    let mut com = nalgebra::Vector3::zeros();
    let mut mom = nalgebra::Vector3::zeros();
    for (i, p) in system.particles.iter().enumerate() {
        let m = p.mass();
        mass += m;
        com += system.state.positions[i] * m;
        mom += system.state.translational(i) * m;
    }
    com /= mass;
    mom /= mass;
    [et, er, 0.5 * (t_tr + t_rot), t_tr, t_rot, com.x, com.y, com.z, mom.x, mom.y, mom.z]
}

impl ObservablesWriter {
    pub fn create(path: &Path, columns: StressColumns) -> Result<Self> {
        let mut out = create(path)?;
        let mut header = HEADER.to_string();
        if columns.stresslets {
            header = format!("{header},{STRESS_HEADER}");
            if columns.volume.is_some() {
                header.push_str(",relative_viscosity");
            }
            if columns.brownian {
                header = format!("{header},{BROWNIAN_HEADER}");
            }
        }
        if columns.contacts {
            header = format!("{header},{CONTACT_HEADER}");
        }
        at(path, writeln!(out, "{header}"))?;
        Ok(ObservablesWriter { path: path.to_path_buf(), out, columns })
    }

    /// Continues an existing file from byte `len` (resume).
    pub fn resume(path: &Path, len: u64, columns: StressColumns) -> Result<Self> {
        Ok(ObservablesWriter { path: path.to_path_buf(), out: super::append_at(path, len)?, columns })
    }

    /// One row; `stress` and `brownian` as in [`super::Frame`], NaN where the columns have them and they
    /// are missing; `contacts` those of the frame.
    pub fn write_frame(
        &mut self,
        system: &System,
        stress: Option<&[f64]>,
        brownian: Option<&[f64]>,
        contacts: &[ContactRecord],
    ) -> Result<()> {
        let mut line = format!("{},{:e}", system.state.step, system.state.time);
        let mut values = observe(system).to_vec();
        let contact = self.columns.contacts.then(|| contact_stress(system, contacts));
        if self.columns.stresslets {
            match stress {
                Some(s) => values.extend(self::stress(system, s, contact.as_ref(), self.columns.volume)),
                None => values.extend(std::iter::repeat_n(f64::NAN, 7 + usize::from(self.columns.volume.is_some()))),
            }
            if self.columns.brownian {
                match brownian {
                    Some(b) => values.extend(sum_tensors(b)),
                    None => values.extend([f64::NAN; 6]),
                }
            }
        }
        if let Some(c) = contact {
            values.extend(c.tensor);
        }
        for v in values {
            line.push_str(&format!(",{v:e}"));
        }
        line.push('\n');
        at(&self.path, self.out.write_all(line.as_bytes()))?;
        at(&self.path, self.out.flush())
    }
}

impl super::Output for ObservablesWriter {
    fn write(&mut self, f: &super::Frame) -> Result<()> {
        self.write_frame(f.system, f.stress, f.brownian, f.contacts)
    }
    fn uses_stress(&self) -> bool {
        self.columns.stresslets
    }
    fn appends_to(&self) -> Option<&Path> {
        Some(&self.path)
    }
}
