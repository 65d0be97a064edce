//! Building the normal-walking scenario's *raw* inputs from Winter's gait-lab data
//! (D. A. Winter, *Biomechanics and Motor Control of Human Movement*, 4th ed., Appendix A;
//! `shared/data/winter/README.md`): initial angles and velocities at right heel contact and
//! the six joint-moment histories over one step.
//!
//! # Data used
//! * Table A.3 (`winter_A3_segment_kinematics.csv`): segment angles (deg) and angular
//!   velocities (rad/s) of the right foot (mt5→ankle), leg (ankle→knee), thigh (knee→hip) and
//!   ½HAT (hip→ribcage), absolute, CCW from +x — the model's convention for θ2…θ6.
//! * Table A.5 (`winter_A5_reaction_forces_moments.csv`): joint moments on the named segment,
//!   CCW positive. With the model's "+M on the distal segment" convention this is directly
//!   `M_ra = foot_ankle_moment`, `M_rk = leg_knee_moment`, `M_rh = thigh_hip_moment`
//!   (checked statically in the tests: at mid-stance Winter's ankle moment is plantarflexor,
//!   i.e. negative = clockwise on the foot, which is what keeps a forward-leaning shank up).
//! * Frame rate 69.9 Hz, `t = (frame − 1)/69.9`; right heel contact (HCR) at frames 28 and 97,
//!   so one stride is 69 frames and half a stride (one step) 34.5 frames = 0.4936 s.
//!
//! # Right and left
//! Only the right side was measured. The left leg at time `t` of the step is the right leg
//! half a stride later: left(frame f) = right(frame f + 34.5), linearly interpolated
//! between frames (the usual symmetry assumption).
//!
//! # Foot angles
//! Winter's foot angle is the mt5→ankle line; the model's right foot in Phase 1 uses the
//! heel→ankle line `θ1 = β + φ` and the left foot the toe→ankle line `θ7 = α + φ`, where φ is
//! the foot's rotation from flat (toe-up positive). Since the foot is rigid, φ is Winter's foot
//! angle minus its value with the foot flat; the "flat" value is the mean A.3 foot angle over
//! the mid-stance frames where the right foot is nearly still (|ω_foot| < 0.5 rad/s, frames
//! between HCR and TOR), [`WinterData::foot_flat_angle`]: 149.1° for this trial.
//!
//! # Scaling to the model's body
//! Winter's subject has 56.7 kg; Table A1's body 79.9 kg, and its legs (shank 0.435 m, thigh
//! 0.400 m) are longer than the marker distances of the trial (mean ankle–knee 0.417 m,
//! knee–trochanter 0.314 m, Table A.1). Under dynamic similarity (same Froude number) moments
//! scale as `m g L` and times as `√(L/g)`; [`Scaling`] holds the two ratios (default: mass ratio
//! 79.9/56.7 = 1.409 and leg-length ratio 0.835/0.731 = 1.142, so moments × 1.61). The time
//! axis of the moment histories is stored as percent of the step, and the initial angular
//! velocities are multiplied by `T_winter / T_model` so that they fit a step of the model's
//! nominal duration (the paper's 0.55 s; Froude scaling alone would give 0.4936·√1.142 =
//! 0.527 s).

use std::path::Path;

use crate::error::{GaitError, Result};
use crate::onyshko_winter::{Params, N_MOMENTS};

/// Frame rate of the trial (Hz).
pub const FRAME_RATE: f64 = 69.9;
/// Right heel contact frames (1-based).
pub const HCR: [f64; 2] = [28.0, 97.0];
/// Right toe-off frame within the stride.
pub const TOR: f64 = 70.0;
/// Frames in one step (half a stride).
pub const HALF_STRIDE_FRAMES: f64 = 34.5;
/// Winter's body mass (kg).
pub const WINTER_MASS: f64 = 56.7;

/// The columns read from A.3 and A.5, one value per frame (index 0 = frame 1).
#[derive(Clone, Debug)]
pub struct WinterData {
    /// Foot, leg, thigh, ½HAT angles (deg), per frame.
    pub theta_deg: Vec<[f64; 4]>,
    /// Foot, leg, thigh, ½HAT angular velocities (rad/s), per frame.
    pub omega: Vec<[f64; 4]>,
    /// Ankle (on the foot), knee (on the leg), hip (on the thigh) moments (N·m), per frame.
    pub moments: Vec<[f64; 3]>,
    /// Mean shank (ankle–knee) and thigh (knee–hip marker) lengths over Table A.1 (m).
    pub leg_lengths: (f64, f64),
}

fn read_csv(path: &Path) -> Result<(Vec<String>, Vec<Vec<String>>)> {
    let label = path.display().to_string();
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| GaitError::Parse {
            file: label.clone(),
            line: 0,
            column: String::new(),
            reason: e.to_string(),
        })?;
    let headers: Vec<String> = rdr
        .headers()
        .map_err(|e| GaitError::Parse {
            file: label.clone(),
            line: 1,
            column: String::new(),
            reason: e.to_string(),
        })?
        .iter()
        .map(str::to_string)
        .collect();
    let mut rows = Vec::new();
    for (i, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| GaitError::Parse {
            file: label.clone(),
            line: i + 2,
            column: String::new(),
            reason: e.to_string(),
        })?;
        rows.push(rec.iter().map(str::to_string).collect());
    }
    Ok((headers, rows))
}

