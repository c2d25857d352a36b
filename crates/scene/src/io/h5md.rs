//! H5MD trajectories (de Buyl et al., Comput. Phys. Commun. 185 (2014) 1546), behind the `hdf5` feature.
//!
//! Layout: `/h5md` (version 1.1, author, creator), `/particles/all/box` (dimension 3, no boundaries),
//! time-dependent elements `/particles/all/{position, velocity, angular_velocity, orientation, force,
//! contact_force}` (and `stresslet`, `(xx, yy, zz, xy, xz, yz)` in N m, for `stokesian`) each with `step`, `time`, `value` (first dimension unlimited, chunked by frame, `unit`
//! attribute on `value`), time-independent `radius` and `species`; `/observables/NAME/{step, time, value}`;
//! `/parameters` with the resolved scene as the text attribute `scene` and scalar attributes; and for
//! scenes with contact `/contacts/{step, time, offset, pair, overlap, normal_force, tangential_force}`:
//! the contacts of frame k are rows `offset[k] .. offset[k+1]` (or to the end) of the flat arrays,
//! `pair` holding `(i, j)` with `j = -1 - wall` for walls. Scenes with bodies (or sticky materials) add the
//! time-dependent `/particles/all/body` (each sphere's body index, -1 for none, as in `trajectory.xyz`) and
//! `/bodies/{step, time, offset, members, joint, position, orientation, velocity, angular_velocity}`, the rows of
//! `bodies.csv` laid out like the contacts (frame k: rows `offset[k] ..`; `joint` 0 rigid, 1 distance;
//! the frame's motion, lab frame, SI). The file is flushed after every frame.

use dhd_core::contact::ContactRecord;
use dhd_core::system::System;
use hdf5::types::VarLenUnicode;
use hdf5::{Dataset, File, Group};
use ndarray::{s, Array1, Array2, Array3};
use std::path::Path;
use std::str::FromStr;

pub type Result<T> = std::result::Result<T, String>;

fn e<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> String + '_ {
    move |err| format!("{}: {err}", path.display())
}

struct Element {
    step: Dataset,
    time: Dataset,
    value: Dataset,
    width: usize,
}

fn text_attr(g: &hdf5::Location, name: &str, value: &str) -> hdf5::Result<()> {
    let v = VarLenUnicode::from_str(value).map_err(|err| hdf5::Error::from(err.to_string().as_str()))?;
    g.new_attr::<VarLenUnicode>().shape(()).create(name)?.write_scalar(&v)
}

fn element(g: &Group, name: &str, n: usize, width: usize, unit: &str) -> hdf5::Result<Element> {
    let grp = g.create_group(name)?;
    let step = grp.new_dataset::<i64>().chunk(64).shape(0..).create("step")?;
    let time = grp.new_dataset::<f64>().chunk(64).shape(0..).create("time")?;
    let value = if n == 0 {
        grp.new_dataset::<f64>().chunk(64).shape(0..).create("value")?
    } else {
        grp.new_dataset::<f64>().chunk((1, n, width)).shape((0.., n, width)).create("value")?
    };
    if !unit.is_empty() {
        let u = VarLenUnicode::from_str(unit).map_err(|err| hdf5::Error::from(err.to_string().as_str()))?;
        value.new_attr::<VarLenUnicode>().shape(()).create("unit")?.write_scalar(&u)?;
    }
    Ok(Element { step, time, value, width })
}

pub struct H5mdWriter {
    file: File,
    path: std::path::PathBuf,
    n: usize,
    frames: usize,
    particles: Vec<Element>,
    observables: Vec<Element>,
    contacts: Option<[Dataset; 7]>,
    contact_rows: usize,
    /// `particles/all/body` and the `/bodies` datasets, for scenes with bodies.
    bodies: Option<(Element, [Dataset; 9])>,
    body_rows: usize,
}

/// The `/bodies` datasets: step, time, offset, members, joint, then the rows' vectors of widths 3, 4, 3, 3.
const BODY_SETS: [(&str, usize); 9] = [
    ("step", 0),
    ("time", 0),
    ("offset", 0),
    ("members", 0),
    ("joint", 0),
    ("position", 3),
    ("orientation", 4),
    ("velocity", 3),
    ("angular_velocity", 3),
];

