//! Winter's Appendix A trial (one stride, right leg, 69.9 Hz) read into [`LegFrame`]s for
//! [`crate::hu::leg_inverse`], with A.5's joint loads as the reference answer.
//!
//! | input | Winter table | columns |
//! |---|---|---|
//! | joint centres | A.2 | `ankle_x_m`, `ankle_y_m`, `knee_*`, `hip_*` |
//! | segment motion | A.3 | `{foot,leg,thigh}_cm_{x,y}_m`, `…_cm_a{x,y}_m_s2`, `…_alpha_rad_s2`, `…_theta_deg` |
//! | ground reaction | A.5 | `foot_ground_Rx_N`, `foot_ground_Ry_N`, `ground_cop_x_m` (COP at y = 0) |
//! | reference | A.5 | `foot_ankle_*`, `leg_knee_*`, `thigh_hip_*` |
//!
//! Frames are numbered from 1 as in the book; t = (frame − 1) / 69.9 s. Right heel contact
//! at frame 28, toe-off at 70: stance is frames 28–69 ([`STANCE_FRAMES`]).

use crate::hu::leg_inverse::{LegFrame, LegJointLoads, SegmentMotion};
use crate::math::{Real, Vec2};
use crate::{GaitError, Result};

/// Frame rate of the trial (Hz).
pub const FRAME_RATE: Real = 69.9;
/// Body mass of the subject (kg).
pub const BODY_MASS: Real = 56.7;
/// Stance of the right foot: heel contact (frame 28) to the frame before toe-off (70).
pub const STANCE_FRAMES: core::ops::RangeInclusive<usize> = 28..=69;

/// One frame of the trial.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WinterFrame {
    /// Frame number (1-based).
    pub frame: usize,
    /// Time (s), (frame − 1) / 69.9.
    pub t: Real,
    /// Inverse-dynamics inputs.
    pub input: LegFrame,
    /// Segment angles foot, leg, thigh (rad; A.3, distal → proximal marker, CCW from +x).
    pub angles: [Real; 3],
    /// Winter's joint loads (A.5), the reference output.
    pub reference: LegJointLoads,
}

/// One CSV table: header names and rows of numbers (empty cells are NaN).
pub(crate) struct Table {
    pub(crate) file: &'static str,
    headers: Vec<String>,
    pub(crate) rows: Vec<Vec<Real>>,
}

impl Table {
    pub(crate) fn parse(file: &'static str, text: &str) -> Result<Self> {
        let parse_err = |line: usize, column: String, reason: String| GaitError::Parse {
            file: file.into(),
            line,
            column,
            reason,
        };
        let mut rdr = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let headers: Vec<String> = rdr
            .headers()
            .map_err(|e| parse_err(1, String::new(), e.to_string()))?
            .iter()
            .map(str::to_string)
            .collect();
        // Tables A.2–A.7 start with the event label (TOR, HCR or empty); A.1 does not.
        let label_column = headers.first().is_some_and(|h| h == "event");
        let mut rows = Vec::new();
        for (i, rec) in rdr.records().enumerate() {
            let rec = rec.map_err(|e| parse_err(i + 2, String::new(), e.to_string()))?;
            let row = rec
                .iter()
                .enumerate()
                .map(|(j, cell)| {
                    if cell.is_empty() || (j == 0 && label_column) {
                        Ok(Real::NAN)
                    } else {
                        cell.parse::<Real>().map_err(|e| {
                            parse_err(
                                i + 2,
                                headers.get(j).cloned().unwrap_or_default(),
                                e.to_string(),
                            )
                        })
                    }
                })
                .collect::<Result<Vec<_>>>()?;
            rows.push(row);
        }
        Ok(Self {
            file,
            headers,
            rows,
        })
    }

