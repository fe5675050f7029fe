//! Cost of the rapier plugin ([`GranularForces::apply`]) and of a full step
//! (`apply` + `PhysicsWorld::step`).
//!
//! `cargo bench -p sandsim-rapier --bench plugin`
//!
//! The body is the paper's sphere (R = 1.27 cm, 0.07 kg) tracked at facet
//! edge R/50, its lowest point 1 cm below the surface z = 0, in a z-up world
//! stepped at 1 ms.
//!
//! * `culling`: the sphere alone in the sand, moving down at 0.1 m/s, against
//!   the same sphere plus 99 identical tracked spheres on a grid 1 m above the
//!   surface (their bounding boxes wholly above it, so the plugin culls them).
//!   Both `apply` alone and the full step are timed. `apply` only sets forces,
//!   so it is timed on a fixed world state; for the full step the poses and
//!   velocities are reset before each iteration, outside the timed region.
//! * `effects`: `apply` for the one sphere moving obliquely at (0.05, 0, -0.1)
//!   m/s with the quasi-static term alone, plus inertial drag (C = 2), plus
//!   tangential friction as well (default wall friction).
//!
//! Criterion does not compute ratios, so after its groups a short interleaved
//! loop (std::time::Instant, median over rounds of the per-round ratio) prints
//! "culling: apply 100 bodies / 1 body = X.XX; full step = Y.YY" and the
//! effect ratios against the quasi-static term alone. The target is
//! 100 bodies of which one touches the sand costing under 1.2x one body alone.
use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::Criterion;
use rapier3d::prelude::*;
use sandsim_law::{Effect, Effects, Medium, MediumParams};
use sandsim_rapier::GranularForces;

/// Radius of the paper's sphere, m.
const RADIUS: f32 = 0.0127;
/// Its mass, kg.
const MASS: f32 = 0.07;
/// Depth of its lowest point below the surface, m.
const DEPTH: f32 = 0.01;
/// Time step, s.
const DT: f32 = 1e-3;
/// Gravity, m/s^2.
const G: f32 = 9.81;
/// Spheres above the sand in the culling case.
const ABOVE: usize = 99;
/// Facet edges, m: R/50 (the default resolution) and R/5 (a small foot).
const FINE: f64 = RADIUS as f64 / 50.0;
const COARSE: f64 = RADIUS as f64 / 5.0;

/// A world, the plugin tracking all its spheres, and their initial states.
struct Scene {
    world: PhysicsWorld,
    sand: GranularForces,
    initial: Vec<(RigidBodyHandle, Pose, Vector)>,
}

impl Scene {
    /// The sphere in the sand at `velocity`, plus `above` spheres with the same
    /// velocity on a 10 x 10 grid (0.1 m apart) 1 m above the surface.
    fn new(medium: Medium, velocity: Vector, above: usize, edge: f64) -> Scene {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -G);
        world.integration_parameters.dt = DT;
        let mut centres = vec![Vector::new(0.0, 0.0, RADIUS - DEPTH)];
        centres.extend((1..=above).map(|i| {
            let (x, y) = ((i % 10) as f32, (i / 10) as f32);
            Vector::new(0.1 * x, 0.1 * y, 1.0)
        }));
        let mut sand = GranularForces::new(medium);
        let mut initial = Vec::new();
        for centre in centres {
            let (body, collider) = world.insert(
                RigidBodyBuilder::dynamic()
                    .translation(centre)
                    .linvel(velocity),
                ColliderBuilder::ball(RADIUS).mass(MASS),
            );
            sand.track(&world.colliders, collider, Some(edge))
                .expect("track");
            let b = &world.bodies[body];
            initial.push((body, *b.position(), b.linvel()));
        }
        let mut scene = Scene {
            world,
            sand,
            initial,
        };
        // Only the sphere in the sand is evaluated; the others are culled.
        scene.apply();
        let stats = scene.sand.stats();
        assert_eq!(
            (stats.bodies_evaluated, stats.bodies_culled),
            (1, above as u64)
        );
        let wrench = scene.sand.body_wrench(scene.initial[0].0).expect("wrench");
        assert!(
            wrench.force.norm() > 0.0,
            "the sphere in the sand is resisted"
        );
        scene.sand.reset_stats();
        scene
    }

    /// The plugin's granular forces for the next step.
    fn apply(&mut self) {
        let world = &mut self.world;
        // A full evaluation every time: the state is fixed, which the plugin
        // would otherwise recognise and answer from the last step.
        self.sand.invalidate();
        self.sand.apply(
            &mut world.bodies,
            &world.colliders,
            &world.integration_parameters,
            world.gravity,
        );
    }

    /// A full step: granular forces, then rapier.
    fn step(&mut self) {
        self.apply();
        self.world.step();
    }

    /// Every body back to its initial pose and velocity.
    fn reset(&mut self) {
        for (handle, pose, velocity) in &self.initial {
            let body = &mut self.world.bodies[*handle];
            body.set_position(*pose, true);
            body.set_linvel(*velocity, true);
            body.set_angvel(Vector::ZERO, true);
        }
    }

    /// Time of `iters` full steps, each from the initial state (the reset is
    /// not timed).
    fn time_steps(&mut self, iters: u64) -> Duration {
        let mut total = Duration::ZERO;
        for _ in 0..iters {
            self.reset();
            let start = Instant::now();
            self.step();
            total += start.elapsed();
        }
        total
    }

    /// Time of `iters` calls of `apply` on the initial state (`apply` only
    /// sets forces, so the state stays fixed).
    fn time_applies(&mut self, iters: u64) -> Duration {
        self.reset();
        let start = Instant::now();
        for _ in 0..iters {
            self.apply();
            black_box(&self.world.bodies);
        }
        start.elapsed()
    }
}

