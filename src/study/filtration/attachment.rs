//! Unfavourable deposition (docs/studies.md): the attachment efficiency of a study whose double layer puts a
//! barrier before the collector, against its favourable twin (the double layer removed, every seed the same).

use super::{run, wilson, Fate, Release};
use crate::study::StudyFile;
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

/// The favourable twin of an unfavourable study (module docs) and `alpha`, from the same seeds.
pub(super) fn attachment(study: &StudyFile, releases: &[Release], progress: bool) -> Result<Attachment, String> {
    let mut twin = study.clone();
    twin.scene.double_layer = None;
    let fav = run(&twin, progress)?;
    let hit = |r: &Release| r.fate == Fate::Captured;
    let captured = releases.iter().filter(|r| hit(r)).count();
    let both = releases.iter().zip(&fav.releases).filter(|(u, f)| hit(u) && hit(f)).count();
    let (lo, hi) = wilson(both, fav.captured.max(1));
    Ok(Attachment {
        favourable_efficiency: fav.efficiency,
        favourable_captured: fav.captured,
        alpha: captured as f64 / fav.captured.max(1) as f64,
        ci_low: lo,
        ci_high: hi,
        not_favourable: captured - both,
    })
}
