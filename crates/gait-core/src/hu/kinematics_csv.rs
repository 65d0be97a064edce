//! Inverse dynamics of the nine-segment model from sampled kinematics in a CSV file (Hu et
//! al. Sect. V, "inverse dynamics on measured kinematics"): read the angles, smooth and
//! differentiate them ([`crate::filter`]: Winter's zero-lag fourth-order Butterworth, then
//! central differences), then solve eqs. (5), (22) and (4) for every force and moment with
//! [`RawModel::inverse_dynamics`].
//!
//! # CSV format
//!
//! One header line, then one row per sample. Headers are `name`, `name_unit`, `name (unit)`
//! or `name [unit]`, case-insensitive; columns with other names are ignored; `#` starts a
//! comment line.
//!
//! | column | unit | required | meaning |
//! |---|---|---|---|
//! | `t` | s | yes | time, strictly increasing, uniform step (within 1 % of the mean) |
//! | `theta1` … `theta8` | `rad` (default) or `deg` | yes | segment angles θ1…θ8 ([`crate::hu::body`] convention) |
//! | `x_t` | m | no (0: toe fixed) | stance toe-tip position |
//! | `F_g8x`, `F_g8y` | N | no, both or neither | measured ground force on the swing heel (force plate) |
//!
//! Angles are unwrapped (a jump of more than π between samples is taken as a 2π wrap) before
//! filtering. Measured forces are used as read (filter them beforehand if they need it).
//!
//! Errors are [`GaitError::Parse`] naming the file, the 1-based line and the column, e.g.
//! `walk.csv:7:theta3_deg: not a number: "x"`.
//!
//! # The double-support load split
//!
//! With both feet down the kinematics fix only the sum F_g1 + F_g8 (Newton for the whole
//! body); [`HeelLoad`] says how the swing-heel share is found: zero (single support), the
//! measured force plate, or the sliding-friction relations F_g1x = k_t F_g1y (eq. (12)),
//! F_g8x = k_h F_g8y (eq. (13)) ([`RawModel::heel_force_from_friction`]).

use std::path::Path;

use crate::filter::{central_differences, Butterworth};
use crate::hu::cases::HuState;
use crate::hu::csv_cells::{csv_err, number_cell, parse_err, record_line, split_header};
use crate::hu::inverse::InverseSolution;
use crate::hu::raw::{Angles, RawModel};
use crate::math::{Real, Vec2};
use crate::{GaitError, Result};

/// Samples read from a kinematics CSV (format: module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct KinematicsTable {
    /// The file label used in errors.
    pub file: String,
    /// Sample times (s).
    pub t: Vec<Real>,
    /// Segment angles θ (rad, dim 8), unwrapped.
    pub theta: Vec<Angles>,
    /// Toe-tip positions x_t (m), if given.
    pub x_t: Option<Vec<Real>>,
    /// Measured swing-heel ground force F_g8 (N), if given.
    pub heel_force: Option<Vec<Vec2>>,
    /// The 1-based line of each sample.
    pub lines: Vec<usize>,
}

/// What a header cell names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Column {
    Time,
    Theta(usize),
    ToeX,
    HeelFx,
    HeelFy,
}

const NAMES: [(&str, Column); 12] = [
    ("t", Column::Time),
    ("theta1", Column::Theta(0)),
    ("theta2", Column::Theta(1)),
    ("theta3", Column::Theta(2)),
    ("theta4", Column::Theta(3)),
    ("theta5", Column::Theta(4)),
    ("theta6", Column::Theta(5)),
    ("theta7", Column::Theta(6)),
    ("theta8", Column::Theta(7)),
    ("x_t", Column::ToeX),
    ("F_g8x", Column::HeelFx),
    ("F_g8y", Column::HeelFy),
];

