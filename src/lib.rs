//! Workspace root package: re-exports [`gait_core`] so that the top-level `tests/`,
//! `benches/` and `examples/` read as the project's own.
pub use gait_core::*;
