//! The planner's decisions (docs/planner.md §3), in the order they depend on each other: the near field, the
//! stresslets, the far field, the noise and its drift, inertia and the scheme, and the refresh of the
//! hydrodynamics. Each keeps the reference's option unless the estimate of what the simpler one drops is within
//! the budget; the errors of the decisions taken add up (each bounds its own part).

use super::estimates::{cluster_overcount, far_field, gap_where, loads, pair_error, wall_error, FarField};
use super::needs::{drift_needed, largest_close_cluster};
use super::numbers::driven;
use super::{Decision, Plan};
use crate::scene::{FlowSpec, Scene};
use dhd_core::hydro::lubrication::ScalarCache;
use dhd_core::hydro::twobody::table::XI_MAX;
use dhd_core::hydro::{stokes, Hydrodynamics, Model};
use dhd_core::integrate::Scheme;
use dhd_core::system::System;
use nalgebra::Vector3;
use std::collections::HashMap;
use std::f64::consts::PI;

/// The largest reuse distance a plan sets (radii): beyond it the first-order error was not measured
/// (docs/performance.md, reuse across steps).
const REUSE_MAX: f64 = 0.1;

/// The largest coupling between hydrodynamic blocks that an inertial scheme carries a sub-step late
/// (`Setting::blocks`).
const COUPLING_MAX: f64 = 0.25;