/// Factor to SI of a unit, or `None` if it does not fit the column.
fn unit_factor(col: Column, unit: Option<&str>) -> Option<Real> {
    let u = unit.map(|u| u.to_ascii_lowercase());
    match (col, u.as_deref()) {
        (Column::Time, None | Some("s")) | (Column::ToeX, None | Some("m")) => Some(1.0),
        (Column::Theta(_), None | Some("rad")) => Some(1.0),
        (Column::Theta(_), Some("deg" | "°")) => Some(std::f64::consts::PI / 180.0),
        (Column::HeelFx | Column::HeelFy, None | Some("n")) => Some(1.0),
        _ => None,
    }
}

fn expected_unit(col: Column) -> &'static str {
    match col {
        Column::Time => "s",
        Column::Theta(_) => "rad or deg",
        Column::ToeX => "m",
        Column::HeelFx | Column::HeelFy => "N",
    }
}

impl KinematicsTable {
    /// Reads a kinematics CSV file (module docs); errors name `path`.
    ///
    /// # Errors
    /// [`GaitError::Io`] if the file cannot be read, [`GaitError::Parse`] for bad contents.
    pub fn from_csv_path(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let label = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| GaitError::Io {
            path: label.clone(),
            source,
        })?;
        Self::from_csv_str(&text, &label)
    }

    /// Reads kinematics from CSV text; `file_label` names it in errors.
    ///
    /// ```
    /// # use gait_core::hu::kinematics_csv::KinematicsTable;
    /// let mut csv = String::from("t (s),theta1,theta2,theta3,theta4,theta5,theta6,theta7,theta8_deg\n");
    /// for k in 0..10 {
    ///     csv += &format!("{},3.14,2.3,1.25,1.45,1.57,1.9,1.75,{}\n", 0.01 * k as f64, 150 + k);
    /// }
    /// let table = KinematicsTable::from_csv_str(&csv, "walk.csv")?;
    /// assert!((table.theta[9][7] - 159f64.to_radians()).abs() < 1e-15);
    /// let bad = csv.replacen("1.45", "x", 1);
    /// let e = KinematicsTable::from_csv_str(&bad, "walk.csv").unwrap_err().to_string();
    /// assert_eq!(e, "walk.csv:2:theta4: not a number: \"x\"");
    /// # Ok::<(), gait_core::GaitError>(())
    /// ```
    ///
    /// # Errors
    /// [`GaitError::Parse`] naming the file, line and column of the first problem.
    pub fn from_csv_str(text: &str, file_label: &str) -> Result<Self> {
        let file = file_label;
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(text.as_bytes());
        let headers = rdr.headers().map_err(|e| csv_err(file, &e))?.clone();
        // The csv reader numbers the header line 1 even after `#` comment lines.
        let header_line = text
            .lines()
            .position(|l| !(l.is_empty() || l.starts_with('#')))
            .map_or(1, |i| i + 1);
        // Column index and SI factor of each known column.
        let mut found: [Option<(usize, Real)>; 12] = [None; 12];
        for (k, h) in headers.iter().enumerate() {
            let Some((col, unit)) = split_header(h, &NAMES) else {
                continue;
            };
            let factor = unit_factor(col, unit).ok_or_else(|| {
                parse_err(
                    file,
                    header_line,
                    h,
                    format!(
                        "unknown unit `{}`; expected {}",
                        unit.unwrap_or(""),
                        expected_unit(col)
                    ),
                )
            })?;
            let slot = NAMES.iter().position(|(_, c)| *c == col).unwrap_or(0);
            if let Some((i, _)) = found[slot].replace((k, factor)) {
                return Err(parse_err(
                    file,
                    header_line,
                    h,
                    format!("duplicate column (column {} `{}`)", i + 1, &headers[i]),
                ));
            }
        }
        for (slot, (name, _)) in NAMES.iter().enumerate().take(9) {
            if found[slot].is_none() {
                return Err(parse_err(file, header_line, name, "missing column"));
            }
        }
        match (found[10], found[11]) {
            (Some(_), None) => {
                return Err(parse_err(
                    file,
                    header_line,
                    "F_g8y",
                    "missing column (F_g8x is given)",
                ))
            }
            (None, Some(_)) => {
                return Err(parse_err(
                    file,
                    header_line,
                    "F_g8x",
                    "missing column (F_g8y is given)",
                ))
            }
            _ => {}
        }
        let mut table = Self {
            file: file.to_owned(),
            t: Vec::new(),
            theta: Vec::new(),
            x_t: found[9].map(|_| Vec::new()),
            heel_force: found[10].map(|_| Vec::new()),
            lines: Vec::new(),
        };
        for rec in rdr.records() {
            let rec = rec.map_err(|e| csv_err(file, &e))?;
            let line = record_line(&rec, 0);
            let cell = |slot: usize| -> Result<Real> {
                let (k, factor) = found[slot].unwrap_or((0, 1.0));
                Ok(number_cell(file, line, &headers, &rec, k)? * factor)
            };
            let t = cell(0)?;
            if let (Some(&tp), Some(&lp)) = (table.t.last(), table.lines.last()) {
                if t <= tp {
                    return Err(parse_err(
                        file,
                        line,
                        &headers[found[0].map_or(0, |f| f.0)],
                        format!("time {t} is not after {tp} on line {lp}; times must increase"),
                    ));
                }
            }
            let mut theta = Angles::zeros();
            for i in 0..8 {
                theta[i] = cell(1 + i)?;
            }
            if let Some(x) = table.x_t.as_mut() {
                x.push(cell(9)?);
            }
            if let Some(f) = table.heel_force.as_mut() {
                f.push(Vec2::new(cell(10)?, cell(11)?));
            }
            table.t.push(t);
            table.theta.push(theta);
            table.lines.push(line);
        }
        table.check_sampling(&headers[found[0].map_or(0, |f| f.0)])?;
        table.unwrap_angles();
        Ok(table)
    }

    /// At least 4 samples, uniform step within 1 % of the mean.
    fn check_sampling(&self, time_header: &str) -> Result<()> {
        let n = self.t.len();
        let last_line = self.lines.last().copied().unwrap_or(1);
        if n < 4 {
            return Err(parse_err(
                &self.file,
                last_line,
                time_header,
                format!("{n} data rows; smoothing and differentiation need at least 4"),
            ));
        }
        let dt = self.sample_interval();
        for k in 1..n {
            let step = self.t[k] - self.t[k - 1];
            if (step - dt).abs() > 0.01 * dt {
                return Err(parse_err(
                    &self.file,
                    self.lines[k],
                    time_header,
                    format!(
                        "non-uniform sampling: step {step} s against the mean {dt} s \
                         (the Butterworth filter needs a uniform step)"
                    ),
                ));
            }
        }
        Ok(())
    }

    fn unwrap_angles(&mut self) {
        let two_pi = 2.0 * std::f64::consts::PI;
        for k in 1..self.theta.len() {
            for i in 0..8 {
                let d = self.theta[k][i] - self.theta[k - 1][i];
                self.theta[k][i] -= two_pi * (d / two_pi).round();
            }
        }
    }

    /// Mean sample interval Δ (s).
    pub fn sample_interval(&self) -> Real {
        let n = self.t.len();
        if n < 2 {
            return 0.0;
        }
        (self.t[n - 1] - self.t[0]) / (n - 1) as Real
    }

    /// Smoothed positions, velocities and accelerations: every angle (and x_t) filtered by
    /// the zero-lag Butterworth at `cutoff_hz`, then central differences (module docs).
    ///
    /// # Errors
    /// [`GaitError::InvalidParameter`] for a cut-off outside (0, f_s/2).
    pub fn smooth(&self, cutoff_hz: Real) -> Result<SmoothedKinematics> {
        let dt = self.sample_interval();
        let filt = Butterworth::new(cutoff_hz, 1.0 / dt)?;
        let n = self.t.len();
        let mut states: Vec<HuState> = (0..n)
            .map(|_| HuState {
                theta: Angles::zeros(),
                theta_dot: Angles::zeros(),
                x_t: 0.0,
                x_t_dot: 0.0,
            })
            .collect();
        let mut theta_ddot = vec![Angles::zeros(); n];
        for i in 0..8 {
            let raw: Vec<Real> = self.theta.iter().map(|th| th[i]).collect();
            let x = filt.filter(&raw)?;
            let (v, a) = central_differences(&x, dt)?;
            for k in 0..n {
                states[k].theta[i] = x[k];
                states[k].theta_dot[i] = v[k];
                theta_ddot[k][i] = a[k];
            }
        }
        let mut x_t_ddot = vec![0.0; n];
        if let Some(raw) = &self.x_t {
            let x = filt.filter(raw)?;
            let (v, a) = central_differences(&x, dt)?;
            for k in 0..n {
                states[k].x_t = x[k];
                states[k].x_t_dot = v[k];
                x_t_ddot[k] = a[k];
            }
        }
        Ok(SmoothedKinematics {
            t: self.t.clone(),
            states,
            theta_ddot,
            x_t_ddot,
        })
    }
}

