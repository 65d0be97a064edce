//! The hybrid step simulation of Onyshko & Winter (1980): "the computer program … with the
//! required logic for progressing through the different phases of the walking cycle".
//!
//! ```text
//! RHS ─ Phase 1 ─ LTO ─ Phase 2 ─ RFF ─ Phase 3 ─ RHO ─ Phase 4 ─ LHS (Completed)
//!        (any phase: FALL → Fell; non-finite state, step-size underflow, singular matrix → Diverged)
//! ```
//!
//! * [`options`]: integrator, tolerances, fall limits, impact model, recording.
//! * [`system`]: one phase as an ODE `y = [θ, θ̇]`, `y' = [θ̇, θ̈]`.
//! * [`events`]: the event functions LTO, RFF, RHO, LHS, FALL and contact diagnostics.
//! * [`transitions`]: the reset maps between phases.
//! * [`simulator`]: the loop.
//! * [`trajectory`]: samples, derived quantities, CSV and the summary.
//! * [`consistency`]: making measured initial conditions consistent with double support.
//! * [`walk`](mod@walk): several steps in a row (heel-strike impact, left/right swap).

pub mod consistency;
pub mod events;
#[doc(hidden)]
pub mod fixtures;
pub mod options;
pub mod simulator;
pub mod system;
pub mod trajectory;
pub mod transitions;
pub mod walk;

#[cfg(test)]
mod tests;

pub use consistency::{make_consistent, ConsistencyReport};
pub use events::EventKind;
pub use options::{FallCriteria, ImpactModel, IntegratorChoice, Recording, SimOptions};
pub use simulator::{simulate, simulate_with_feedback, InitialState};
pub use system::MomentFeedback;
pub use trajectory::{EventRecord, Sample, SimResult, Status, Summary, Trajectory};
pub use walk::{walk, Walk};
