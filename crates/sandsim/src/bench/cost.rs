//! The bench's cost sections: what each effect costs per evaluation, and
//! what bodies away from the sand cost a rapier world.

use std::hint::black_box;
use std::time::{Duration, Instant};

use anyhow::Result;
use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::*;
use sandsim_law::{evaluate, BodyState, Effect, Effects, FacetMesh, Medium, MediumParams, TriMesh};
use sandsim_rapier::GranularForces;

use super::measure::seconds_per_call;
use super::schema::{BodiesAway, EffectCost, EffectsJson};

/// A UV sphere of about `target` facets, radius 5 cm.
pub(super) fn sphere(target: usize) -> Result<FacetMesh> {
    let r = 0.05;
    let e = r * (4.0 * std::f64::consts::PI.powi(2) / target as f64).sqrt();
    Ok(FacetMesh::new(TriMesh::sphere(r, e)?)?)
}

pub(super) fn effects_section(quick: bool) -> Result<EffectsJson> {
    let budget = Duration::from_millis(if quick { 20 } else { 500 });
    let body = sphere(10_000)?;
    let state = BodyState {
        world_from_body: Isometry3::new(Vector3::zeros(), Vector3::new(0.3, 0.2, 0.0)),
        linear_velocity: Vector3::new(0.05, 0.0, -0.1),
        angular_velocity: Vector3::new(0.0, 2.0, 1.0),
    };
    let variants = [
        ("quasi-static", Effects::quasi_static()),
        (
            "+ inertial drag",
            Effects::quasi_static().with(Effect::InertialDrag),
        ),
        (
            "+ drag + tangential friction",
            Effects::quasi_static()
                .with(Effect::InertialDrag)
                .with(Effect::TangentialFriction),
        ),
    ];
    let mut out = Vec::new();
    let mut base = None;
    for (label, effects) in variants {
        let medium = MediumParams {
            drag: 2.0,
            wall_friction: 0.3,
            effects,
            ..MediumParams::default()
        }
        .validate()?;
        let seconds = seconds_per_call(budget, || {
            black_box(evaluate(&medium, &body, black_box(&state)));
        });
        let base = *base.get_or_insert(seconds);
        out.push(EffectCost {
            effects: label,
            seconds_per_evaluation: seconds,
            relative: seconds / base,
        });
    }
    Ok(EffectsJson {
        facets: body.len(),
        per_evaluation: out,
        bodies_away: away_section(quick)?,
    })
}

/// Seconds per step of a rapier world: one sphere settling into the sand,
/// plus `extra` spheres falling from 10 m (still 5 m up after 1 s), tracked
/// by the plugin or not.
pub(super) fn world_step_seconds(extra: usize, tracked: bool, steps: usize) -> Result<f64> {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    world.integration_parameters.dt = 1e-3;
    let mut sand = GranularForces::new(Medium::default());
    let (_, c) = world.insert(
        RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, 0.02)),
        ColliderBuilder::ball(0.0254).mass(0.2),
    );
    sand.track(&world.colliders, c, None)?;
    for i in 0..extra {
        let (x, y) = ((i % 10) as f32 * 0.2, (i / 10) as f32 * 0.2);
        let (_, c) = world.insert(
            RigidBodyBuilder::dynamic().translation(Vector::new(x, y, 10.0)),
            ColliderBuilder::ball(0.0254).mass(0.2),
        );
        if tracked {
            sand.track(&world.colliders, c, None)?;
        }
    }
    let start = Instant::now();
    for _ in 0..steps {
        sand.apply(
            &mut world.bodies,
            &world.colliders,
            &world.integration_parameters,
            world.gravity,
        );
        world.step();
    }
    Ok(start.elapsed().as_secs_f64() / steps as f64)
}

pub(super) fn away_section(quick: bool) -> Result<BodiesAway> {
    let (extra, steps) = if quick { (20, 50) } else { (100, 1000) };
    // Interleaved rounds, medians: the machine's noise hits all three alike.
    let mut t = [Vec::new(), Vec::new(), Vec::new()];
    for _ in 0..if quick { 1 } else { 5 } {
        t[0].push(world_step_seconds(0, true, steps)?);
        t[1].push(world_step_seconds(extra, false, steps)?);
        t[2].push(world_step_seconds(extra, true, steps)?);
    }
    let [alone, untracked, tracked] = t.map(|mut v| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    });
    Ok(BodiesAway {
        bodies: extra,
        one_body_in_sand_seconds_per_step: alone,
        plus_bodies_untracked_seconds_per_step: untracked,
        plus_bodies_tracked_seconds_per_step: tracked,
        plugin_seconds_per_body_away_per_step: (tracked - untracked) / extra as f64,
        rapier_seconds_per_body_per_step: (untracked - alone) / extra as f64,
    })
}