/// Filtered, differentiated kinematics.
#[derive(Clone, Debug, PartialEq)]
pub struct SmoothedKinematics {
    /// Sample times (s).
    pub t: Vec<Real>,
    /// (θ, θ̇, x_t, ẋ_t) per sample.
    pub states: Vec<HuState>,
    /// θ̈ (rad/s²) per sample.
    pub theta_ddot: Vec<Angles>,
    /// ẍ_t (m/s²) per sample (0 without an `x_t` column).
    pub x_t_ddot: Vec<Real>,
}

/// How the swing-heel ground force F_g8 is found (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HeelLoad {
    /// Single support: F_g8 = 0.
    Free,
    /// The table's `F_g8x`, `F_g8y` columns (a force plate under the swing heel).
    Measured,
    /// Both contacts sliding: F_g1x = `toe` · F_g1y, F_g8x = `heel` · F_g8y, eqs. (12), (13).
    Friction {
        /// k_t (toe sliding backward: > 0).
        toe: Real,
        /// k_h (heel sliding forward: < 0).
        heel: Real,
    },
}

/// One sample's inverse-dynamics answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseFrame {
    /// Time (s).
    pub t: Real,
    /// The smoothed state.
    pub state: HuState,
    /// The smoothed θ̈ (rad/s²).
    pub theta_ddot: Angles,
    /// The smoothed ẍ_t (m/s²).
    pub x_t_ddot: Real,
    /// Moments τ and all forces F, eqs. (22), (4).
    pub solution: InverseSolution,
}

