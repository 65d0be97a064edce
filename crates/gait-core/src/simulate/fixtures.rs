//! Reference problems for tests and benches (`#[doc(hidden)]` API).

use super::{make_consistent, InitialState};
use crate::onyshko_winter::fixtures::double_support_s;
use crate::onyshko_winter::{OnyshkoWinter, Phase, Q};
use crate::schedule::MomentSchedule;

/// A synthetic step that goes through all four transitions LTO → RFF → RHO → LHS in
/// ≈ 0.28 s: constant joint moments and initial velocities found once by a seeded random
/// search (inputs, not results: every figure the tests check is computed).
pub fn synthetic_step() -> (OnyshkoWinter, MomentSchedule, InitialState) {
    let model = OnyshkoWinter::table_a1();
    let (q, _) = double_support_s(&model);
    let omega = Q::from([
        -0.23534288047793428,
        -2.9042849092855096,
        -0.337282529266111,
        0.0,
        -0.7742831040865981,
        -0.17096481511493966,
        -1.3668486824985138,
    ]);
    let (q, qd, s, _) = make_consistent(&model, &q, &omega)
        .unwrap_or_else(|e| unreachable!("fixture is consistent: {e}"));
    let schedule = MomentSchedule::Constant {
        moments: [
            -11.123446761605926,
            -39.42806476725988,
            52.15282844653234,
            -32.21546285229755,
            31.962378007404112,
            -44.879247216981554,
        ],
    };
    let init = InitialState {
        phase: Phase::DoubleSupport,
        theta: q.into(),
        omega: qd.into(),
        s,
        t0: 0.0,
    };
    (model, schedule, init)
}
