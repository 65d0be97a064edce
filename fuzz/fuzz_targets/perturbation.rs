//! `Perturbation::parse` on arbitrary text: never panic; an accepted perturbation has a joint
//! < 6, finite scale and offset, a finite time window with start < end, and applying it
//! leaves finite moments finite-or-overflowed without panicking.
#![no_main]

use gait_core::onyshko_winter::{Moments, Phase};
use gait_core::schedule::{MomentSchedule, Perturbation, Window};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match text.parse::<Perturbation>() {
        Ok(p) => {
            assert!(p.joint < 6, "{p:?}");
            assert!(p.scale.is_finite() && p.offset.is_finite(), "{p:?}");
            if let Window::Time { start, end } = p.window {
                assert!(start.is_finite() && end.is_finite() && start < end, "{p:?}");
            }
            let mut m = Moments::from([1.0, -2.0, 3.0, -4.0, 5.0, -6.0]);
            for phase in Phase::ALL {
                p.apply(&mut m, 0.1, phase);
            }
            let s = MomentSchedule::Constant { moments: [10.0; 6] }
                .perturbed(vec![p])
                .unwrap_or_else(|e| panic!("parsed but rejected by the schedule: {e}"));
            let _ = s.at(0.2, Phase::HeelPivot, 0.1);
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
