//! Marking collider builders as granular, for [`GranularForces::track_marked`](crate::GranularForces::track_marked).

/// The mark that [`Granular::granular`] puts in the top 16 bits of a
/// collider's `user_data` (the low 112 bits stay yours).
pub const GRANULAR_TAG: u128 = 0x5A4D_u128 << 112;

/// The bits of `user_data` the mark occupies.
pub(crate) const GRANULAR_TAG_MASK: u128 = 0xFFFF_u128 << 112;

/// Marks a collider builder as touching the sand, for
/// [`GranularForces::track_marked`](crate::GranularForces::track_marked).
pub trait Granular {
    /// This collider interacts with the granular medium.
    fn granular(self) -> Self;
}

impl Granular for rapier3d::prelude::ColliderBuilder {
    fn granular(mut self) -> Self {
        self.user_data = (self.user_data & !GRANULAR_TAG_MASK) | GRANULAR_TAG;
        self
    }
}
