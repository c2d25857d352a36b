//! Unfavourable deposition (docs/studies.md): the attachment efficiency of a study whose double layer puts a
//! barrier before the collector, against its favourable twin (the double layer removed, every seed the same).

use super::{wilson, Fate, Release};
use serde::Serialize;

/// The attachment efficiency of an unfavourable study against its favourable twin (the double layer
/// removed, everything else and every seed the same).
#[derive(Clone, Debug, Serialize)]
pub struct Attachment {
    pub favourable_efficiency: f64,
    pub favourable_captured: usize,
    /// `alpha = captured / favourable_captured`.
    pub alpha: f64,
    /// Wilson's 95 % interval of `alpha`, read as the fraction of the favourable captures that the barrier
    /// lets through (exact where the unfavourable captures are among the favourable ones, the common case
    /// with common seeds; the number of those that are not is `not_favourable`).
    pub ci_low: f64,
    pub ci_high: f64,
    pub not_favourable: usize,
}

/// `alpha` from the releases of an unfavourable study and of its favourable twin (same seeds, in order), whose
/// tube holds `scale = (R_rel / a_c)^2` times the collector's area.
pub(super) fn attachment(releases: &[Release], favourable: &[Release], scale: f64) -> Attachment {
    let hit = |r: &Release| r.fate == Fate::Captured;
    let captured = releases.iter().filter(|r| hit(r)).count();
    let favourable_captured = favourable.iter().filter(|r| hit(r)).count();
    let both = releases.iter().zip(favourable).filter(|(u, f)| hit(u) && hit(f)).count();
    let (lo, hi) = wilson(both, favourable_captured.max(1));
    Attachment {
        favourable_efficiency: scale * favourable_captured as f64 / favourable.len() as f64,
        favourable_captured,
        alpha: captured as f64 / favourable_captured.max(1) as f64,
        ci_low: lo,
        ci_high: hi,
        not_favourable: captured - both,
    }
}
