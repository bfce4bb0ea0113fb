//! Where the time of a step goes: a clock read between the named stages of
//! [`super::Simulation::step`] (predict → neighbours → beams → contacts →
//! gather → correct → breaks → ledger), as LAMMPS stamps a timer after each
//! stage of its run loop. A clock read costs ~25 ns, about 1e-4 of a step
//! of the default disc; nothing measured here enters a result.

use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Seconds spent in each stage of the step, over `steps` steps. The stages
/// of the force pass (beams, contacts, gather, correct, and the breaking
/// test inside a domain) run in every thread at once: theirs are summed
/// over the threads (thread-seconds; with one thread, wall time). The
/// other stages run on one thread, or are the predictor's parallel region
/// timed as a whole (wall time).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)] // a stage added later must not make old summaries unreadable
pub struct StageSeconds {
    /// The Gear predictor and the world vertices at the predicted state (s).
    pub predict: f64,
    /// The neighbour list's skin test and its rebuilds (s).
    pub neighbors: f64,
    /// Beam forces and moments (s).
    pub beams: f64,
    /// Polygon–polygon contacts (overlap, forces), and the plate's (s).
    pub contacts: f64,
    /// Summing each polygon's forces from its beams' and pairs' slots (s).
    pub gather: f64,
    /// The Gear corrector (s).
    pub correct: f64,
    /// The breaking test and the removal of broken beams (s).
    pub breaks: f64,
    /// The energy ledger, the plate force record and the domain balance (s).
    pub ledger: f64,
    /// The steps these were measured over: all the run's, or, for a run
    /// resumed from a checkpoint, those of the process that finished it.
    pub steps: u64,
}

impl StageSeconds {
    /// The stages by name, in the step's order.
    pub fn named(&self) -> [(&'static str, f64); 8] {
        [
            ("predict", self.predict),
            ("neighbors", self.neighbors),
            ("beams", self.beams),
            ("contacts", self.contacts),
            ("gather", self.gather),
            ("correct", self.correct),
            ("breaks", self.breaks),
            ("ledger", self.ledger),
        ]
    }

    /// The sum over the stages (s).
    pub fn total(&self) -> f64 {
        self.named().iter().map(|s| s.1).sum()
    }

    /// Add the times (not the steps) of `other`.
    pub fn add_times(&mut self, other: &StageSeconds) {
        self.predict += other.predict;
        self.neighbors += other.neighbors;
        self.beams += other.beams;
        self.contacts += other.contacts;
        self.gather += other.gather;
        self.correct += other.correct;
        self.breaks += other.breaks;
        self.ledger += other.ledger;
    }
}

/// A stopwatch read at each stage's end.
pub(super) struct Clock(Instant);

impl Clock {
    pub fn start() -> Clock {
        Clock(Instant::now())
    }

    /// Add the time since the last lap to `stage` (s) and start the next.
    #[inline]
    pub fn lap(&mut self, stage: &mut f64) {
        let now = Instant::now();
        *stage += (now - self.0).as_secs_f64();
        self.0 = now;
    }
}