/// Names and units of the observables, in the order of `io::observables::observe`.
const OBSERVABLES: [(&str, &str); 11] = [
    ("kinetic_translational", "J"),
    ("kinetic_rotational", "J"),
    ("temperature_kinetic", "K"),
    ("temperature_translational", "K"),
    ("temperature_rotational", "K"),
    ("com_x", "m"),
    ("com_y", "m"),
    ("com_z", "m"),
    ("com_vx", "m/s"),
    ("com_vy", "m/s"),
    ("com_vz", "m/s"),
];

impl H5mdWriter {
    /// `parameters`: scalar scene parameters stored as attributes of `/parameters` beside the scene text.
    pub fn create(
        path: &Path,
        system: &System,
        scene_toml: &str,
        parameters: &[(&str, String)],
        with_contacts: bool,
        with_stresslets: bool,
        with_bodies: bool,
    ) -> Result<Self> {
        let err = e(path);
        let file = File::create(path).map_err(&err)?;
        let build = || -> hdf5::Result<H5mdWriter> {
            let h5md = file.create_group("h5md")?;
            h5md.new_attr::<i32>().shape(2).create("version")?.write_raw(&[1, 1])?;
            let author = h5md.create_group("author")?;
            text_attr(&author, "name", "dhd users")?;
            let creator = h5md.create_group("creator")?;
            text_attr(&creator, "name", "dhd")?;
            text_attr(&creator, "version", env!("CARGO_PKG_VERSION"))?;
            let all = file.create_group("particles")?.create_group("all")?;
            let bx = all.create_group("box")?;
            bx.new_attr::<i32>().shape(()).create("dimension")?.write_scalar(&3)?;
            let none = VarLenUnicode::from_str("none").expect("ascii");
            bx.new_attr::<VarLenUnicode>().shape(3).create("boundary")?.write_raw(&[
                none.clone(),
                none.clone(),
                none,
            ])?;
            let n = system.len();
            let mut particles = vec![
                element(&all, "position", n, 3, "m")?,
                element(&all, "velocity", n, 3, "m s-1")?,
                element(&all, "angular_velocity", n, 3, "rad s-1")?,
                element(&all, "orientation", n, 4, "")?,
                element(&all, "force", n, 3, "N")?,
                element(&all, "contact_force", n, 3, "N")?,
            ];
            if with_stresslets {
                particles.push(element(&all, "stresslet", n, 6, "N m")?);
            }
            let radius = all.new_dataset::<f64>().shape(n).create("radius")?;
            radius.write_raw(&system.particles.iter().map(|p| p.radius).collect::<Vec<_>>())?;
            text_attr(&radius, "unit", "m")?;
            all.new_dataset::<i32>().shape(n).create("species")?.write_raw(&vec![0i32; n])?;
            let obs = file.create_group("observables")?;
            let observables = OBSERVABLES
                .iter()
                .map(|(name, unit)| element(&obs, name, 0, 1, unit))
                .collect::<hdf5::Result<Vec<_>>>()?;
            let params = file.create_group("parameters")?;
            text_attr(&params, "scene", scene_toml)?;
            params.new_attr::<i64>().shape(()).create("particles")?.write_scalar(&(n as i64))?;
            for (name, value) in parameters {
                match value.parse::<f64>() {
                    Ok(x) => params.new_attr::<f64>().shape(()).create(*name)?.write_scalar(&x)?,
                    Err(_) => text_attr(&params, name, value)?,
                }
            }
            let contacts = if with_contacts {
                let c = file.create_group("contacts")?;
                let d1 = |name: &str| c.new_dataset::<f64>().chunk(1024).shape(0..).create(name);
                Some([
                    c.new_dataset::<i64>().chunk(64).shape(0..).create("step")?,
                    c.new_dataset::<f64>().chunk(64).shape(0..).create("time")?,
                    c.new_dataset::<i64>().chunk(64).shape(0..).create("offset")?,
                    c.new_dataset::<i64>().chunk((1024, 2)).shape((0.., 2)).create("pair")?,
                    d1("overlap")?,
                    d1("normal_force")?,
                    c.new_dataset::<f64>().chunk((1024, 3)).shape((0.., 3)).create("tangential_force")?,
                ])
            } else {
                None
            };
            let bodies = if with_bodies {
                let index = all.create_group("body")?;
                let el = Element {
                    step: index.new_dataset::<i64>().chunk(64).shape(0..).create("step")?,
                    time: index.new_dataset::<f64>().chunk(64).shape(0..).create("time")?,
                    value: index.new_dataset::<i64>().chunk((1, n)).shape((0.., n)).create("value")?,
                    width: 1,
                };
                let b = file.create_group("bodies")?;
                let mut sets = Vec::new();
                for (k, (name, width)) in BODY_SETS.iter().enumerate() {
                    let d = match (k, width) {
                        (1, _) => b.new_dataset::<f64>().chunk(64).shape(0..).create(*name)?,
                        (_, 0) => b.new_dataset::<i64>().chunk(64).shape(0..).create(*name)?,
                        _ => b.new_dataset::<f64>().chunk((256, *width)).shape((0.., *width)).create(*name)?,
                    };
                    sets.push(d);
                }
                text_attr(&sets[4], "legend", "0 rigid, 1 distance")?;
                for (k, unit) in [(5, "m"), (7, "m s-1"), (8, "rad s-1")] {
                    text_attr(&sets[k], "unit", unit)?;
                }
                Some((el, sets.try_into().expect("nine datasets")))
            } else {
                None
            };
            Ok(H5mdWriter {
                file: file.clone(),
                path: path.to_path_buf(),
                n,
                frames: 0,
                particles,
                observables,
                contacts,
                contact_rows: 0,
                bodies,
                body_rows: 0,
            })
        };
        build().map_err(&err)
    }