    pub(crate) fn column(&self, name: &str) -> Result<usize> {
        self.headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| GaitError::Parse {
                file: self.file.into(),
                line: 1,
                column: name.into(),
                reason: "missing column".into(),
            })
    }

    /// Value of column `name` in the row of frame `frame`.
    pub(crate) fn get(&self, frame_row: usize, name: &str) -> Result<Real> {
        let j = self.column(name)?;
        let v = self
            .rows
            .get(frame_row)
            .and_then(|r| r.get(j))
            .copied()
            .unwrap_or(Real::NAN);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(GaitError::Parse {
                file: self.file.into(),
                line: frame_row + 2,
                column: name.into(),
                reason: "missing value".into(),
            })
        }
    }
}

/// Parses Tables A.2, A.3 and A.5 (CSV text as in `data/winter/`) into frames, in frame order.
///
/// # Errors
/// [`GaitError::Parse`] naming the file, line and column of a missing or malformed value, or
/// when the three tables do not list the same frames.
pub fn parse_winter_trial(a2: &str, a3: &str, a5: &str) -> Result<Vec<WinterFrame>> {
    let t2 = Table::parse("winter_A2_filtered_marker_kinematics.csv", a2)?;
    let t3 = Table::parse("winter_A3_segment_kinematics.csv", a3)?;
    let t5 = Table::parse("winter_A5_reaction_forces_moments.csv", a5)?;
    let n = t2.rows.len();
    if t3.rows.len() != n || t5.rows.len() != n {
        return Err(GaitError::Parse {
            file: t3.file.into(),
            line: 0,
            column: String::new(),
            reason: format!(
                "tables list {n}, {} and {} frames",
                t3.rows.len(),
                t5.rows.len()
            ),
        });
    }
    let mut frames = Vec::with_capacity(n);
    for r in 0..n {
        let frame_no = [&t2, &t3, &t5]
            .iter()
            .map(|t| t.get(r, "frame"))
            .collect::<Result<Vec<_>>>()?;
        if frame_no.iter().any(|&f| f != frame_no[0]) {
            return Err(GaitError::Parse {
                file: t3.file.into(),
                line: r + 2,
                column: "frame".into(),
                reason: format!("frame numbers differ between tables: {frame_no:?}"),
            });
        }
        let v2 = |t: &Table, a: &str, b: &str| -> Result<Vec2> {
            Ok(Vec2::new(t.get(r, a)?, t.get(r, b)?))
        };
        let marker = |name: &str| v2(&t2, &format!("{name}_x_m"), &format!("{name}_y_m"));
        let motion = |seg: &str| -> Result<SegmentMotion> {
            Ok(SegmentMotion {
                cg: v2(&t3, &format!("{seg}_cm_x_m"), &format!("{seg}_cm_y_m"))?,
                cg_acceleration: v2(
                    &t3,
                    &format!("{seg}_cm_ax_m_s2"),
                    &format!("{seg}_cm_ay_m_s2"),
                )?,
                alpha: t3.get(r, &format!("{seg}_alpha_rad_s2"))?,
            })
        };
        let input = LegFrame {
            foot: motion("foot")?,
            leg: motion("leg")?,
            thigh: motion("thigh")?,
            ankle: marker("ankle")?,
            knee: marker("knee")?,
            hip: marker("hip")?,
            ground_force: v2(&t5, "foot_ground_Rx_N", "foot_ground_Ry_N")?,
            cop: Vec2::new(t5.get(r, "ground_cop_x_m")?, 0.0),
        };
        let reference = LegJointLoads {
            ankle_force: v2(&t5, "foot_ankle_Rx_N", "foot_ankle_Ry_N")?,
            ankle_moment: t5.get(r, "foot_ankle_moment_Nm")?,
            knee_force: v2(&t5, "leg_knee_Rx_N", "leg_knee_Ry_N")?,
            knee_moment: t5.get(r, "leg_knee_moment_Nm")?,
            hip_force: v2(&t5, "thigh_hip_Rx_N", "thigh_hip_Ry_N")?,
            hip_moment: t5.get(r, "thigh_hip_moment_Nm")?,
        };
        let angle = |seg: &str| -> Result<Real> {
            Ok(t3.get(r, &format!("{seg}_theta_deg"))?.to_radians())
        };
        // Frame numbers are small positive integers in the tables.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let frame = frame_no[0] as usize;
        frames.push(WinterFrame {
            frame,
            t: (frame_no[0] - 1.0) / FRAME_RATE,
            input,
            angles: [angle("foot")?, angle("leg")?, angle("thigh")?],
            reference,
        });
    }
    Ok(frames)
}

