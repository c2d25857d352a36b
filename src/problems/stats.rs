//! Sample statistics for the stochastic cases: means and standard errors over independent samples.

/// Mean and standard error of the mean of independent samples.
pub fn mean_se(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

/// Simpson's weight of node `k` of `0..=m` (`m` even): 1 at the ends, 4 at odd nodes, 2 at even ones; the
/// rule is `h / 3 sum_k w_k f_k`.
pub fn simpson_weight(k: usize, m: usize) -> f64 {
    if k == 0 || k == m {
        1.0
    } else if k % 2 == 1 {
        4.0
    } else {
        2.0
    }
}

/// A fixed-length ring of the last `cap` snapshots.
pub struct Ring<T> {
    items: Vec<T>,
    cap: usize,
    next: usize,
    len: usize,
}

impl<T: Clone> Ring<T> {
    pub fn new(cap: usize) -> Self {
        Ring { items: Vec::with_capacity(cap), cap, next: 0, len: 0 }
    }
    pub fn push(&mut self, v: T) {
        if self.items.len() < self.cap {
            self.items.push(v);
        } else {
            self.items[self.next] = v;
        }
        self.next = (self.next + 1) % self.cap;
        self.len = (self.len + 1).min(self.cap);
    }
    /// The snapshot `lag` pushes ago (0 = the newest), if kept.
    pub fn back(&self, lag: usize) -> Option<&T> {
        if lag >= self.len {
            return None;
        }
        Some(&self.items[(self.next + self.cap - 1 - lag) % self.cap])
    }
}