    /// Reopens a file written by [`create`](Self::create) and cuts every dataset back to its first `frames`
    /// frames (resuming from a checkpoint), so that appending continues it exactly.
    pub fn resume(path: &Path, frames: usize) -> Result<Self> {
        let err = e(path);
        let file = File::open_rw(path).map_err(&err)?;
        let open = || -> hdf5::Result<H5mdWriter> {
            let n = file.dataset("particles/all/radius")?.shape()[0];
            let el = |base: &str, width: usize| -> hdf5::Result<Element> {
                Ok(Element {
                    step: file.dataset(&format!("{base}/step"))?,
                    time: file.dataset(&format!("{base}/time"))?,
                    value: file.dataset(&format!("{base}/value"))?,
                    width,
                })
            };
            let mut particles = Vec::new();
            for (name, w) in [
                ("position", 3),
                ("velocity", 3),
                ("angular_velocity", 3),
                ("orientation", 4),
                ("force", 3),
                ("contact_force", 3),
                ("stresslet", 6),
            ] {
                if name == "stresslet" && !file.link_exists("particles/all/stresslet") {
                    continue;
                }
                let x = el(&format!("particles/all/{name}"), w)?;
                x.step.resize(frames)?;
                x.time.resize(frames)?;
                x.value.resize((frames, n, w))?;
                particles.push(x);
            }
            let mut observables = Vec::new();
            for (name, _) in OBSERVABLES {
                let x = el(&format!("observables/{name}"), 1)?;
                for d in [&x.step, &x.time, &x.value] {
                    d.resize(frames)?;
                }
                observables.push(x);
            }
            let (contacts, rows) = if file.link_exists("contacts") {
                let d = |name: &str| file.dataset(&format!("contacts/{name}"));
                let sets = [
                    d("step")?,
                    d("time")?,
                    d("offset")?,
                    d("pair")?,
                    d("overlap")?,
                    d("normal_force")?,
                    d("tangential_force")?,
                ];
                let offsets: Vec<i64> = sets[2].read_raw()?;
                let rows = offsets.get(frames).map_or(sets[3].shape()[0], |&o| o as usize);
                for k in 0..3 {
                    sets[k].resize(frames)?;
                }
                sets[3].resize((rows, 2))?;
                sets[4].resize(rows)?;
                sets[5].resize(rows)?;
                sets[6].resize((rows, 3))?;
                (Some(sets), rows)
            } else {
                (None, 0)
            };
            let (bodies, body_rows) = if file.link_exists("bodies") {
                let index = el("particles/all/body", 1)?;
                index.step.resize(frames)?;
                index.time.resize(frames)?;
                index.value.resize((frames, n))?;
                let sets: Vec<Dataset> = BODY_SETS
                    .iter()
                    .map(|(name, _)| file.dataset(&format!("bodies/{name}")))
                    .collect::<hdf5::Result<_>>()?;
                let offsets: Vec<i64> = sets[2].read_raw()?;
                let rows = offsets.get(frames).map_or(sets[3].shape()[0], |&o| o as usize);
                for (k, (_, width)) in BODY_SETS.iter().enumerate() {
                    match (k, width) {
                        (0..=2, _) => sets[k].resize(frames)?,
                        (_, 0) => sets[k].resize(rows)?,
                        _ => sets[k].resize((rows, *width))?,
                    }
                }
                (Some((index, sets.try_into().expect("nine datasets"))), rows)
            } else {
                (None, 0)
            };
            Ok(H5mdWriter {
                file: file.clone(),
                path: path.to_path_buf(),
                n,
                frames,
                particles,
                observables,
                contacts,
                contact_rows: rows,
                bodies,
                body_rows,
            })
        };
        open().map_err(&err)
    }

