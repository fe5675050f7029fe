//! The plugin's counters: what [`GranularForces::apply`](crate::GranularForces::apply) did.

use sandsim_law::EvalStats;

/// Cumulative counters of what [`GranularForces::apply`](crate::GranularForces::apply) did, since the
/// plugin was created or [`GranularForces::reset_stats`](crate::GranularForces::reset_stats) was called.
///
/// They show what a world costs: with the `quasi_static` effect alone,
/// `drag_evaluations`, `drag_facets` and `tangential_facets` stay zero.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PluginStats {
    /// Calls of [`GranularForces::apply`](crate::GranularForces::apply).
    pub steps: u64,
    /// Bodies for which the law was evaluated (summed over steps).
    pub bodies_evaluated: u64,
    /// Bodies whose pose, twist and step were bit-identical to the last
    /// step's (at rest in the sand): the last wrench was applied again without
    /// evaluating the law, which would give the same result (summed over steps).
    pub bodies_reused: u64,
    /// Bodies skipped because every tracked collider's bounding sphere lay
    /// wholly above the surface, even after this step's motion (summed over steps).
    pub bodies_culled: u64,
    /// Multibodies whose joint-space mobility was computed for their coupled
    /// links ([`GranularForces::couple_multibody`](crate::GranularForces::couple_multibody)),
    /// summed over steps: none while every coupled link of a multibody is
    /// surely above the sand.
    pub joint_spaces: u64,
    /// Evaluations of the law (one per collider and evaluation).
    pub law_evaluations: u64,
    /// Of those, a coupled foot's law asked again at its end-of-step twist
    /// ([`GranularForces::set_leading_rounds`](crate::GranularForces::set_leading_rounds)),
    /// one per collider of the foot and round.
    pub leading_evaluations: u64,
    /// Evaluations of the inertial drag term: per collider and step in the
    /// sand, one for the end-velocity estimate and at least three for the
    /// impulse over the step (more where a face enters the sand); none while
    /// the quasi-static term alone holds the body.
    pub drag_evaluations: u64,
    /// Facets that contributed to the quasi-static term.
    pub quasi_static_facets: u64,
    /// Facets that contributed to the inertial drag.
    pub drag_facets: u64,
    /// Facets that contributed to a tangential term (tangential law or friction).
    pub tangential_facets: u64,
    /// Facets clipped at the surface or at the leading line.
    pub clipped_facets: u64,
    /// Facets the normal law summed a whole group at a time in closed form
    /// (see [`EvalStats::grouped_facets`]).
    pub grouped_facets: u64,
}

impl PluginStats {
    /// Adds the evaluation counters of `other` (not the body counts).
    pub(crate) fn merge(&mut self, other: &PluginStats) {
        self.law_evaluations += other.law_evaluations;
        self.leading_evaluations += other.leading_evaluations;
        self.drag_evaluations += other.drag_evaluations;
        self.quasi_static_facets += other.quasi_static_facets;
        self.drag_facets += other.drag_facets;
        self.tangential_facets += other.tangential_facets;
        self.clipped_facets += other.clipped_facets;
        self.grouped_facets += other.grouped_facets;
    }

    /// Counts one evaluation of the law and what it did.
    pub(crate) fn add(&mut self, stats: &EvalStats) {
        self.law_evaluations += 1;
        self.quasi_static_facets += stats.quasi_static_facets as u64;
        self.drag_facets += stats.drag_facets as u64;
        self.tangential_facets += stats.tangential_facets as u64;
        self.clipped_facets += stats.clipped_facets as u64;
        self.grouped_facets += stats.grouped_facets as u64;
    }
}
