//! Accelerations and energy of a standing posture in each phase of the Onyshko & Winter
//! (1980) model with Table A1's constants and no joint moments.
//!
//! `cargo run --release --example standing`

use gait_core::onyshko_winter::fixtures::consistent_double_support;
use gait_core::onyshko_winter::{Moments, OnyshkoWinter, Phase, Q};

fn main() {
    let model = OnyshkoWinter::table_a1();
    let p = model.params().clone();
    // Upright: shanks, thighs and HAT vertical, both feet flat side by side.
    let upright = Q::from([
        p.beta,
        std::f64::consts::FRAC_PI_2,
        std::f64::consts::FRAC_PI_2,
        std::f64::consts::FRAC_PI_2,
        std::f64::consts::FRAC_PI_2,
        std::f64::consts::FRAC_PI_2,
        p.alpha,
    ]);
    let (q1, s) = consistent_double_support(&model, upright);
    let zero = Moments::zeros();
    println!("Onyshko & Winter (1980), Table A1, standing still, no joint moments");
    println!("Phase 1 S = {s:.6} m (left toe at (−S, 0))\n");
    for phase in Phase::ALL {
        let q = match phase {
            Phase::DoubleSupport => q1,
            // θ1 is the toe→ankle line in Phase 4: α when the foot is flat.
            Phase::ToePivot => Q::from_fn(|i, _| if i == 0 { p.alpha } else { upright[i] }),
            _ => upright,
        };
        let qd = Q::zeros();
        match model.accelerations(phase, &q, &qd, &zero, s) {
            Ok(qdd) => {
                let e = model.energy(phase, &q, &qd, s);
                let r = model.floor_reactions(phase, &q, &qd, &qdd, s);
                println!("phase {phase}");
                println!(
                    "  θ̈ (rad/s²) = [{}]",
                    qdd.iter()
                        .map(|v| format!("{v:9.4}"))
                        .collect::<Vec<_>>()
                        .join(",")
                );
                println!(
                    "  energy (J): kinetic {:.4}, gravitational {:.4}, spring {:.6}, total {:.4}",
                    e.kinetic,
                    e.gravitational,
                    e.spring,
                    e.total()
                );
                print!(
                    "  floor reaction (N): right ({:.2}, {:.2})",
                    r.right.x, r.right.y
                );
                if let Some(l) = r.left {
                    print!(", left toe ({:.2}, {:.2})", l.x, l.y);
                }
                println!("\n");
            }
            Err(e) => println!("phase {phase}: {e}"),
        }
    }
}
