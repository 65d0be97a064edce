//! ODE integrators for the gait simulator: fixed-size (`SVector<f64, N>`), allocation-free per
//! step, with dense output and event location.
//!
//! | integrator  | order | step                    | dense output           | source                        |
//! |-------------|-------|-------------------------|------------------------|-------------------------------|
//! | [`Euler`]   | 1     | fixed                   | cubic Hermite          | Onyshko & Winter (1980) eq. (6) |
//! | [`Rk4`]     | 4     | fixed                   | cubic Hermite          | Kutta (1901)                  |
//! | [`Dopri5`]  | 5(4)  | adaptive (or fixed)     | order 4, Hairer's      | Dormand & Prince (1980)       |
//!
//! * [`OdeSystem`]: the right-hand side y' = f(t, y) (fallible; closures implement it).
//! * [`Integrator`]: `init`, `step` → [`StepOutcome`], and [`DenseOutput::interpolate`] on
//!   the last accepted step.
//! * [`Event`], [`locate_event`]: zero crossings of g(t, y) found on the dense output with the
//!   bracketing root finder [`find_root`] (Anderson–Björck regula falsi).
//! * [`integrate_to`]: a driver that combines the three up to a final time or a terminal event.
//!
//! Integration runs forward in time. Units follow the caller (the gait models use seconds).

mod dopri5;
mod driver;
mod euler;
mod events;
mod fixed_step;
mod integrator;
mod rk4;
mod root;
mod system;
mod tableau;

#[cfg(test)]
mod tests;

pub use dopri5::{Dopri5, Dopri5Options, Dopri5Tableau, DOPRI5_TABLEAU};
pub use driver::{integrate_to, Finish, Progress, Stop};
pub use euler::{Euler, EULER_TABLEAU};
pub use events::{locate_event, Direction, Event, EventFunction, EventHit, NoEvent};
pub use integrator::{DenseOutput, Integrator, Stats, StepOutcome};
pub use rk4::{Rk4, RK4_TABLEAU};
pub use root::{find_root, Bracket, RootOptions};
pub use system::OdeSystem;
pub use tableau::ExplicitTableau;