/// Straight down at 0.1 m/s.
fn descending() -> Vector {
    Vector::new(0.0, 0.0, -0.1)
}

/// Obliquely, so that tangential friction has work to do.
fn oblique() -> Vector {
    Vector::new(0.05, 0.0, -0.1)
}

/// The three media of the `effects` group, each adding one effect.
fn media() -> [(&'static str, Medium); 3] {
    let drag = Effects::quasi_static().with(Effect::InertialDrag);
    let medium = |effects| {
        MediumParams {
            drag: 2.0,
            effects,
            ..MediumParams::default()
        }
        .validate()
        .expect("medium")
    };
    [
        ("quasi_static", Medium::default()),
        ("plus_inertial_drag", medium(drag)),
        (
            "plus_tangential_friction",
            medium(drag.with(Effect::TangentialFriction)),
        ),
    ]
}

/// Every world of the bench, built once (a tracked sphere at R/50 holds about
/// 30 MB of facet data, so the 100-body world is not built twice).
struct Scenes {
    /// The sphere alone in the sand, descending.
    one: Scene,
    /// The same plus 99 spheres above the surface.
    hundred: Scene,
    /// Both at edge R/5 (about 1k facets, a small robot foot).
    one_small: Scene,
    hundred_small: Scene,
    /// The sphere alone, oblique, in each medium of [`media`].
    effects: Vec<(&'static str, Scene)>,
}

impl Scenes {
    fn new() -> Scenes {
        Scenes {
            one: Scene::new(Medium::default(), descending(), 0, FINE),
            hundred: Scene::new(Medium::default(), descending(), ABOVE, FINE),
            one_small: Scene::new(Medium::default(), descending(), 0, COARSE),
            hundred_small: Scene::new(Medium::default(), descending(), ABOVE, COARSE),
            effects: media()
                .into_iter()
                .map(|(name, medium)| (name, Scene::new(medium, oblique(), 0, FINE)))
                .collect(),
        }
    }
}

fn culling(c: &mut Criterion, scenes: &mut Scenes) {
    let Scenes {
        one,
        hundred,
        one_small,
        hundred_small,
        ..
    } = scenes;
    let mut group = c.benchmark_group("culling");
    group.bench_function("apply/1_body", |b| {
        b.iter_custom(|iters| one.time_applies(iters))
    });
    group.bench_function("apply/100_bodies", |b| {
        b.iter_custom(|iters| hundred.time_applies(iters))
    });
    group.bench_function("full_step/1_body", |b| {
        b.iter_custom(|iters| one.time_steps(iters))
    });
    group.bench_function("full_step/100_bodies", |b| {
        b.iter_custom(|iters| hundred.time_steps(iters))
    });
    group.bench_function("apply/1_small_body", |b| {
        b.iter_custom(|iters| one_small.time_applies(iters))
    });
    group.bench_function("apply/100_small_bodies", |b| {
        b.iter_custom(|iters| hundred_small.time_applies(iters))
    });
    group.finish();
}

fn effects(c: &mut Criterion, scenes: &mut Scenes) {
    let mut group = c.benchmark_group("effects");
    for (name, scene) in &mut scenes.effects {
        group.bench_function(format!("apply/{name}"), |b| {
            b.iter_custom(|iters| scene.time_applies(iters))
        });
    }
    group.finish();
}

/// A timed case of the ratio loop.
type Case<'a> = Box<dyn FnMut(u64) -> Duration + 'a>;

/// Median over `rounds` of each case's time per iteration divided by case 0's
/// in the same round (cases interleaved, so that a load that changes over the
/// run affects numerator and denominator alike), and the median time per
/// iteration of case 0, s.
fn ratios(cases: &mut [Case], rounds: usize, batch: Duration) -> (Vec<f64>, f64) {
    // Iterations per case for one batch, from a short calibration.
    let iters: Vec<u64> = cases
        .iter_mut()
        .map(|case| {
            let once = case(1).max(Duration::from_nanos(100)); // also warms up
            (batch.as_secs_f64() / once.as_secs_f64()).clamp(1.0, 1e6) as u64
        })
        .collect();
    let mut per_round: Vec<Vec<f64>> = vec![Vec::new(); cases.len()];
    let mut base = Vec::new();
    for _ in 0..rounds {
        let times: Vec<f64> = cases
            .iter_mut()
            .zip(&iters)
            .map(|(case, &n)| case(n).as_secs_f64() / n as f64)
            .collect();
        base.push(times[0]);
        for (r, t) in per_round.iter_mut().zip(&times) {
            r.push(t / times[0]);
        }
    }
    (per_round.into_iter().map(median).collect(), median(base))
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

/// The ratio lines (short, untimed run when the bench is run as a test).
fn report(scenes: &mut Scenes) {
    let bench = std::env::args().any(|a| a == "--bench");
    let (rounds, batch) = if bench {
        (15, Duration::from_millis(20))
    } else {
        (1, Duration::ZERO)
    };

    let Scenes {
        one,
        hundred,
        one_small,
        hundred_small,
        effects,
    } = scenes;
    let small_facets = one_small
        .sand
        .facets(
            one_small
                .world
                .colliders
                .iter()
                .next()
                .expect("a collider")
                .0,
        )
        .map_or(0, |f| f.len());
    let (small, t_small) = ratios(
        &mut [
            Box::new(|n| one_small.time_applies(n)),
            Box::new(|n| hundred_small.time_applies(n)),
        ],
        rounds,
        batch,
    );
    let (small_step, t_small_step) = ratios(
        &mut [
            Box::new(|n| one_small.time_steps(n)),
            Box::new(|n| hundred_small.time_steps(n)),
        ],
        rounds,
        batch,
    );
    let (apply, t_apply) = ratios(
        &mut [
            Box::new(|n| one.time_applies(n)),
            Box::new(|n| hundred.time_applies(n)),
        ],
        rounds,
        batch,
    );
    let (step, t_step) = ratios(
        &mut [
            Box::new(|n| one.time_steps(n)),
            Box::new(|n| hundred.time_steps(n)),
        ],
        rounds,
        batch,
    );

    let counters: Vec<_> = effects
        .iter_mut()
        .map(|(_, s)| {
            s.reset();
            s.sand.reset_stats();
            s.apply();
            s.sand.stats()
        })
        .collect();
    let mut cases: Vec<Case> = effects
        .iter_mut()
        .map(|(_, s)| Box::new(move |n| s.time_applies(n)) as Case)
        .collect();
    let (effect, t_quasi) = ratios(&mut cases, rounds, batch);
    drop(cases);

    let note = if bench { "" } else { " (test mode: not timed)" };
    println!();
    println!("ratios{note}: median over {rounds} interleaved rounds of the per-round ratio");
    println!(
        "culling: apply 100 bodies / 1 body = {:.2}; full step = {:.2} \
         (1 body: apply {:.1} us, full step {:.1} us; target < 1.2)",
        apply[1],
        step[1],
        t_apply * 1e6,
        t_step * 1e6,
    );
    println!(
        "culling, {small_facets}-facet spheres: apply 100 bodies / 1 body = {:.2}; full step = {:.2} \
         (1 body: apply {:.1} us, full step {:.1} us)",
        small[1],
        small_step[1],
        t_small * 1e6,
        t_small_step * 1e6,
    );
    println!(
        "effects (apply, 1 body, oblique): +inertial_drag / quasi_static = {:.2}; \
         +tangential_friction / quasi_static = {:.2} (quasi_static: {:.1} us)",
        effect[1],
        effect[2],
        t_quasi * 1e6,
    );
    for ((name, _), s) in effects.iter().zip(&counters) {
        println!(
            "  {name}: {} law evaluations, {} drag evaluations; facets: {} quasi-static, \
             {} drag, {} tangential, {} clipped",
            s.law_evaluations,
            s.drag_evaluations,
            s.quasi_static_facets,
            s.drag_facets,
            s.tangential_facets,
            s.clipped_facets,
        );
    }
}

fn main() {
    let mut scenes = Scenes::new();
    let mut c = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args();
    culling(&mut c, &mut scenes);
    effects(&mut c, &mut scenes);
    c.final_summary();
    report(&mut scenes);
}
