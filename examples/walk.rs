//! Simulate the embedded normal-walking step (`Scenario::normal_walking`) and the paper's
//! perturbation "left ankle moment +20 % in Phase 1"; print the event tables and the
//! final-vs-initial mismatch; write SVG stick figures.
//!
//! ```text
//! cargo run --release --example walk -- OUT_DIR [PERTURBATION ...]
//! ```
//! Default perturbation: `left_ankle:phase1:+20%` (grammar: `Perturbation::parse`).
//! Writes `OUT_DIR/normal.svg` (initial, RFF, RHO, 82 %, 100 %) and `OUT_DIR/perturbed.svg`.

use std::path::PathBuf;

use gait_core::onyshko_winter::{Phase, Q};
use gait_core::scenario::svg::{stick_figures, Frame};
use gait_core::scenario::{Mismatch, Scenario};
use gait_core::schedule::Perturbation;
use gait_core::simulate::{EventKind, SimResult, Status};

fn frame_at(r: &SimResult, t: f64, label: String) -> Option<Frame> {
    // The last sample at or before t (the pre-reset one at an event time).
    let s = r
        .trajectory
        .samples
        .iter()
        .filter(|s| s.t <= t + 1e-12)
        .find(|s| (s.t - t).abs() < 1e-12)
        .or_else(|| r.trajectory.samples.iter().rev().find(|s| s.t <= t))?;
    let theta = Q::from_fn(|i, _| s.y[i]);
    Some(Frame {
        label,
        phase: s.phase,
        theta,
        s: 0.0,
    })
}

fn figures(sc: &Scenario, r: &SimResult, with_82: bool) -> Vec<Frame> {
    let mut out = Vec::new();
    let s = sc.initial.s;
    out.push(Frame {
        label: "(a) initial".into(),
        phase: Phase::DoubleSupport,
        theta: Q::from(sc.initial.theta),
        s,
    });
    let total = r.summary.step_time;
    for (kind, tag) in [
        (EventKind::RightFootFlat, "RFF"),
        (EventKind::RightHeelOff, "RHO"),
    ] {
        if let Some(t) = r.summary.event_time(kind) {
            if let Some(f) = frame_at(r, t, format!("{tag} {:.0} %", 100.0 * t / total)) {
                out.push(f);
            }
        }
    }
    if with_82 {
        if let Some(f) = frame_at(r, 0.82 * total, "82 %".into()) {
            out.push(f);
        }
    }
    let end = match r.summary.status {
        Status::Completed => "100 % (LHS)".to_string(),
        _ => format!("end ({})", r.summary.status.name()),
    };
    if let Some(f) = frame_at(r, total, end) {
        out.push(f);
    }
    for f in &mut out {
        if f.phase == Phase::DoubleSupport {
            f.s = s;
        }
    }
    out
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = PathBuf::from(args.first().map(String::as_str).unwrap_or("walk-out"));
    std::fs::create_dir_all(&out)?;
    let perturbations: Vec<Perturbation> = if args.len() > 1 {
        args[1..]
            .iter()
            .map(|a| a.parse())
            .collect::<Result<_, _>>()?
    } else {
        vec!["left_ankle:phase1:+20%".parse()?]
    };

    let sc = Scenario::normal_walking()?;
    let model = sc.model()?;
    let r = sc.simulate()?;
    println!(
        "Normal walking (embedded tuned Winter data)\n{}",
        r.summary.event_table()
    );
    if r.summary.status == Status::Completed {
        let m = Mismatch::of(
            &sc.params,
            &sc.initial,
            &r.summary.final_theta,
            &r.summary.final_omega,
        );
        println!(
            "Final state vs mirrored initial state:\n{}",
            m.table(&sc.params, &sc.initial)
        );
    }
    println!(
        "peak vertical floor reaction {:.1} N\n",
        r.summary.peak_vertical_grf
    );
    std::fs::write(
        out.join("normal.svg"),
        stick_figures(&model, &figures(&sc, &r, true), 220.0),
    )?;

    let text: Vec<String> = perturbations.iter().map(|p| format!("{p:?}")).collect();
    let pert = sc.with_schedule(sc.schedule.clone().perturbed(perturbations)?);
    let rp = pert.simulate()?;
    println!(
        "Perturbed: {}\n{}",
        text.join(", "),
        rp.summary.event_table()
    );
    println!(
        "peak vertical floor reaction {:.1} N",
        rp.summary.peak_vertical_grf
    );
    std::fs::write(
        out.join("perturbed.svg"),
        stick_figures(&model, &figures(&pert, &rp, false), 220.0),
    )?;
    println!(
        "\nwrote {} and {}",
        out.join("normal.svg").display(),
        out.join("perturbed.svg").display()
    );
    Ok(())
}