/// The plan for `scene`, taken as the reference (its model and scheme are the most accurate the plan may keep).
/// Decisions on the physics (near field, stresslets, far field, noise, refresh) are taken when the scene has
/// `hydrodynamics.model = "auto"`, the scheme when it has `integrator.scheme = "auto"`; otherwise they are
/// advice. Costs `O(N^2)` (every pair once, no matrix).
pub fn plan(scene: &Scene) -> Plan {
    let s = Setting::new(scene);
    let tol = scene.budget.tolerance;
    let (auto_model, auto_scheme) = (scene.budget.auto_model, scene.budget.auto_scheme);
    let reference = scene.model();
    let mut decisions = Vec::new();
    let mut model = reference;
    // what is left of the budget: each simplification taken draws its estimated error from it; the near-field
    // cutoff and the reuse distance, continuous, share what the others leave
    let mut budget = tol;
    let mut take = |d: Decision, budget: &mut f64| {
        if d.applied {
            *budget -= d.error;
        }
        decisions.push(d);
    };

    // near field and stresslets
    let near = s.near_field(scene);
    let (without, worst) = near.without();
    let near_kept = reference.near_field() && without > budget;
    if reference.near_field() && !near_kept {
        model = Model::Rpy;
    }
    if reference == Model::Stokesian && near_kept {
        let size = largest_close_cluster(scene);
        let over = cluster_overcount(size);
        let observed = scene.output.volume.is_some();
        let keep = over > budget || observed;
        take(
            Decision {
                what: "stresslets",
                estimate: if observed {
                    "output.volume: the relative viscosity is made of the stresslets".into()
                } else {
                    format!("largest close cluster {size} spheres: the pairwise near field over-counts {over:.2e}")
                },
                chosen: if keep { "kept (stokesian)".into() } else { "dropped (rpy+lubrication)".into() },
                error: if keep { 0.0 } else { over },
                applied: auto_model,
            },
            &mut budget,
        );
        if !keep {
            model = Model::RpyLubrication;
        }
    }

    // far field
    if model == Model::Rpy && reference.far_field() {
        let collector = s.collector_far(&near.collector);
        let walls = scene.walls.iter().any(|w| w.hydrodynamic);
        let error = s.far.error() + collector;
        let drop = !walls && error + if reference.near_field() { without } else { 0.0 } <= budget;
        take(
            Decision {
                what: "far field",
                estimate: format!(
                    "summed far field {:.2e} (coherent {:.2e}, incoherent {:.2e}, particle {}; the nearest neighbour \
                     alone {:.2e}){}{}",
                    s.far.error(),
                    s.far.coherent,
                    s.far.incoherent,
                    s.far.worst,
                    s.far.nearest,
                    if collector > 0.0 {
                        format!("; the collector's reflection {collector:.2e}")
                    } else {
                        String::new()
                    },
                    if walls { "; hydrodynamic walls need it" } else { "" }
                ),
                chosen: if drop { "free-draining".into() } else { "kept (rpy)".into() },
                error: if drop { error } else { 0.0 },
                applied: auto_model,
            },
            &mut budget,
        );
        if drop {
            model = Model::FreeDraining;
        }
    }

    // noise and drift
    let mut brownian = s.kt > 0.0;
    if brownian {
        let (e, class) = s.noise();
        let drop = e <= budget;
        take(
            Decision {
                what: "noise",
                estimate: format!(
                    "Brownian displacement over the run against the driven one, sqrt(6 D T) / (U T) = {e:.2e} ({class})"
                ),
                chosen: if drop { "dropped (fluid.temperature = 0)".into() } else { "kept".into() },
                error: if drop { e } else { 0.0 },
                applied: auto_model,
            },
            &mut budget,
        );
        brownian = !drop;
    }

    // inertia and scheme
    let reference_scheme = scene.integrator.scheme;
    let (scheme, scheme_error, why) = s.scheme(scene, model, brownian, budget);
    take(
        Decision {
            what: "inertia and scheme",
            estimate: why,
            chosen: scheme.name().into(),
            error: if scheme == reference_scheme { 0.0 } else { scheme_error },
            applied: auto_scheme,
        },
        &mut budget,
    );
    if brownian {
        let mut probe = scene.clone();
        probe.hydrodynamics.model = model;
        let needed = drift_needed(&probe);
        let method = scheme.build().drift_method().map(|m| m.description);
        take(
            Decision {
                what: "drift",
                estimate: if needed {
                    "the mobility has a divergence (near field, hydrodynamic walls or turning bodies)".into()
                } else {
                    "div M = 0 (no near field, no walls, no turning bodies)".into()
                },
                chosen: match (needed, method) {
                    (true, Some(d)) => format!("kept: {d}"),
                    (true, None) => "none needed (the scheme resolves tau)".into(),
                    (false, _) => "none".into(),
                },
                error: 0.0,
                applied: auto_model,
            },
            &mut budget,
        );
    }

    // blocks: far-apart groups as dense blocks of their own, from half of what is left (the cutoff and the
    // refresh share the rest)
    let final_scheme = if auto_scheme { scheme } else { reference_scheme };
    let mut blocks = Blocks::one();
    if let Some(why_not) = blocks_refused(scene, model, final_scheme, brownian) {
        if matches!(model, Model::Rpy | Model::RpyLubrication) && scene.particles.len() > 1 {
            take(
                Decision {
                    what: "blocks",
                    estimate: why_not.into(),
                    chosen: "one dense block".into(),
                    error: 0.0,
                    applied: auto_model,
                },
                &mut budget,
            );
        }
    } else {
        let (choice, why) = s.blocks(model, final_scheme, brownian, &near, budget / 2.0);
        let chosen = if choice.count > 1 {
            format!("{} blocks at gap {:.3} (largest {} spheres)", choice.count, choice.gap, choice.largest)
        } else {
            "one dense block".into()
        };
        take(Decision { what: "blocks", estimate: why, chosen, error: choice.error, applied: auto_model }, &mut budget);
        if auto_model {
            blocks = choice;
        }
    }

    // the near-field cutoff, then the refresh, from what is left
    let dense = Hydrodynamics::dense_matrices(model, false, false) > 0;
    let reusable = dense && !brownian;
    let cutoff = model.near_field().then(|| near.cutoff(if reusable { budget / 2.0 } else { budget }));
    if reference.near_field() {
        let with = cutoff.map_or(0.0, |c| near.summed(c).0);
        take(
            Decision {
                what: "near field",
                estimate: format!(
                    "summed pair and wall errors over the run without it {without:.2e} (particle {worst}; closest \
                     approach {:.2e}; one equal pair alone needs it below {:.3})",
                    near.closest,
                    gap_where(|xi| pair_error(&ScalarCache::default(), 1.0, xi), tol, scene.hydrodynamics.roughness)
                        .unwrap_or(0.0)
                ),
                chosen: match cutoff {
                    Some(c) => format!("kept, cutoff {c:.3} ({} pairs within it now)", near.within(c)),
                    None => "none".into(),
                },
                error: if cutoff.is_some() { with } else { without },
                applied: auto_model,
            },
            &mut budget,
        );
    }
    let (reuse, reuse_error, updates, sensitivity) = s.reuse(model, cutoff, brownian, budget.max(0.0));
    if dense {
        take(
            Decision {
                what: "refresh",
                estimate: if brownian {
                    "Brownian: a held R loses the drift".into()
                } else {
                    format!("held-hydrodynamics error per radius moved {sensitivity:.2e}")
                },
                chosen: if reuse > 0.0 {
                    format!("reuse_distance {reuse:.3e} ({:.0} % of steps update)", 100.0 * updates)
                } else {
                    "update every step".into()
                },
                error: reuse_error,
                applied: auto_model,
            },
            &mut budget,
        );
    }
    if let Some(r) = s.dt_over_collision {
        take(
            Decision {
                what: "contact",
                estimate: format!("dt / t_c = {r:.2e} at the driven speeds"),
                chosen: "sub-stepped while a contact is active or imminent (one sub-step per step otherwise)".into(),
                error: 0.0,
                applied: true,
            },
            &mut budget,
        );
    }

    let model = if auto_model { model } else { reference };
    let brownian = if auto_model { brownian } else { s.kt > 0.0 };
    let scheme = if auto_scheme { scheme } else { reference_scheme };
    let (reuse, updates) = if auto_model { (reuse, updates) } else { (scene.hydrodynamics.reuse_distance, 1.0) };
    let cutoff = if auto_model { cutoff } else { model.near_field().then_some(scene.hydrodynamics.lubrication_cutoff) };
    let n = scene.particles.len();
    // the blocks' factorisations scale as sum n_k^3; their coupling is a far-field pass per sub-step
    let coupling = if blocks.count > 1 { 300.0 * (n * n) as f64 } else { 0.0 };
    let cost = (flops(model, scheme, brownian, n) * blocks.cubes * updates + coupling)
        / flops(reference, reference_scheme, s.kt > 0.0, n);

    let mut sets = Vec::new();
    if auto_model {
        sets.push(format!("hydrodynamics.model=\"{model}\""));
        if let Some(c) = cutoff {
            sets.push(format!("hydrodynamics.lubrication_cutoff={c:e}"));
        }
        sets.push(format!("hydrodynamics.reuse_distance={reuse:e}"));
        // the plan owns the grouping as it owns the reuse distance: 0 where one block is kept
        sets.push(format!("hydrodynamics.block_gap={:e}", if blocks.count > 1 { blocks.gap } else { 0.0 }));
        if !brownian && s.kt > 0.0 {
            sets.push("fluid.temperature=0.0".into());
            if scene.double_layer.is_some() {
                // the ions keep the fluid's temperature
                sets.push(format!("double_layer.temperature={:e}", scene.fluid.temperature));
            }
        }
    }
    if auto_scheme {
        sets.push(format!("integrator.scheme=\"{scheme}\""));
    }
    Plan {
        tolerance: tol,
        reference,
        reference_scheme,
        model,
        scheme,
        brownian,
        blocks: blocks.count,
        block_gap: if blocks.count > 1 { blocks.gap } else { 0.0 },
        near_field_pairs: cutoff.map_or(0, |c| near.within(c)),
        lubrication_cutoff: cutoff,
        reuse_distance: reuse,
        cost,
        decisions,
        sets,
    }
}