/// Mean segment lengths over `frames` (m): foot = 2 |ankle − foot CG| (Winter's foot CG is
/// midway ankle–metatarsal), leg = |knee − ankle|, thigh = |hip − knee|; for
/// [`crate::hu::leg_inverse::LegParams::table_4_1`].
pub fn mean_segment_lengths(frames: &[WinterFrame]) -> [Real; 3] {
    let n = frames.len().max(1) as Real;
    let mut sum = [0.0; 3];
    for f in frames {
        let i = &f.input;
        sum[0] += 2.0 * (i.ankle - i.foot.cg).norm();
        sum[1] += (i.knee - i.ankle).norm();
        sum[2] += (i.hip - i.knee).norm();
    }
    sum.map(|s| s / n)
}

/// RMS and largest absolute difference of the ankle, knee and hip moments between
/// `computed` and each frame's reference: `[(rms, worst); 3]` (N·m).
pub fn moment_errors(frames: &[WinterFrame], computed: &[LegJointLoads]) -> [(Real, Real); 3] {
    let mut out = [(0.0, 0.0); 3];
    for (f, c) in frames.iter().zip(computed) {
        let d = [
            c.ankle_moment - f.reference.ankle_moment,
            c.knee_moment - f.reference.knee_moment,
            c.hip_moment - f.reference.hip_moment,
        ];
        for k in 0..3 {
            out[k].0 += d[k] * d[k];
            out[k].1 = Real::max(out[k].1, d[k].abs());
        }
    }
    let n = frames.len().min(computed.len()).max(1) as Real;
    out.map(|(s, w)| ((s / n).sqrt(), w))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hu::fixtures::{winter_stance, A2, A3, A5};
    use crate::hu::leg_inverse::LegParams;

    /// Winter's A.5 moments from A.2/A.3 and the GRF with the fitted parameters
    /// (README: ≈ 0.1 N·m RMS, ≈ 0.4 worst); bound 0.5 N·m RMS.
    #[test]
    fn reproduces_winter_a5_moments_over_stance() {
        let frames = winter_stance().unwrap();
        assert_eq!(frames.len(), 42);
        let p = LegParams::winter_fitted();
        let loads: Vec<_> = frames.iter().map(|f| p.inverse(&f.input, 9.81)).collect();
        let e = moment_errors(&frames, &loads);
        eprintln!("fitted parameters: ankle/knee/hip (RMS, worst) N·m = {e:.3?}");
        for (rms, worst) in e {
            assert!(rms < 0.5 && worst < 1.0, "{e:?}");
        }
        // Joint forces too (A.5 prints them to 0.1 N).
        let worst_force = frames
            .iter()
            .zip(&loads)
            .map(|(f, l)| {
                (l.ankle_force - f.reference.ankle_force)
                    .amax()
                    .max((l.knee_force - f.reference.knee_force).amax())
                    .max((l.hip_force - f.reference.hip_force).amax())
            })
            .fold(0.0, Real::max);
        eprintln!("worst joint-force difference {worst_force:.3} N");
        assert!(worst_force < 1.0, "{worst_force}");
    }

    #[test]
    fn missing_column_is_named() {
        let bad = A3.replacen("leg_alpha_rad_s2", "leg_alpha", 1);
        let e = parse_winter_trial(A2, &bad, A5).unwrap_err().to_string();
        assert!(
            e.contains("winter_A3_segment_kinematics.csv:1:leg_alpha_rad_s2"),
            "{e}"
        );
    }
}
