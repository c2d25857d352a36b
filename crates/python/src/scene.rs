//! `dhd.Scene`: a scene from a TOML file, a TOML string or a Python dict, read by the scene crate itself, so
//! its keys, defaults and one-line errors are those of `dhd run` (docs/scenes.md).

use crate::simulation::Simulation;
use crate::SceneError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::PathBuf;

/// A scene: particles, fluid, forces, hydrodynamics and integrator, resolved with every default.
#[pyclass(module = "dhd", frozen)]
pub struct Scene {
    pub scene: dhd::scene::Scene,
    /// Where it came from (a path, `<string>` or `<dict>`), as errors and `run.json` name it.
    pub source: String,
}

/// The arguments of `Scene.from_string`: text, sets, name.
type FromString = (String, Option<Vec<String>>, String);

impl Scene {
    /// The command line's check that the scene's matrices fit in the memory available, as a `SceneError`.
    pub fn fits_in_memory(&self) -> PyResult<()> {
        dhd::runner::check_memory(&self.scene).map_err(|e| SceneError::new_err(format!("{}: {e}", self.source)))
    }
}

fn scene_error(e: impl std::fmt::Display) -> PyErr {
    SceneError::new_err(e.to_string())
}

/// A Python value as TOML: dicts as tables, lists, tuples and numpy arrays as arrays, bool, int, float, str.
fn toml_value(v: &Bound<'_, PyAny>, key: &str) -> Result<toml::Value, String> {
    use toml::Value;
    if v.is_instance_of::<PyBool>() {
        return Ok(Value::Boolean(v.extract().map_err(|e: PyErr| e.to_string())?));
    }
    if v.is_instance_of::<PyInt>() {
        return v.extract::<i64>().map(Value::Integer).map_err(|_| format!("{key}: integer out of range"));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(Value::Float(v.extract().map_err(|e: PyErr| e.to_string())?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(Value::String(v.extract().map_err(|e: PyErr| e.to_string())?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return toml_table(d, key).map(Value::Table);
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items = v.try_iter().map_err(|e| e.to_string())?;
        let values = items.enumerate().map(|(i, x)| toml_value(&x.map_err(|e| e.to_string())?, &format!("{key}.{i}")));
        return values.collect::<Result<Vec<_>, _>>().map(Value::Array);
    }
    // numpy arrays and scalars (np.int64 is not an int)
    if let Ok(list) = v.call_method0("tolist") {
        if !list.is(v) {
            return toml_value(&list, key);
        }
    }
    let kind = v.get_type().name().map(|n| n.to_string()).unwrap_or_default();
    Err(format!(
        "{key}: a {kind} has no TOML form; use a number, string, bool, list or dict (leave a key out for its default)"
    ))
}

fn toml_table(d: &Bound<'_, PyDict>, prefix: &str) -> Result<toml::Table, String> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let k: String = k.extract().map_err(|_| format!("{prefix}: keys are strings"))?;
        let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        t.insert(k, toml_value(&v, &key)?);
    }
    Ok(t)
}

#[pymethods]
impl Scene {
    /// A scene from a dict with the keys of a scene file (`{"fluid": {...}, "particles": [{...}, ...]}`);
    /// `sets` are `--set KEY=VALUE` overrides.
    #[new]
    #[pyo3(signature = (scene, sets = None))]
    fn new(scene: &Bound<'_, PyDict>, sets: Option<Vec<String>>) -> PyResult<Self> {
        let source = "<dict>".to_string();
        let table = toml_table(scene, "").map_err(|e| SceneError::new_err(format!("{source}: {e}")))?;
        let scene = dhd::scene::Scene::from_table(table, &source, &sets.unwrap_or_default()).map_err(scene_error)?;
        Ok(Scene { scene, source })
    }

    /// A scene file (TOML), with `--set KEY=VALUE` overrides.
    #[staticmethod]
    #[pyo3(signature = (path, sets = None))]
    fn from_toml(path: PathBuf, sets: Option<Vec<String>>) -> PyResult<Self> {
        let scene = dhd::scene::Scene::load(&path, &sets.unwrap_or_default()).map_err(scene_error)?;
        Ok(Scene { scene, source: path.display().to_string() })
    }

    /// A scene from TOML text; `name` stands for the file in errors.
    #[staticmethod]
    #[pyo3(signature = (text, sets = None, name = "<string>"))]
    fn from_string(text: &str, sets: Option<Vec<String>>, name: &str) -> PyResult<Self> {
        let scene = dhd::scene::Scene::parse(text, name, &sets.unwrap_or_default()).map_err(scene_error)?;
        Ok(Scene { scene, source: name.to_string() })
    }

    /// This scene with more `--set KEY=VALUE` overrides (a sweep's point, another seed).
    fn with_sets(&self, sets: Vec<String>) -> PyResult<Self> {
        let scene = dhd::scene::Scene::parse(&self.scene.to_toml(), &self.source, &sets).map_err(scene_error)?;
        Ok(Scene { scene, source: self.source.clone() })
    }

    /// The resolved scene as TOML, every default written out (`scene.resolved.toml` of a run).
    fn to_toml(&self) -> String {
        self.scene.to_toml()
    }

    /// What `dhd check` prints: the warnings, then what the scene needs and costs.
    fn check(&self) -> PyResult<Vec<String>> {
        self.fits_in_memory()?;
        let warnings = self.scene.warnings().into_iter().map(|w| format!("warning: {w}"));
        Ok(warnings.chain(dhd::runner::plan(&self.scene)).collect())
    }

    /// A simulation at time 0 (the state `dhd run` starts from).
    fn simulation(&self) -> PyResult<Simulation> {
        self.fits_in_memory()?;
        Ok(Simulation::new(self.scene.simulation()))
    }

    /// Pickling (`multiprocessing` sweeps): the resolved scene's text, read back by `from_string`.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, FromString)> {
        let s = slf.get();
        Ok((slf.get_type().getattr("from_string")?, (s.scene.to_toml(), None, s.source.clone())))
    }

    /// Number of spheres.
    fn __len__(&self) -> usize {
        self.scene.particles.len()
    }

    /// Time step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.scene.integrator.dt
    }

    /// Steps a run takes.
    #[getter]
    fn steps(&self) -> u64 {
        self.scene.integrator.steps
    }

    fn __repr__(&self) -> String {
        let s = &self.scene;
        format!(
            "Scene({}: {} spheres, model {}, scheme {}, dt {:e} s, {} steps)",
            self.source,
            s.particles.len(),
            s.hydrodynamics.model,
            s.integrator.scheme,
            s.integrator.dt,
            s.integrator.steps
        )
    }
}