/// Flops of one step, for the cost column (docs/planner.md: the dense kernels' counts, `n = 6N`; `O(N)` models
/// count `1000 N`).
fn flops(model: Model, scheme: Scheme, brownian: bool, particles: usize) -> f64 {
    let n = 6.0 * particles as f64;
    let cube = n * n * n;
    let base = match model {
        Model::None | Model::FreeDraining => return 1e3 * particles as f64,
        Model::Rpy | Model::Lubrication => match scheme {
            Scheme::Explicit | Scheme::Overdamped => cube / 3.0,
            _ => cube,
        },
        Model::RpyLubrication => 5.0 * cube / 3.0,
        Model::Stokesian | Model::Multiblob(_) => 2.73 * cube,
    };
    // the drift's extra updates (docs/methods.md: a midpoint, or random finite differences)
    let drift = match scheme.build().drift_method() {
        Some(m) if brownian && model.near_field() => 1.0 + m.copies as f64,
        _ => 1.0,
    };
    let eigen = if scheme == Scheme::Exponential { 6.0 * cube } else { 0.0 };
    base * drift + eigen
}

/// A grouping into hydrodynamic blocks (`Setting::blocks`).
struct Blocks {
    count: usize,
    gap: f64,
    largest: usize,
    /// `sum (n_k / N)^3`: the factorisations' cost against one dense block.
    cubes: f64,
    error: f64,
}

impl Blocks {
    fn one() -> Blocks {
        Blocks { count: 1, gap: 0.0, largest: 0, cubes: 1.0, error: 0.0 }
    }
}

/// Why a scene cannot be split into blocks (the scene's own refusals, `hydrodynamics.block_gap`), if it cannot.
fn blocks_refused(scene: &Scene, model: Model, scheme: Scheme, brownian: bool) -> Option<&'static str> {
    let near = model.near_field() || scene.walls.iter().any(|w| w.hydrodynamic);
    if !matches!(model, Model::Rpy | Model::RpyLubrication) {
        Some("blocks need a far-field mobility (rpy, rpy+lubrication)")
    } else if !scene.bodies.is_empty()
        || scene.particles.iter().any(|p| p.fixed)
        || scene.materials.values().any(|m| m.sticky)
    {
        Some("bodies, fixed spheres or sticky materials: one dense block")
    } else if scheme == Scheme::Exponential {
        Some("the exponential scheme's modes are not formed per block")
    } else if brownian && near && scheme == Scheme::DragImplicit {
        Some("a Brownian near field with drag-implicit: its midpoint drift does not see the other blocks")
    } else {
        None
    }
}

