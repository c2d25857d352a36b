//! Studies: many trajectories of one scene with a number at the end (docs/studies.md). A study file is a scene
//! with a `[study]` table; the table is read here and the rest is an ordinary scene.

pub mod collision;
pub mod filtration;

use crate::scene::Scene;
use std::path::Path;

/// A study file's scene and its `[study]` table.
pub struct StudyFile {
    pub scene: Scene,
    pub study: toml::Table,
    pub file: String,
}

impl StudyFile {
    /// Reads `path`, takes its `[study]` table (empty if absent) and parses the rest as a scene with `sets`.
    pub fn load(path: &Path, sets: &[String]) -> Result<StudyFile, String> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: cannot read: {e}"))?;
        StudyFile::parse(&text, &file, sets)
    }

    pub fn parse(text: &str, file: &str, sets: &[String]) -> Result<StudyFile, String> {
        let mut table: toml::Table = text.parse().map_err(|e: toml::de::Error| format!("{file}: {}", e.message()))?;
        let study = match table.remove("study") {
            None => toml::Table::new(),
            Some(toml::Value::Table(t)) => t,
            Some(_) => return Err(format!("{file}: study: must be a table, e.g. [study] tolerance = 1e-3")),
        };
        let rest = toml::to_string(&table).map_err(|e| format!("{file}: {e}"))?;
        let scene = Scene::parse(&rest, file, sets).map_err(|e| e.to_string())?;
        Ok(StudyFile { scene, study, file: file.to_string() })
    }

    /// `study.KEY` as a positive number, or `default`.
    pub fn positive(&self, key: &str, default: f64, unit: &str) -> Result<f64, String> {
        match self.study.get(key) {
            None => Ok(default),
            Some(v) => match v.as_float().or_else(|| v.as_integer().map(|i| i as f64)) {
                Some(x) if x > 0.0 && x.is_finite() => Ok(x),
                _ => Err(format!("{}: study.{key} = {v}: must be a positive number ({unit})", self.file)),
            },
        }
    }

    /// Unknown `[study]` keys are an error naming the known ones.
    pub fn known(&self, keys: &[&str]) -> Result<(), String> {
        match self.study.keys().find(|k| !keys.contains(&k.as_str())) {
            Some(k) => Err(format!("{}: study.{k}: unknown key; known: {}", self.file, keys.join(", "))),
            None => Ok(()),
        }
    }
}
