//! `MomentTable::from_csv_reader` on arbitrary bytes. The first byte picks the interpolation
//! and the time base's `step_time`. Never panic; an accepted table has ≥ min_rows finite,
//! strictly increasing knots, evaluates without panicking, and its CSV round trip reads back
//! the same knots and rows.
#![no_main]

use gait_core::schedule::{Interpolation, MomentTable};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&mode, csv)) = data.split_first() else {
        return;
    };
    let interpolation = if mode & 1 == 0 {
        Interpolation::Linear
    } else {
        Interpolation::CubicSpline
    };
    let step_time = match (mode >> 1) & 3 {
        0 => None,
        1 => Some(0.55),
        2 => Some(0.0),
        _ => Some(f64::NAN),
    };
    let table = match MomentTable::from_csv_reader(csv, "<fuzz>", interpolation, step_time) {
        Ok(t) => t,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    assert!(table.len() >= interpolation.min_rows());
    let knots = table.knots();
    assert!(knots.iter().all(|x| x.is_finite()));
    assert!(knots.windows(2).all(|w| w[0] < w[1]));
    assert!(table.rows().iter().flatten().all(|v| v.is_finite()));
    let (t0, t1) = table.time_range();
    for k in 0..=8 {
        let t = t0 + (t1 - t0) * f64::from(k) / 8.0;
        let _ = table.at_time(t);
    }
    let _ = table.at_time(f64::NAN);
    let _ = table.at_time(f64::INFINITY);
    let mut out = Vec::new();
    table
        .to_csv_writer(&mut out)
        .expect("writing to a Vec cannot fail");
    let back =
        MomentTable::from_csv_reader(out.as_slice(), "<round trip>", interpolation, step_time)
            .unwrap_or_else(|e| panic!("round trip rejected: {e}"));
    assert_eq!(back.knots(), table.knots());
    assert_eq!(back.rows(), table.rows());
});