/// The near field's pairs and surfaces within reach during the run (`Setting::near_field`).
struct NearField {
    pairs: Vec<Pair>,
    /// `(particle, smallest relative gap over the run)` to each hydrodynamic wall and to the collector.
    walls: Vec<(usize, f64)>,
    collector: Vec<(usize, f64)>,
    tables: HashMap<u64, ErrorTable>,
    wall: ErrorTable,
    roughness: f64,
    particles: usize,
    closest: f64,
}

impl NearField {
    /// The largest summed error over the particles, and where, with cutoff `c`: pairs and walls beyond it keep
    /// the far field's error at their closest approach (none at `XI_MAX`, where the reference stops too).
    fn summed(&self, c: f64) -> (f64, usize) {
        let mut e = vec![0.0; self.particles];
        if c < XI_MAX {
            for p in &self.pairs {
                let v = self.tables[&p.lambda.to_bits()].at(p.xi_min.max(c).max(self.roughness));
                e[p.i] += v;
                e[p.j] += v;
            }
            for &(i, xi) in &self.walls {
                e[i] += self.wall.at(xi.max(c).max(self.roughness));
            }
        }
        e.iter().enumerate().fold((0.0, 0), |b, (i, &v)| if v > b.0 { (v, i) } else { b })
    }

    /// The error of having no near field at all, and where: the summed pair and wall errors, or the collector's
    /// (which has no cutoff: exact whenever the near field is on), whichever is larger.
    fn without(&self) -> (f64, usize) {
        let pairs = self.summed(self.roughness);
        let collector = self.collector.iter().map(|&(i, xi)| (self.wall.at(xi.max(self.roughness)), i));
        collector.fold(pairs, |b, c| if c.0 > b.0 { c } else { b })
    }

    /// The smallest cutoff whose summed error is within `budget` (bisection in `ln xi`; the error falls with the
    /// cutoff), at most `XI_MAX`, at least twice the roughness.
    fn cutoff(&self, budget: f64) -> f64 {
        let (mut lo, mut hi) = (self.roughness.ln(), XI_MAX.ln());
        if self.summed(self.roughness).0 <= budget {
            // no pair or wall needs it (the collector, which has no cutoff, may): the smallest cutoff a scene
            // accepts, above the roughness
            return 2.0 * self.roughness;
        }
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if self.summed(mid.exp()).0 > budget {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        hi.exp().min(XI_MAX)
    }

    /// The near field's share of the motion at the start: the largest summed error, over the particles, of
    /// dropping every pair's correction at its present gap.
    fn share(&self) -> f64 {
        let mut e = vec![0.0; self.particles];
        for p in self.pairs.iter().filter(|p| p.xi < XI_MAX) {
            let v = self.tables[&p.lambda.to_bits()].at(p.xi.max(self.roughness));
            e[p.i] += v;
            e[p.j] += v;
        }
        e.into_iter().fold(0.0, f64::max)
    }

    /// Pairs within the cutoff `c` at the start.
    fn within(&self, c: f64) -> usize {
        self.pairs.iter().filter(|p| p.xi < c).count()
    }
}

/// `(particle, smallest relative gap over the run)` to a surface.
type Gaps = Vec<(usize, f64)>;

/// A pair within reach of the near field during the run.
struct Pair {
    i: usize,
    j: usize,
    lambda: f64,
    /// Relative gap at the start and the smallest it can reach during the run.
    xi: f64,
    xi_min: f64,
}

/// What the decisions share: the system, its loads and speeds, the far-field pass, the pairs within reach.
struct Setting {
    system: System,
    kt: f64,
    dt: f64,
    run_time: f64,
    frame_time: f64,
    /// Velocity each particle is driven at relative to the fluid (loads over Stokes' drag, plus the initial
    /// velocity relative to the flow), its driven speed (`numbers`), the flow's speed and gradient there.
    own: Vec<Vector3<f64>>,
    speed: Vec<f64>,
    flow_speed: Vec<f64>,
    gradient: Vec<f64>,
    far: FarField,
    /// The loads on the particles (gravity less buoyancy and applied forces), N.
    loads: Vec<Vector3<f64>>,
    roughness: f64,
    dt_over_collision: Option<f64>,
}

impl Setting {
    fn new(scene: &Scene) -> Self {
        let system = scene.system();
        let mu = system.fluid.viscosity.max(f64::MIN_POSITIVE);
        let applied: Vec<Vector3<f64>> = scene.particles.iter().map(|p| Vector3::from(p.force)).collect();
        let f = loads(&system, &applied);
        let far = far_field(&system, &f);
        let x = &system.state.positions;
        let own = (0..system.len())
            .map(|i| {
                let launched = Vector3::from(scene.particles[i].velocity) - system.flow.velocity(&x[i]);
                f[i] / (6.0 * PI * mu * system.particles[i].radius) + launched
            })
            .collect();
        let driven = driven(scene, &system);
        let dt_over_collision = super::numbers::dt_over_collision(scene, &system, &driven);
        let speed = driven.into_iter().map(|s| s.0).collect();
        let flow_speed = x.iter().map(|x| system.flow.velocity(x).norm()).collect();
        let gradient = x
            .iter()
            .zip(&system.particles)
            .map(|(x, p)| {
                if system.flow.is_zero() {
                    0.0
                } else {
                    dhd_core::flow::central_gradient(&*system.flow, x, 1e-3 * p.radius).norm()
                }
            })
            .collect();
        let run_time = scene.integrator.dt * scene.integrator.steps as f64;
        let every = scene.output.every.clamp(1, scene.integrator.steps.max(1));
        Setting {
            kt: system.fluid.kt(),
            dt: scene.integrator.dt,
            run_time,
            frame_time: scene.integrator.dt * every as f64,
            own,
            speed,
            flow_speed,
            gradient,
            far,
            loads: f,
            roughness: scene.hydrodynamics.roughness,
            dt_over_collision,
            system,
        }
    }

