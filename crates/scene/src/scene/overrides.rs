//! `--set KEY=VALUE` overrides on the parsed TOML table, before any key is read.

use super::error::SceneError;
use std::collections::BTreeSet;
use toml::{Table, Value};

/// Applies each `KEY=VALUE` (KEY a dotted path such as `particles.0.radius`; VALUE a TOML value, or a
/// bare word taken as a string). Returns the overridden key paths, so that errors name `--set`.
/// Unknown keys are caught later by the reader, like unknown keys in the file.
pub fn apply(table: &mut Table, sets: &[String]) -> Result<BTreeSet<String>, SceneError> {
    let mut paths = BTreeSet::new();
    for s in sets {
        let Some((key, raw)) = s.split_once('=') else {
            return Err(SceneError::new("--set", s, None, "expected KEY=VALUE, e.g. --set fluid.viscosity=2e-3"));
        };
        let key = key.trim();
        let raw = raw.trim();
        let value = match format!("v = {raw}").parse::<Table>() {
            Ok(mut t) => t.remove("v").expect("parsed table has v"),
            Err(_) => Value::String(raw.to_string()),
        };
        set(table, key, value, raw)?;
        paths.insert(key.to_string());
    }
    Ok(paths)
}

fn set(root: &mut Table, key: &str, value: Value, raw: &str) -> Result<(), SceneError> {
    let err = |msg: String| SceneError::new("--set", key, Some(raw.to_string()), msg);
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(err("empty component in the key path".into()));
    }
    let mut cur: &mut Value = root.entry(parts[0].to_string()).or_insert_with(|| {
        if parts.len() > 1 {
            Value::Table(Table::new())
        } else {
            Value::Boolean(false)
        }
    });
    for (depth, part) in parts.iter().enumerate().skip(1) {
        let prefix = parts[..depth].join(".");
        cur = match cur {
            Value::Table(t) => t.entry(part.to_string()).or_insert_with(|| Value::Table(Table::new())),
            Value::Array(a) => {
                let n = a.len();
                let i: usize = part
                    .parse()
                    .map_err(|_| err(format!("`{prefix}` is a list: give an index 0..{n}, e.g. {prefix}.0")))?;
                a.get_mut(i).ok_or_else(|| err(format!("index {i} is out of range: `{prefix}` has {n} entries")))?
            }
            _ => return Err(err(format!("`{prefix}` is a value, not a table"))),
        };
    }
    *cur = value;
    Ok(())
}
