//! Winter's Appendix A tables (`testdata/`, see its README) and their parsed forms, for the
//! tests, examples and benches that check the nine-segment code against them. Not part of
//! the API.

use crate::hu::winter_stride::WinterStride;
use crate::hu::winter_trial::{parse_winter_trial, WinterFrame, STANCE_FRAMES};
use crate::Result;

/// Table A.1, raw marker coordinates.
pub const A1: &str = include_str!("testdata/winter_A1_raw_coordinates.csv");
/// Table A.2, filtered marker kinematics.
pub const A2: &str = include_str!("testdata/winter_A2_filtered_marker_kinematics.csv");
/// Table A.3, segment kinematics.
pub const A3: &str = include_str!("testdata/winter_A3_segment_kinematics.csv");
/// Table A.5, reaction forces and moments.
pub const A5: &str = include_str!("testdata/winter_A5_reaction_forces_moments.csv");

/// Every frame of Winter's trial (A.2, A.3, A.5).
///
/// # Errors
/// None for the stored tables; the parser's errors otherwise.
pub fn winter_trial() -> Result<Vec<WinterFrame>> {
    parse_winter_trial(A2, A3, A5)
}

/// The right stance frames ([`STANCE_FRAMES`]) of [`winter_trial`].
///
/// # Errors
/// As [`winter_trial`].
pub fn winter_stance() -> Result<Vec<WinterFrame>> {
    Ok(winter_trial()?
        .into_iter()
        .filter(|f| STANCE_FRAMES.contains(&f.frame))
        .collect())
}

/// Winter's whole stride (A.1, A.2, A.3, A.5).
///
/// # Errors
/// As [`winter_trial`].
pub fn winter_stride() -> Result<WinterStride> {
    WinterStride::parse(A1, A2, A3, A5)
}