    fn radius(&self, i: usize) -> f64 {
        self.system.particles[i].radius
    }

    /// The collective relaxation time of particle `i`, `tau (1 + c)` with `c` the coherent far-field sum: a
    /// cluster's mass adds while its drag is shared.
    fn collective_tau(&self, i: usize) -> f64 {
        let mu = self.system.fluid.viscosity.max(f64::MIN_POSITIVE);
        (1.0 + self.far.coherent) * 2.0 * self.system.particles[i].density * self.radius(i).powi(2) / (9.0 * mu)
    }

    /// Brownian rms displacement of particle `i` over the run, `sqrt(6 D T)`.
    fn diffusion(&self, i: usize) -> f64 {
        let mu = self.system.fluid.viscosity.max(f64::MIN_POSITIVE);
        (6.0 * self.kt / (6.0 * PI * mu * self.radius(i)) * self.run_time).sqrt()
    }

    /// How fast particle `i` moves at the start: the far field's velocity, or its driven speed if faster, and
    /// the flow's.
    fn moving(&self, i: usize) -> f64 {
        self.far.velocities[i].norm().max(self.speed[i]) + self.flow_speed[i]
    }

    /// How far particle `i` can move against a fixed surface during the run.
    fn reach(&self, i: usize) -> f64 {
        (self.speed[i] + self.flow_speed[i]) * self.run_time + self.diffusion(i)
    }

    /// Pairs that can come within `XI_MAX` of each other during the run: their relative velocity is at most
    /// the difference of their driven velocities, the far field's share of their sum (what the others add),
    /// and the flow's gradient across their distance; noise adds the relative diffusion.
    fn pairs(&self) -> Vec<Pair> {
        let (x, n) = (&self.system.state.positions, self.system.len());
        let coupled = self.far.error();
        let mut out = Vec::new();
        for i in 0..n {
            for j in i + 1..n {
                let (ai, aj) = (self.radius(i), self.radius(j));
                let r = (x[i] - x[j]).norm();
                let gap = r - ai - aj;
                let scale = 0.5 * (ai + aj);
                if gap > 2.0 * XI_MAX * scale + 10.0 * (self.reach(i) + self.reach(j)) {
                    continue;
                }
                let rel = (self.own[i] - self.own[j]).norm()
                    + coupled * (self.own[i].norm() + self.own[j].norm())
                    + self.gradient[i].max(self.gradient[j]) * r;
                let noise = (self.diffusion(i).powi(2) + self.diffusion(j).powi(2)).sqrt();
                let xi_min = ((gap - rel * self.run_time - noise) / scale).max(0.0);
                if xi_min < XI_MAX {
                    out.push(Pair { i, j, lambda: ai.max(aj) / ai.min(aj), xi: gap / scale, xi_min });
                }
            }
        }
        out
    }

    /// The smallest gap over the radius each particle can reach against each hydrodynamic wall and the
    /// collector during the run (walls: `(particle, gap)`; the collector's separately).
    fn surfaces(&self, scene: &Scene) -> (Gaps, Gaps) {
        let x = &self.system.state.positions;
        let mut walls = Vec::new();
        for w in scene.walls.iter().filter(|w| w.hydrodynamic) {
            for (i, xi) in x.iter().enumerate() {
                let a = self.radius(i);
                let h = (xi - Vector3::from(w.point)).dot(&Vector3::from(w.normal));
                walls.push((i, ((h - a - self.reach(i)) / a).max(0.0)));
            }
        }
        let mut collector = Vec::new();
        if let Some(FlowSpec::Happel { centre, radius, .. } | FlowSpec::Sphere { centre, radius, .. }) = &scene.flow {
            for (i, xi) in x.iter().enumerate() {
                let a = self.radius(i);
                let gap = (xi - Vector3::from(*centre)).norm() - radius - a;
                collector.push((i, ((gap - self.reach(i)) / a).max(0.0)));
            }
        }
        (walls, collector)
    }

