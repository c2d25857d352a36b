//! No allocation inside the step loop: a counting global allocator around steps of dense scenes.
//! The dense path (rpy, Brownian or not; free-draining) allocates nothing after the first step, in every
//! scheme (the exponential scheme's eigendecomposition and the explicit scheme's rate estimate included). Near-field
//! scenes rebuild a cell list per update (O(N) bytes, no matrix): bounded here far below one matrix.

use dhd::bench::lattice_system;
use dhd::forces;
use dhd::hydro::Model;
use dhd::simulation::Simulation;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

struct Counting;
static COUNT: AtomicUsize = AtomicUsize::new(0);
static BYTES: AtomicUsize = AtomicUsize::new(0);
static ON: AtomicBool = AtomicBool::new(false);
/// One measurement at a time (tests run in parallel threads and share the allocator).
static LOCK: Mutex<()> = Mutex::new(());

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        if ON.load(Ordering::Relaxed) {
            COUNT.fetch_add(1, Ordering::Relaxed);
            BYTES.fetch_add(l.size(), Ordering::Relaxed);
        }
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static A: Counting = Counting;

/// Allocations and bytes over `steps` steps after two warm-up steps. The counter sees every thread
/// (the assembly runs on rayon's workers), so a one-time allocation elsewhere in the process (thread
/// start-up, the test harness) can land in the window: the least of three windows is returned. An
/// allocation in the step loop repeats in every window.
fn count(model: Model, scheme: &str, n: usize, temperature: f64, steps: usize) -> (usize, usize) {
    let _g = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let sys = lattice_system(n, temperature);
    let forces = forces::for_system(&sys);
    let integ = dhd::integrate::Scheme::parse(scheme).expect("scheme").build();
    // explicit is stable only below 2 tau_min = 1.4e-7 s here
    let dt = if scheme == "explicit" { 1e-8 } else { 1e-6 };
    let mut sim = Simulation::new(sys, model, Default::default(), forces, integ, dt, 1);
    sim.step().expect("warm-up");
    sim.step().expect("warm-up");
    let mut least = (usize::MAX, usize::MAX);
    for _ in 0..3 {
        COUNT.store(0, Ordering::SeqCst);
        BYTES.store(0, Ordering::SeqCst);
        ON.store(true, Ordering::SeqCst);
        for _ in 0..steps {
            sim.step().expect("step");
        }
        ON.store(false, Ordering::SeqCst);
        least = least.min((COUNT.load(Ordering::SeqCst), BYTES.load(Ordering::SeqCst)));
    }
    least
}

#[test]
fn dense_steps_do_not_allocate() {
    // N = 80 runs the parallel assembly (from N = 64)
    for (model, scheme, t) in [
        (Model::Rpy, "drag-implicit", 298.15),
        (Model::Rpy, "drag-implicit", 0.0),
        (Model::Rpy, "overdamped", 298.15),
        (Model::Rpy, "explicit", 298.15),
        (Model::Rpy, "exponential", 298.15),
        (Model::FreeDraining, "drag-implicit", 298.15),
        (Model::FreeDraining, "explicit", 298.15),
        (Model::FreeDraining, "exponential", 298.15),
        (Model::FreeDraining, "overdamped", 298.15),
    ] {
        let (allocs, bytes) = count(model, scheme, 80, t, 5);
        assert_eq!(allocs, 0, "{model:?} {scheme} kT>0 {}: {allocs} allocations ({bytes} bytes) in 5 steps", t > 0.0);
    }
    // N = 200 (n = 1200): faer factors on both threads, and its rayon tasks allocate small blocks
    // (measured: about 7000 of 22 bytes per step, 1.4 % of one matrix, in thousands of tasks); dhd adds none
    let (allocs, bytes) = count(Model::Rpy, "drag-implicit", 200, 298.15, 2);
    let matrix = 8 * 1200 * 1200;
    assert!(bytes / 2 * 50 < matrix, "parallel factorisation: {allocs} allocations ({bytes} bytes) in 2 steps");
}

#[test]
fn near_field_steps_allocate_no_matrix() {
    // cell lists and pair lists are rebuilt per update (three per Brownian step with the midpoint):
    // O(N) bytes, so doubling N doubles them, where a hidden matrix would quadruple them
    let (_, small) = count(Model::RpyLubrication, "drag-implicit", 80, 298.15, 5);
    let (allocs, large) = count(Model::RpyLubrication, "drag-implicit", 160, 298.15, 5);
    let matrix = 8 * 960 * 960;
    assert!((large as f64) < 3.0 * small as f64, "bytes per 5 steps: {small} at N = 80, {large} at N = 160");
    assert!(
        large / 5 * 10 < matrix,
        "{allocs} allocations, {large} bytes in 5 steps at N = 160 (one matrix: {matrix})"
    );
}
