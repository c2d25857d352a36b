//! Scene errors: one line naming the file, the key, the value and the fix.

/// A problem with a scene file or a `--set` override.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The scene file, or `--set` for a command-line override.
    pub source: String,
    /// Dotted key path, e.g. `particles.0.radius`; empty for whole-file problems.
    pub key: String,
    /// The offending value as written, if there is one.
    pub value: Option<String>,
    /// What is wrong and how to fix it.
    pub message: String,
}

impl SceneError {
    pub fn new(source: &str, key: &str, value: Option<String>, message: impl Into<String>) -> Self {
        SceneError { source: source.to_string(), key: key.to_string(), value, message: message.into() }
    }
}

impl std::fmt::Display for SceneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.source)?;
        if !self.key.is_empty() {
            write!(f, ": {}", self.key)?;
            if let Some(v) = &self.value {
                write!(f, " = {v}")?;
            }
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for SceneError {}

/// Levenshtein distance, for "did you mean" suggestions.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The known name nearest to `key`.
pub fn nearest<'a>(key: &str, known: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    known.into_iter().min_by_key(|k| edit_distance(key, k))
}