    /// The near field's pairs and surfaces within reach during the run, with their error tables.
    fn near_field(&self, scene: &Scene) -> NearField {
        let pairs = self.pairs();
        let (walls, collector) = self.surfaces(scene);
        let cache = ScalarCache::default();
        let mut tables: HashMap<u64, ErrorTable> = HashMap::new();
        for p in &pairs {
            tables.entry(p.lambda.to_bits()).or_insert_with(|| ErrorTable::new(|xi| pair_error(&cache, p.lambda, xi)));
        }
        let closest =
            pairs.iter().map(|p| p.xi_min).chain(walls.iter().map(|w| w.1)).chain(collector.iter().map(|c| c.1));
        let closest = closest.fold(f64::INFINITY, f64::min);
        NearField {
            pairs,
            walls,
            collector,
            tables,
            wall: ErrorTable::new(wall_error),
            roughness: self.roughness,
            particles: self.system.len(),
            closest,
        }
    }

    /// The collector's reflection of a particle's own velocity, `9/8 a / h` at its closest approach (the
    /// leading term for a plane wall; a sphere's is smaller), which free-draining does not see.
    fn collector_far(&self, collector: &[(usize, f64)]) -> f64 {
        collector.iter().map(|&(_, xi)| 9.0 / (8.0 * (1.0 + xi))).fold(0.0, f64::max)
    }

    /// Largest `sqrt(6 D T) / (U T)` over the particles, and which size it is.
    fn noise(&self) -> (f64, String) {
        let mut worst = (0.0, String::new());
        let largest = super::estimates::largest_of(self.system.len());
        for i in 0..self.system.len() {
            let drift = self.speed[i] * self.run_time;
            let e = if drift > 0.0 { largest * self.diffusion(i) / drift } else { f64::INFINITY };
            if e > worst.0 || worst.1.is_empty() {
                worst = (e, format!("radius {:.3e} m", self.radius(i)));
            }
        }
        worst
    }

    /// The cheapest grouping into hydrodynamic blocks whose estimated error is within `budget`, and the estimate
    /// it rests on (docs/planner.md §3). Candidate gaps double from the smallest that keeps every near-field pair
    /// inside a group (`XI_MAX` with a near field) until one group is left. The blocks carry the other groups'
    /// far field as a flow, exact for `rpy` without inertia (`U = M Q` either way); what they leave out is, with
    /// `c` the coherent far-field sum between groups: `c` times the near field's share of the motion inside the
    /// groups and out of them (`2 s`, `s` the largest summed pair error at the start, at most 1), `c` times the
    /// lag of the force the groups exert on the fluid (one step, or the collective relaxation time if shorter,
    /// over the run; none overdamped), and for Brownian scenes the incoherent sum between groups (their noise is
    /// uncorrelated). An inertial scheme without noise takes no grouping whose coupling exceeds `COUPLING_MAX`.
    fn blocks(&self, model: Model, scheme: Scheme, brownian: bool, near: &NearField, budget: f64) -> (Blocks, String) {
        let (x, n) = (&self.system.state.positions, self.system.len());
        let radii = self.system.radii();
        let share = if model.near_field() { near.share().min(1.0) } else { 0.0 };
        let mu = self.system.fluid.viscosity.max(f64::MIN_POSITIVE);
        let tau = (0..n).map(|i| self.collective_tau(i)).fold(0.0, f64::max);
        let lag = match scheme {
            Scheme::Overdamped => 0.0,
            _ if brownian => tau / self.run_time,
            _ => self.dt.min(tau) / self.run_time,
        }
        .min(1.0);
        let mut cells = dhd_core::geometry::CellList::new();
        let mut best = Blocks::one();
        let mut tried = Vec::new();
        let mut gap = if model.near_field() { XI_MAX } else { 0.5 };
        for _ in 0..16 {
            let of = dhd_core::hydro::blocks::partition(x, &radii, gap, &mut cells);
            let count = of.iter().max().map_or(1, |m| m + 1);
            if count < 2 {
                break;
            }
            let between = super::estimates::far_field_between(&self.system, &self.loads, |i, j| of[i] != of[j]);
            // the coupling against each particle's velocity with every pair (a group moves faster than a sphere)
            let coupling = (0..n)
                .map(|i| {
                    let own = self.loads[i] / (6.0 * PI * mu * radii[i]);
                    let full = self.far.velocities[i].norm();
                    if full > 0.0 {
                        (between.velocities[i] - own).norm() / full
                    } else {
                        0.0
                    }
                })
                .fold(0.0, f64::max);
            let error = coupling * (2.0 * share + lag) + if brownian { between.incoherent } else { 0.0 };
            // an inertial scheme without noise carries the groups' drag a sub-step late: a feedback of gain
            // ~coupling, which must stay well below 1 (a cluster of 27 split sphere by sphere, coupling 0.87,
            // diverged)
            let lagging = scheme != Scheme::Overdamped && !brownian;
            let usable = !(lagging && coupling > COUPLING_MAX);
            let mut sizes = vec![0usize; count];
            of.iter().for_each(|&g| sizes[g] += 1);
            let cubes = sizes.iter().map(|&k| (k as f64 / n as f64).powi(3)).sum::<f64>();
            let largest = sizes.iter().copied().max().unwrap_or(0);
            if tried.last().map(|t: &(usize, String)| t.0) != Some(count) {
                let note = if usable { "" } else { " (coupling too strong to lag)" };
                let text = format!("gap {gap:.3}: {count} groups, coupling {coupling:.2e}, error {error:.2e}{note}");
                tried.push((count, text));
            }
            if usable && error <= budget && cubes < best.cubes {
                best = Blocks { count, gap, largest, cubes, error };
            }
            gap *= 2.0;
        }
        let why = if tried.is_empty() {
            "one group at every gap from the near field's reach".into()
        } else {
            format!(
                "the groups' coupling is carried as a flow; left out: coupling x (2 x near-field share {share:.2e} + lag {lag:.2e}){}; {}",
                if brownian { " + the groups' uncorrelated noise" } else { "" },
                tried.into_iter().map(|t| t.1).collect::<Vec<_>>().join("; ")
            )
        };
        (best, why)
    }