fn column(path: &Path, headers: &[String], rows: &[Vec<String>], name: &str) -> Result<Vec<f64>> {
    let label = path.display().to_string();
    let j = headers
        .iter()
        .position(|h| h == name)
        .ok_or_else(|| GaitError::Parse {
            file: label.clone(),
            line: 1,
            column: name.into(),
            reason: "missing column".into(),
        })?;
    rows.iter()
        .enumerate()
        .map(|(i, r)| {
            r.get(j)
                .and_then(|s| s.parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| GaitError::Parse {
                    file: label.clone(),
                    line: i + 2,
                    column: name.into(),
                    reason: "not a finite number".into(),
                })
        })
        .collect()
}

impl WinterData {
    /// Read Tables A.1, A.3 and A.5 from `dir` (the `shared/data/winter` folder).
    pub fn from_dir(dir: impl AsRef<Path>) -> Result<Self> {
        let dir = dir.as_ref();
        let p3 = dir.join("winter_A3_segment_kinematics.csv");
        let (h3, r3) = read_csv(&p3)?;
        let p5 = dir.join("winter_A5_reaction_forces_moments.csv");
        let (h5, r5) = read_csv(&p5)?;
        let p1 = dir.join("winter_A1_raw_coordinates.csv");
        let (h1, r1) = read_csv(&p1)?;
        let seg = ["foot", "leg", "thigh", "halfhat"];
        let mut th = Vec::new();
        let mut om = Vec::new();
        for s in seg {
            th.push(column(&p3, &h3, &r3, &format!("{s}_theta_deg"))?);
            om.push(column(&p3, &h3, &r3, &format!("{s}_omega_rad_s"))?);
        }
        let mom = [
            column(&p5, &h5, &r5, "foot_ankle_moment_Nm")?,
            column(&p5, &h5, &r5, "leg_knee_moment_Nm")?,
            column(&p5, &h5, &r5, "thigh_hip_moment_Nm")?,
        ];
        let n = r3.len().min(r5.len());
        if n < 98 {
            return Err(GaitError::Parse {
                file: p3.display().to_string(),
                line: n + 1,
                column: String::new(),
                reason: format!("expected 106 frames, got {n}"),
            });
        }
        let c = |name: &str| column(&p1, &h1, &r1, name);
        let (ax, ay, kx, ky, hx, hy) = (
            c("ankle_x_cm")?,
            c("ankle_y_cm")?,
            c("knee_x_cm")?,
            c("knee_y_cm")?,
            c("hip_x_cm")?,
            c("hip_y_cm")?,
        );
        let mean = |v: Vec<f64>| v.iter().sum::<f64>() / v.len() as f64;
        let shank = mean(
            (0..ax.len())
                .map(|i| (kx[i] - ax[i]).hypot(ky[i] - ay[i]) / 100.0)
                .collect(),
        );
        let thigh = mean(
            (0..kx.len())
                .map(|i| (hx[i] - kx[i]).hypot(hy[i] - ky[i]) / 100.0)
                .collect(),
        );
        Ok(Self {
            theta_deg: (0..n)
                .map(|i| [th[0][i], th[1][i], th[2][i], th[3][i]])
                .collect(),
            omega: (0..n)
                .map(|i| [om[0][i], om[1][i], om[2][i], om[3][i]])
                .collect(),
            moments: (0..n).map(|i| [mom[0][i], mom[1][i], mom[2][i]]).collect(),
            leg_lengths: (shank, thigh),
        })
    }

    /// Linear interpolation of a per-frame series at fractional 1-based `frame`.
    fn lerp<const K: usize>(v: &[[f64; K]], frame: f64) -> [f64; K] {
        let x = (frame - 1.0).clamp(0.0, (v.len() - 1) as f64);
        let i = (x.floor() as usize).min(v.len() - 2);
        let w = x - i as f64;
        std::array::from_fn(|k| v[i][k] * (1.0 - w) + v[i + 1][k] * w)
    }

    /// Foot angle (deg) at `frame`.
    pub fn theta_at(&self, frame: f64) -> [f64; 4] {
        Self::lerp(&self.theta_deg, frame)
    }
    /// Angular velocities (rad/s) at `frame`.
    pub fn omega_at(&self, frame: f64) -> [f64; 4] {
        Self::lerp(&self.omega, frame)
    }
    /// Ankle, knee, hip moments (N·m) at `frame`.
    pub fn moments_at(&self, frame: f64) -> [f64; 3] {
        Self::lerp(&self.moments, frame)
    }