impl RawModel {
    /// Inverse dynamics of every sample of `table`: smooth at `cutoff_hz`
    /// ([`KinematicsTable::smooth`]), then [`RawModel::inverse_dynamics`] with the heel force
    /// given by `heel`.
    ///
    /// # Errors
    /// A bad cut-off; [`GaitError::Parse`] (line 1, column `F_g8x`) for
    /// [`HeelLoad::Measured`] without force columns; the friction split's errors.
    pub fn inverse_from_kinematics(
        &self,
        table: &KinematicsTable,
        cutoff_hz: Real,
        heel: HeelLoad,
    ) -> Result<Vec<InverseFrame>> {
        let smooth = table.smooth(cutoff_hz)?;
        if heel == HeelLoad::Measured && table.heel_force.is_none() {
            return Err(parse_err(
                &table.file,
                1,
                "F_g8x",
                "missing column (the measured heel load needs F_g8x, F_g8y)",
            ));
        }
        let mut out = Vec::with_capacity(smooth.t.len());
        for k in 0..smooth.t.len() {
            let (state, qdd, xdd) = (&smooth.states[k], &smooth.theta_ddot[k], smooth.x_t_ddot[k]);
            let f8 = match heel {
                HeelLoad::Free => Vec2::zeros(),
                HeelLoad::Measured => table.heel_force.as_ref().map_or(Vec2::zeros(), |f| f[k]),
                HeelLoad::Friction { toe, heel } => {
                    self.heel_force_from_friction(state, qdd, xdd, toe, heel)?
                }
            };
            out.push(InverseFrame {
                t: smooth.t[k],
                state: *state,
                theta_ddot: *qdd,
                x_t_ddot: xdd,
                solution: self.inverse_dynamics(state, qdd, xdd, f8),
            });
        }
        Ok(out)
    }
}
