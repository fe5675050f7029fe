//! What can go wrong when a collider is tracked.

use rapier3d::prelude::ColliderHandle;

use crate::shapes::ShapeError;

/// What can go wrong when a collider is tracked.
#[derive(Debug, thiserror::Error)]
pub enum PluginError {
    /// The handle is not in the collider set.
    #[error("collider {0:?} is not in the collider set")]
    UnknownCollider(ColliderHandle),
    /// The collider is not attached to a rigid body.
    #[error("collider {0:?} has no parent rigid body")]
    NoParent(ColliderHandle),
    /// The facet edge length is not a positive finite number.
    #[error("collider {collider:?}: facet edge length must be > 0 and finite, got {value}")]
    BadResolution {
        /// The collider.
        collider: ColliderHandle,
        /// The offending edge length, m.
        value: f64,
    },
    /// Its shape cannot be turned into facets.
    #[error("collider {collider:?}: {source}")]
    Shape {
        /// The collider.
        collider: ColliderHandle,
        /// Why.
        source: ShapeError,
    },
}
