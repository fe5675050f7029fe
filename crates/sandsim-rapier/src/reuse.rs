//! The reuse key: the bits of everything a body's evaluation depends on. A
//! body whose key is bit-identical to the last step's (at rest in the sand,
//! the hold leaves rapier's state unchanged) gets the last wrench again
//! without evaluating the law, which would give the same result.

use rapier3d::prelude::{ColliderHandle, ColliderSet, RigidBody, RigidBodyType};

use crate::predict::Before;

/// The bits of a body's state, its mass properties, the step and its
/// colliders' offsets, compared bit for bit (`-0.0 != 0.0`, NaN equals
/// itself): equal keys mean a bit-identical evaluation.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct ReuseKey {
    /// Whether the key holds a state (one that was evaluated); an invalid key
    /// keeps its buffer but equals no filled key.
    valid: bool,
    /// Position and rotation (x, y, z, w) of the body.
    pose: [u32; 7],
    /// Velocity of the centre of mass and angular velocity.
    twist: [u32; 6],
    /// Mass, world centre of mass, the upper triangle of the world inverse inertia.
    mass_properties: [u32; 10],
    body_type: Option<RigidBodyType>,
    gravity_scale: u32,
    /// dt, how far ahead the pose is predicted, and the scaled gravity.
    step: [u64; 5],
    /// The twist and granular wrench of the last step, for a body that
    /// follows its constraints.
    before: Option<[u64; 12]>,
    /// Each tracked collider's pose in the body frame (`None` without offset
    /// or when the collider is gone).
    offsets: Vec<Option<[u32; 7]>>,
}

impl ReuseKey {
    /// Fills the key for `body` with its tracked colliders `colliders_of_body`
    /// (handles into `colliders`), reusing the key's buffer. `step` is
    /// `[dt, ahead, g.x, g.y, g.z]`: the time step and how far ahead the pose
    /// is predicted (s), and the body's scaled gravity (m/s^2); `before` the
    /// last step's record of a body that follows its constraints.
    pub fn fill(
        &mut self,
        body: &RigidBody,
        colliders: &ColliderSet,
        colliders_of_body: impl Iterator<Item = ColliderHandle>,
        step: [f64; 5],
        before: Option<&Before>,
    ) {
        self.valid = true;
        let bits = |x: f32| x.to_bits();
        let pose = body.position();
        let (t, r) = (pose.translation, pose.rotation);
        self.pose = [t.x, t.y, t.z, r.x, r.y, r.z, r.w].map(bits);
        let (v, w) = (body.linvel(), body.angvel());
        self.twist = [v.x, v.y, v.z, w.x, w.y, w.z].map(bits);
        // The hold and the clamp depend on the mass properties.
        let mp = body.mass_properties();
        let (c, i) = (mp.world_com, mp.effective_world_inv_inertia);
        self.mass_properties = [
            body.mass(),
            c.x,
            c.y,
            c.z,
            i.m11,
            i.m12,
            i.m13,
            i.m22,
            i.m23,
            i.m33,
        ]
        .map(bits);
        self.body_type = Some(body.body_type());
        self.gravity_scale = bits(body.gravity_scale());
        self.step = step.map(f64::to_bits);
        self.before = before.map(|b| {
            let mut out = [0; 12];
            for (k, x) in [b.linvel, b.angvel, b.force, b.torque]
                .iter()
                .flat_map(|x| x.iter())
                .enumerate()
            {
                out[k] = x.to_bits();
            }
            out
        });
        self.offsets.clear();
        self.offsets.extend(colliders_of_body.map(|handle| {
            colliders
                .get(handle)
                .and_then(|c| c.position_wrt_parent())
                .map(|p| {
                    let (t, r) = (p.translation, p.rotation);
                    [t.x, t.y, t.z, r.x, r.y, r.z, r.w].map(bits)
                })
        }));
    }

    /// Makes the key match no state (the next evaluation is done in full).
    pub fn invalidate(&mut self) {
        self.valid = false;
    }
}