    /// The A.3 foot angle (deg, mt5→ankle) of the flat foot: mean over the stance frames
    /// (HCR … TOR) where |ω_foot| < 0.5 rad/s.
    pub fn foot_flat_angle(&self) -> f64 {
        let (lo, hi) = (HCR[0] as usize, TOR as usize);
        let v: Vec<f64> = (lo..hi)
            .filter(|&f| self.omega[f - 1][0].abs() < 0.5)
            .map(|f| self.theta_deg[f - 1][0])
            .collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    }
}

/// How Winter's subject is scaled to the model's body (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scaling {
    /// Model mass / Winter mass.
    pub mass_ratio: f64,
    /// Model leg length / Winter leg length (1 = mass scaling only).
    pub length_ratio: f64,
    /// The model's nominal step duration (s).
    pub step_time: f64,
}

impl Scaling {
    /// Mass and leg-length ratios of `params` against the trial, step time `step_time`.
    pub fn dynamic_similarity(params: &Params, data: &WinterData, step_time: f64) -> Self {
        let model_leg = params.shank_length() + params.thigh_length();
        let winter_leg = data.leg_lengths.0 + data.leg_lengths.1;
        Self {
            mass_ratio: params.total_mass() / WINTER_MASS,
            length_ratio: model_leg / winter_leg,
            step_time,
        }
    }
    /// The moment factor `mass_ratio × length_ratio`.
    pub fn moment_factor(&self) -> f64 {
        self.mass_ratio * self.length_ratio
    }
}

/// Winter's step duration (s): half a stride.
pub fn winter_step_time() -> f64 {
    HALF_STRIDE_FRAMES / FRAME_RATE
}

/// The raw initial state at right heel contact (frame 28), before [`crate::simulate::make_consistent`]:
/// `(θ, θ̇)` in the model's convention (see the module docs), velocities time-scaled to
/// `scaling.step_time`.
pub fn raw_initial_state(
    data: &WinterData,
    params: &Params,
    scaling: &Scaling,
) -> ([f64; 7], [f64; 7]) {
    let f_r = HCR[0];
    let f_l = HCR[0] + HALF_STRIDE_FRAMES;
    let (tr, wr) = (data.theta_at(f_r), data.omega_at(f_r));
    let (tl, wl) = (data.theta_at(f_l), data.omega_at(f_l));
    let flat = data.foot_flat_angle();
    let rad = f64::to_radians;
    let k = winter_step_time() / scaling.step_time;
    let theta = [
        params.beta + rad(tr[0] - flat),
        rad(tr[1]),
        rad(tr[2]),
        rad(tr[3]),
        rad(tl[2]),
        rad(tl[1]),
        params.alpha + rad(tl[0] - flat),
    ];
    let omega = [wr[0], wr[1], wr[2], wr[3], wl[2], wl[1], wl[0]].map(|w| w * k);
    (theta, omega)
}

/// The raw moment history of one step: `(percent, [M_ra, M_rk, M_rh, M_lh, M_lk, M_la])` at
/// every Winter frame of the step (frames 28 … 62.5, the last one interpolated), right side
/// from frame `f`, left side from frame `f + 34.5`, all × `scaling.moment_factor()`.
pub fn raw_moments(data: &WinterData, scaling: &Scaling) -> Vec<(f64, [f64; N_MOMENTS])> {
    let k = scaling.moment_factor();
    let mut frames: Vec<f64> = (0..=34).map(|i| HCR[0] + i as f64).collect();
    frames.push(HCR[0] + HALF_STRIDE_FRAMES);
    frames
        .into_iter()
        .map(|f| {
            let r = data.moments_at(f);
            let l = data.moments_at(f + HALF_STRIDE_FRAMES);
            let pct = 100.0 * (f - HCR[0]) / HALF_STRIDE_FRAMES;
            (
                pct,
                [r[0] * k, r[1] * k, r[2] * k, l[2] * k, l[1] * k, l[0] * k],
            )
        })
        .collect()
}

/// Winter's kinematics as a reference trajectory for the model, sampled every `dt` seconds of
/// model time from 0 to `t_end` (model time t ↔ right frame 28 + 34.5 t / T, left frame + 34.5):
/// `[φ_R, θ2, θ3, θ4, θ5, θ6, φ_L]` (rad), the feet as rotations from flat (toe-up positive),
/// the rest as the model's absolute angles.
pub fn reference_trajectory(
    data: &WinterData,
    scaling: &Scaling,
    t_end: f64,
    dt: f64,
) -> Vec<[f64; 7]> {
    let flat = data.foot_flat_angle();
    let n = (t_end / dt).ceil() as usize + 1;
    (0..n)
        .map(|k| {
            let f = HCR[0] + HALF_STRIDE_FRAMES * (k as f64 * dt) / scaling.step_time;
            let r = data.theta_at(f);
            let l = data.theta_at(f + HALF_STRIDE_FRAMES);
            let rad = f64::to_radians;
            [
                rad(r[0] - flat),
                rad(r[1]),
                rad(r[2]),
                rad(r[3]),
                rad(l[2]),
                rad(l[1]),
                rad(l[0] - flat),
            ]
        })
        .collect()
}
