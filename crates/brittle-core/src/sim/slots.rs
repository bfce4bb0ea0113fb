//! The result slots of the force pass: what each beam and each candidate
//! pair contributes at the predicted state, one slot each, written by the
//! force pass ([`super::forces`]) and summed per polygon in a fixed order;
//! each domain ([`super::domain`]) owns the slots of its beams and pairs.

use crate::geometry::NO_HINT;
use glam::DVec2;

/// What one beam contributes, at the predicted state.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct BeamSlot {
    /// Force on polygon i (dyne); j receives its opposite.
    pub(super) force_i: DVec2,
    /// End moments [M_i, M_j] (dyne cm): torque −M_i on i, −M_j on j.
    pub(super) moments: [f64; 2],
}

/// What one candidate pair contributes; only read when the pair is in
/// contact (listed in its domain's `touching`).
#[derive(Clone, Copy, Debug)]
pub(super) struct PairSlot {
    /// Force on polygon j (dyne); i receives its opposite.
    pub(super) force_on_j: DVec2,
    /// Torques on i and j (dyne cm).
    pub(super) torques: [f64; 2],
    /// An edge of j's polygon that last separated the pair (see
    /// [`crate::geometry::overlap_with`]); it only saves time, never changes a
    /// result, so it may survive a neighbour-list rebuild that reorders pairs.
    pub(super) hint: u8,
}

impl Default for PairSlot {
    /// No contact, no hint yet.
    fn default() -> Self {
        PairSlot {
            force_on_j: DVec2::ZERO,
            torques: [0.0; 2],
            hint: NO_HINT,
        }
    }
}