    /// The scheme: the reference's where it is overdamped (no simplification is cheaper); overdamped where
    /// inertia is invisible at the budget (Stokes number and the collective relaxation time over the frame
    /// interval both within it, and `dt` in its valid range, at least 10 `tau_min`); otherwise explicit where its
    /// first-order error `dt / 2 tau_min` is within the budget and no near field stiffens it (it is then far
    /// inside its stable range and the cheapest); otherwise drag-implicit, or exponential where the drag-implicit
    /// kinetic temperature's error `dt / 2 tau_min` exceeds the budget in a Brownian scene. The collective time
    /// is `tau (1 + c)`, `c` the coherent far-field sum: a cluster's mass adds while its drag is shared (a
    /// settling aggregate of 150 relaxes 14 times slower than one primary).
    fn scheme(&self, scene: &Scene, model: Model, brownian: bool, tol: f64) -> (Scheme, f64, String) {
        let dt = scene.integrator.dt;
        let tau = |i: usize| self.collective_tau(i);
        let n = self.system.len();
        let stokes = (0..n).map(|i| tau(i) * self.moving(i) / self.radius(i)).fold(0.0, f64::max);
        let tau_max = (0..n).map(tau).fold(0.0, f64::max);
        let tau_min = stokes::tau_min(&self.system);
        let lag = tau_max / self.frame_time.min(self.run_time).max(f64::MIN_POSITIVE);
        let overdamped = stokes.max(lag);
        let first_order = dt / (2.0 * tau_min);
        let why = format!(
            "Stokes {stokes:.2e}, collective tau / frame interval {lag:.2e}, dt / tau_min {:.2e} (first-order error {first_order:.2e})",
            dt / tau_min
        );
        if model == Model::None {
            return (Scheme::DragImplicit, 0.0, format!("{why}; dry grains: no drag to be implicit in"));
        }
        if scene.integrator.scheme == Scheme::Overdamped {
            return (Scheme::Overdamped, 0.0, format!("{why}; the reference is overdamped"));
        }
        if overdamped <= tol && dt >= 10.0 * tau_min {
            return (Scheme::Overdamped, overdamped, why);
        }
        if first_order <= tol && !model.near_field() {
            return (Scheme::Explicit, first_order, why);
        }
        if brownian && first_order > tol {
            return (Scheme::Exponential, 0.0, why);
        }
        (Scheme::DragImplicit, if brownian { first_order } else { 0.0 }, why)
    }

