//! No allocation inside the step loop: a counting global allocator around steps of dense scenes.
//! The dense path (rpy, Brownian or not; free-draining) allocates nothing after the first step, in every
//! scheme (the exponential scheme's eigendecomposition and the explicit scheme's rate estimate included). The
//! near field and contact search their neighbours in cell lists they keep, so they allocate nothing either.

use dhd::bench::lattice_system;
use dhd::contact::{Contact, Material, Wall};
use dhd::forces;
use dhd::geometry::Plane;
use dhd::hydro::Model;
use dhd::simulation::Simulation;
use nalgebra::Vector3;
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
    count_with(model, scheme, n, temperature, steps, false, 2)
}

/// [`count`], with Hertz contact between the spheres and with a wall just below the lowest layer when
/// `contact` (the lattice's spheres are 1 radius apart, so every neighbour is a contact candidate), on a
/// pool of `threads` workers. Everything runs on a worker of that pool: a call from outside queues a job in
/// the pool's injector, which allocates a block per 63 jobs (rayon's cost, not the step's).
fn count_with(
    model: Model,
    scheme: &str,
    n: usize,
    temperature: f64,
    steps: usize,
    contact: bool,
    threads: usize,
) -> (usize, usize) {
    let _g = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    pool(threads).install(|| measure(model, scheme, n, temperature, steps, contact))
}

/// One pool per size for the whole test program: a pool dropped while another measures would tear its
/// threads down (and free, even allocate, their thread-locals) inside the window.
fn pool(threads: usize) -> &'static rayon::ThreadPool {
    static POOLS: [std::sync::OnceLock<rayon::ThreadPool>; 2] =
        [std::sync::OnceLock::new(), std::sync::OnceLock::new()];
    POOLS[threads - 1]
        .get_or_init(|| rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool"))
}

fn measure(model: Model, scheme: &str, n: usize, temperature: f64, steps: usize, contact: bool) -> (usize, usize) {
    let sys = lattice_system(n, temperature);
    let mut forces = forces::for_system(&sys);
    if contact {
        let m = Material {
            young: 1e8,
            poisson: 0.3,
            damping: 1e-7,
            friction: 0.3,
            tangential_damping: 1e-3,
            sticky: false,
        };
        let plane = Plane { point: Vector3::new(0.0, 0.0, -1.0e-6), normal: Vector3::z() };
        let wall = Wall { surface: dhd::geometry::Surface::Plane(plane), material: m.clone() };
        forces.push(Box::new(Contact::new(vec![Some(m); n], vec![wall], 50.0)));
    }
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
    // N = 200 (n = 1200) is where faer factors in parallel; its rayon tasks allocate small blocks of their
    // own (measured: about 7000 of 43 bytes per step, 2.6 % of one matrix, on 2 threads). On one thread
    // faer factors sequentially, and the step at this size allocates nothing.
    let (allocs, bytes) = count_with(Model::Rpy, "drag-implicit", 200, 298.15, 2, false, 1);
    assert_eq!(allocs, 0, "N = 200 on one thread: {allocs} allocations ({bytes} bytes) in 2 steps");
}

#[test]
fn near_field_contact_and_multiblob_steps_do_not_allocate() {
    for (model, contact, n) in [
        (Model::RpyLubrication, false, 80),
        (Model::RpyLubrication, true, 80),
        (Model::FreeDraining, true, 80),
        (Model::Stokesian, true, 30),
    ] {
        let (allocs, bytes) = count_with(model, "drag-implicit", n, 298.15, 5, contact, 2);
        assert_eq!(allocs, 0, "{model:?} contact {contact}: {allocs} allocations ({bytes} bytes) in 5 steps");
    }
    // the multiblob model forms R in buffers it keeps (8 spheres: a 1008 x 1008 blob mobility)
    let model = Model::Multiblob(dhd::hydro::multiblob::Shell::B42);
    let (allocs, bytes) = count_with(model, "drag-implicit", 8, 298.15, 3, false, 2);
    assert_eq!(allocs, 0, "multiblob: {allocs} allocations ({bytes} bytes) in 3 steps");
}