    /// Appends one frame; `qp` (6N), `contact` (3N) and `stresslet` (6N) as in the XYZ writer.
    pub fn write_frame(
        &mut self,
        system: &System,
        qp: &[f64],
        contact: &[f64],
        stresslet: Option<&[f64]>,
        obs: &[f64; 11],
        contacts: &[ContactRecord],
    ) -> Result<()> {
        let path = self.path.clone();
        let err = e(&path);
        let k = self.frames;
        let n = self.n;
        let s = &system.state;
        let (step, time) = (s.step as i64, s.time);
        let mut data: Vec<Vec<f64>> = vec![
            s.positions.iter().flat_map(|p| [p.x, p.y, p.z]).collect(),
            (0..n).flat_map(|i| s.velocity[6 * i..6 * i + 3].to_vec()).collect(),
            (0..n).flat_map(|i| s.velocity[6 * i + 3..6 * i + 6].to_vec()).collect(),
            s.orientations.iter().flat_map(|q| [q.coords[0], q.coords[1], q.coords[2], q.coords[3]]).collect(),
            (0..n).flat_map(|i| qp[6 * i..6 * i + 3].to_vec()).collect(),
            contact.to_vec(),
        ];
        if self.particles.len() > data.len() {
            data.push(stresslet.map_or_else(|| vec![f64::NAN; 6 * n], <[f64]>::to_vec));
        }
        let write = || -> hdf5::Result<()> {
            for (el, d) in self.particles.iter().zip(data) {
                el.step.resize(k + 1)?;
                el.step.write_slice(&[step], s![k..k + 1])?;
                el.time.resize(k + 1)?;
                el.time.write_slice(&[time], s![k..k + 1])?;
                el.value.resize((k + 1, n, el.width))?;
                let a = Array3::from_shape_vec((1, n, el.width), d).expect("frame shape");
                el.value.write_slice(&a, s![k..k + 1, .., ..])?;
            }
            for (el, v) in self.observables.iter().zip(obs) {
                for (ds, x) in [(&el.step, None), (&el.time, Some(time)), (&el.value, Some(*v))] {
                    ds.resize(k + 1)?;
                    match x {
                        None => ds.write_slice(&[step], s![k..k + 1])?,
                        Some(x) => ds.write_slice(&[x], s![k..k + 1])?,
                    }
                }
            }
            if let Some([cs, ct, co, cp, cx, cn, ctf]) = &self.contacts {
                let (r0, m) = (self.contact_rows, contacts.len());
                cs.resize(k + 1)?;
                cs.write_slice(&[step], s![k..k + 1])?;
                ct.resize(k + 1)?;
                ct.write_slice(&[time], s![k..k + 1])?;
                co.resize(k + 1)?;
                co.write_slice(&[r0 as i64], s![k..k + 1])?;
                if m > 0 {
                    let pairs: Vec<i64> = contacts
                        .iter()
                        .flat_map(|c| [c.i as i64, c.j.map_or(-1 - c.wall as i64, |j| j as i64)])
                        .collect();
                    cp.resize((r0 + m, 2))?;
                    cp.write_slice(&Array2::from_shape_vec((m, 2), pairs).expect("pairs"), s![r0..r0 + m, ..])?;
                    cx.resize(r0 + m)?;
                    cx.write_slice(&Array1::from_iter(contacts.iter().map(|c| c.overlap)), s![r0..r0 + m])?;
                    cn.resize(r0 + m)?;
                    cn.write_slice(&Array1::from_iter(contacts.iter().map(|c| c.normal)), s![r0..r0 + m])?;
                    let t: Vec<f64> =
                        contacts.iter().flat_map(|c| [c.tangential.x, c.tangential.y, c.tangential.z]).collect();
                    ctf.resize((r0 + m, 3))?;
                    ctf.write_slice(&Array2::from_shape_vec((m, 3), t).expect("tangential"), s![r0..r0 + m, ..])?;
                }
                self.contact_rows += m;
            }
            if let Some((index, sets)) = &self.bodies {
                let kin = &system.kinematics;
                let of: Vec<i64> = (0..n).map(|i| kin.body_of(i).map_or(-1, |b| b as i64)).collect();
                index.step.resize(k + 1)?;
                index.step.write_slice(&[step], s![k..k + 1])?;
                index.time.resize(k + 1)?;
                index.time.write_slice(&[time], s![k..k + 1])?;
                index.value.resize((k + 1, n))?;
                index.value.write_slice(&Array2::from_shape_vec((1, n), of).expect("row"), s![k..k + 1, ..])?;
                let (r0, m) = (self.body_rows, kin.bodies().count());
                sets[0].resize(k + 1)?;
                sets[0].write_slice(&[step], s![k..k + 1])?;
                sets[1].resize(k + 1)?;
                sets[1].write_slice(&[time], s![k..k + 1])?;
                sets[2].resize(k + 1)?;
                sets[2].write_slice(&[r0 as i64], s![k..k + 1])?;
                if m > 0 {
                    let mut counts = (Vec::new(), Vec::new());
                    let mut vectors: [Vec<f64>; 4] = Default::default();
                    for (_, body) in kin.bodies() {
                        counts.0.push(body.members.len() as i64);
                        counts.1.push(i64::from(body.joint() == dhd_core::body::Joint::Distance));
                        let (v, w) = body.velocity(s);
                        let q = body.orientation.coords;
                        vectors[0].extend(body.centre.iter());
                        vectors[1].extend(q.iter());
                        vectors[2].extend(v.iter());
                        vectors[3].extend(w.iter());
                    }
                    for (d, c) in [(&sets[3], counts.0), (&sets[4], counts.1)] {
                        d.resize(r0 + m)?;
                        d.write_slice(&Array1::from(c), s![r0..r0 + m])?;
                    }
                    for (j, values) in vectors.into_iter().enumerate() {
                        let width = BODY_SETS[5 + j].1;
                        sets[5 + j].resize((r0 + m, width))?;
                        let a = Array2::from_shape_vec((m, width), values).expect("body rows");
                        sets[5 + j].write_slice(&a, s![r0..r0 + m, ..])?;
                    }
                }
                self.body_rows += m;
            }
            self.file.flush()
        };
        write().map_err(&err)?;
        self.frames += 1;
        Ok(())
    }
}

impl super::Output for H5mdWriter {
    fn write(&mut self, f: &super::Frame) -> super::Result<()> {
        let obs = super::observables::observe(f.system);
        self.write_frame(f.system, f.forces, f.contact_force, f.stresslets, &obs, f.contacts)
            .map_err(|m| super::OutputError::other(&self.path, m))
    }
}