    /// The relative change of the velocities per radius moved (docs/planner.md): the far field's
    /// `sum_j 1.5 a_i a_j / r_ij^2`, the largest near-field pair's `1 / xi` within the cutoff, a hydrodynamic
    /// wall's `9 a^2 / 8 h^2` (or `1 / xi` within the cutoff), times the fraction `q` of the fastest particle's
    /// speed (which the reuse distance measures) at which the geometry changes: the pairs' largest relative
    /// speed at the start (the far-field pass's velocities, and the flow's gradient across the pair), or all of
    /// it with walls or a collector.
    fn sensitivity(&self, model: Model, cutoff: Option<f64>) -> f64 {
        let (x, n) = (&self.system.state.positions, self.system.len());
        let mut s = vec![0.0f64; n];
        let mut relative = 0.0f64;
        let far = model.far_field();
        let within = |xi: f64| cutoff.is_some_and(|c| xi < c);
        for i in 0..n {
            for j in i + 1..n {
                let (ai, aj) = (self.radius(i), self.radius(j));
                let r2 = (x[i] - x[j]).norm_squared();
                if far {
                    s[i] += 1.5 * ai * aj / r2;
                    s[j] += 1.5 * ai * aj / r2;
                }
                let xi = (r2.sqrt() - ai - aj) / (0.5 * (ai + aj));
                if within(xi) {
                    let k = 1.0 / xi.max(self.roughness);
                    s[i] = s[i].max(k * 2.0 * ai / (ai + aj));
                    s[j] = s[j].max(k * 2.0 * aj / (ai + aj));
                }
                // the geometry changes at the pair's relative velocity: the far field's at the start
                let v = &self.far.velocities;
                let rel = (v[i] - v[j]).norm() + self.gradient[i].max(self.gradient[j]) * r2.sqrt();
                relative = relative.max(rel);
            }
        }
        for w in &self.system.walls {
            for i in 0..n {
                let a = self.radius(i);
                let h = w.height(&x[i]);
                let xi = (h - a) / a;
                let k = if within(xi) { 1.0 / xi.max(self.roughness) } else { 9.0 * a * a / (8.0 * h * h) };
                s[i] += k;
            }
        }
        let fastest = (0..n).map(|i| self.moving(i)).fold(0.0, f64::max);
        let surfaces = self.system.collector.is_some() || !self.system.walls.is_empty();
        let q = if surfaces || fastest == 0.0 { 1.0 } else { (relative / fastest).min(1.0) };
        q * s.iter().fold(0.0f64, |a, &b| a.max(b))
    }

    /// The reuse distance (radii) of a non-Brownian dense model within `budget`, its error (a held `R` after the
    /// geometry has changed by `d` radii is off by `d` times [`Setting::sensitivity`]) and the fraction of steps
    /// that update, and the sensitivity. No reuse where every step would update anyway, or with noise.
    fn reuse(&self, model: Model, cutoff: Option<f64>, brownian: bool, budget: f64) -> (f64, f64, f64, f64) {
        if brownian || Hydrodynamics::dense_matrices(model, false, false) == 0 {
            return (0.0, 0.0, 1.0, 0.0);
        }
        let sensitivity = self.sensitivity(model, cutoff);
        let reuse = if sensitivity > 0.0 { (budget / sensitivity).min(REUSE_MAX) } else { REUSE_MAX };
        let n = self.system.len();
        let per_step = (0..n).map(|i| self.moving(i) / self.radius(i)).fold(0.0, f64::max) * self.dt;
        if reuse <= per_step {
            return (0.0, 0.0, 1.0, sensitivity);
        }
        (reuse, reuse * sensitivity, per_step / reuse, sensitivity)
    }
}

/// An error function of the gap, tabulated in `ln xi` and `ln error` (64 nodes from `XI_MIN` of the pair
/// tables to `XI_MAX`), interpolated linearly.
struct ErrorTable {
    ln_xi: Vec<f64>,
    ln_e: Vec<f64>,
}

impl ErrorTable {
    const NODES: usize = 64;
    const FLOOR: f64 = 1e-6;

    fn new(error: impl Fn(f64) -> f64) -> Self {
        let (lo, hi) = (Self::FLOOR.ln(), XI_MAX.ln());
        let ln_xi: Vec<f64> = (0..Self::NODES).map(|k| lo + (hi - lo) * k as f64 / (Self::NODES - 1) as f64).collect();
        let ln_e = ln_xi.iter().map(|&l| error(l.exp()).max(1e-300).ln()).collect();
        ErrorTable { ln_xi, ln_e }
    }

    fn at(&self, xi: f64) -> f64 {
        let l = xi.clamp(Self::FLOOR, XI_MAX).ln();
        let h = self.ln_xi[1] - self.ln_xi[0];
        let k = (((l - self.ln_xi[0]) / h) as usize).min(Self::NODES - 2);
        let t = (l - self.ln_xi[k]) / h;
        (self.ln_e[k] + t * (self.ln_e[k + 1] - self.ln_e[k])).exp()
    }
}
