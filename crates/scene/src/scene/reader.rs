//! Typed access to a TOML table that records which keys a scene may hold, so that every unknown key
//! is reported with the nearest known one, and every wrong value with its key path.

use super::error::{nearest, SceneError};
use std::cell::RefCell;
use std::collections::BTreeSet;
use toml::{Table, Value};

/// Where values came from: the file name, and the key paths that `--set` overrode.
pub struct Origin {
    pub file: String,
    pub overridden: BTreeSet<String>,
}

/// One TOML table being read.
pub struct Tab<'a> {
    origin: &'a Origin,
    path: String,
    table: &'a Table,
    known: RefCell<Vec<&'static str>>,
    all_known: std::cell::Cell<bool>,
}

/// Short rendering of a value for error messages.
pub fn show(v: &Value) -> String {
    let s = v.to_string();
    if s.len() > 60 {
        format!("{}...", &s[..57])
    } else {
        s
    }
}

fn type_name(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a number",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

impl<'a> Tab<'a> {
    pub fn root(origin: &'a Origin, table: &'a Table) -> Self {
        Tab {
            origin,
            path: String::new(),
            table,
            known: RefCell::new(Vec::new()),
            all_known: std::cell::Cell::new(false),
        }
    }

    /// Full dotted path of `key` in this table.
    pub fn key_path(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{}", self.path, key)
        }
    }

    fn source_of(&self, path: &str) -> &str {
        if self.origin.overridden.contains(path) {
            "--set"
        } else {
            &self.origin.file
        }
    }

    /// An error about `key` of this table, with its value if present.
    pub fn error(&self, key: &str, message: impl Into<String>) -> SceneError {
        let path = self.key_path(key);
        SceneError::new(self.source_of(&path), &path, self.table.get(key).map(show), message)
    }

    fn get(&self, key: &'static str) -> Option<&'a Value> {
        self.known.borrow_mut().push(key);
        self.table.get(key)
    }

    fn number(&self, key: &'static str, v: &Value) -> Result<f64, SceneError> {
        let x = match v {
            Value::Float(x) => *x,
            Value::Integer(i) => *i as f64,
            other => return Err(self.error(key, format!("expected a number, found {}", type_name(other)))),
        };
        if !x.is_finite() {
            return Err(self.error(key, "must be a finite number (NaN and infinity are not allowed)"));
        }
        Ok(x)
    }

    /// A required number; `hint` says what to write (unit, example).
    pub fn f64_req(&self, key: &'static str, hint: &str) -> Result<f64, SceneError> {
        match self.get(key) {
            Some(v) => self.number(key, v),
            None => Err(self.error(key, format!("missing; add `{key} = ...` ({hint})"))),
        }
    }

    pub fn f64_or(&self, key: &'static str, default: f64) -> Result<f64, SceneError> {
        self.get(key).map_or(Ok(default), |v| self.number(key, v))
    }

    /// An optional number.
    pub fn opt_f64(&self, key: &'static str) -> Result<Option<f64>, SceneError> {
        self.get(key).map(|v| self.number(key, v)).transpose()
    }

    /// An array of numbers of any length (a single number counts as an array of one).
    pub fn f64s_or(&self, key: &'static str, default: &[f64]) -> Result<Vec<f64>, SceneError> {
        let Some(v) = self.get(key) else { return Ok(default.to_vec()) };
        if matches!(v, Value::Float(_) | Value::Integer(_)) {
            return Ok(vec![self.number(key, v)?]);
        }
        let Value::Array(a) = v else {
            return Err(self.error(key, format!("expected an array of numbers, found {}", type_name(v))));
        };
        a.iter().map(|x| self.number(key, x)).collect()
    }

    pub fn vec3_or(&self, key: &'static str, default: [f64; 3]) -> Result<[f64; 3], SceneError> {
        let v = self.f64s_or(key, &default)?;
        v.try_into().map_err(|v: Vec<f64>| self.error(key, format!("expected 3 numbers [x, y, z], found {}", v.len())))
    }

    pub fn vec3_req(&self, key: &'static str, hint: &str) -> Result<[f64; 3], SceneError> {
        if self.table.contains_key(key) {
            self.vec3_or(key, [0.0; 3])
        } else {
            self.known.borrow_mut().push(key);
            Err(self.error(key, format!("missing; add `{key} = [x, y, z]` ({hint})")))
        }
    }

    /// A non-negative whole number (TOML integers, or floats such as `1e5` that are whole).
    pub fn u64_or(&self, key: &'static str, default: u64) -> Result<u64, SceneError> {
        let Some(v) = self.get(key) else { return Ok(default) };
        let x = self.number(key, v)?;
        if x < 0.0 || x.fract() != 0.0 || x > 9.0e15 {
            return Err(self.error(key, "expected a non-negative whole number"));
        }
        Ok(x as u64)
    }

    pub fn bool_or(&self, key: &'static str, default: bool) -> Result<bool, SceneError> {
        match self.get(key) {
            None => Ok(default),
            Some(Value::Boolean(b)) => Ok(*b),
            Some(other) => Err(self.error(key, format!("expected true or false, found {}", type_name(other)))),
        }
    }

    pub fn str_or(&self, key: &'static str, default: &str) -> Result<String, SceneError> {
        match self.get(key) {
            None => Ok(default.to_string()),
            Some(Value::String(s)) => Ok(s.clone()),
            Some(other) => Err(self.error(key, format!("expected a string, found {}", type_name(other)))),
        }
    }

    /// The raw value of a key, if present (for keys with several accepted shapes).
    pub fn raw(&self, key: &'static str) -> Option<&'a Value> {
        self.get(key)
    }

    /// An optional string.
    pub fn opt_str(&self, key: &'static str) -> Result<Option<String>, SceneError> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s.clone())),
            Some(other) => Err(self.error(key, format!("expected a string, found {}", type_name(other)))),
        }
    }

    /// Every entry of this table as a named sub-table (`[materials.NAME]`); marks them all known.
    pub fn any_tables(&self) -> Result<Vec<(String, Tab<'a>)>, SceneError> {
        let mut out = Vec::new();
        for (k, v) in self.table.iter() {
            match v {
                Value::Table(t) => out.push((k.clone(), self.child(k.clone(), t))),
                other => {
                    return Err(
                        self.error(k, format!("expected a table [{}.{k}], found {}", self.path, type_name(other)))
                    )
                }
            }
        }
        self.all_known.set(true);
        Ok(out)
    }

    /// A sub-table, if present.
    pub fn table(&self, key: &'static str) -> Result<Option<Tab<'a>>, SceneError> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::Table(t)) => Ok(Some(self.child(key.to_string(), t))),
            Some(other) => Err(self.error(key, format!("expected a table [{key}], found {}", type_name(other)))),
        }
    }

    /// An array of tables (`[[key]]`), empty if absent.
    pub fn tables(&self, key: &'static str) -> Result<Vec<Tab<'a>>, SceneError> {
        match self.get(key) {
            None => Ok(Vec::new()),
            Some(Value::Array(a)) => a
                .iter()
                .enumerate()
                .map(|(i, v)| match v {
                    Value::Table(t) => Ok(self.child(format!("{key}.{i}"), t)),
                    other => Err(self.error(key, format!("entry {i} should be a table, found {}", type_name(other)))),
                })
                .collect(),
            Some(other) => Err(self.error(key, format!("expected [[{key}]] tables, found {}", type_name(other)))),
        }
    }

    fn child(&self, name: String, t: &'a Table) -> Tab<'a> {
        let path = if self.path.is_empty() { name } else { format!("{}.{}", self.path, name) };
        Tab {
            origin: self.origin,
            path,
            table: t,
            known: RefCell::new(Vec::new()),
            all_known: std::cell::Cell::new(false),
        }
    }

    /// Fails on the first key that no getter asked for, suggesting the nearest known key.
    pub fn finish(&self) -> Result<(), SceneError> {
        if self.all_known.get() {
            return Ok(());
        }
        let known = self.known.borrow();
        for key in self.table.keys() {
            if !known.iter().any(|k| k == key) {
                let path = self.key_path(key);
                let hint = match nearest(key, known.iter().copied()) {
                    Some(k) => format!("unknown key; did you mean `{}`?", self.key_path(k)),
                    None => "unknown key; this table takes no keys".to_string(),
                };
                let source = self.source_of(&path).to_string();
                let msg = if source == "--set" { format!("{hint} (no such scene key)") } else { hint };
                return Err(SceneError::new(&source, &path, None, msg));
            }
        }
        Ok(())
    }
}
