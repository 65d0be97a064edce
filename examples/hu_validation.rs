//! Hu et al. Sect. V, inverse → forward: moments from inverse dynamics of a smooth
//! single-support motion fed to the forward model; divergence max_i |θ_i − θ_ref,i| (rad) at
//! 0.1, 0.2, 0.3 s for g = 0, 2, 9.8 m/s², with moments sampled at 1 kHz and at Winter's
//! 69.9 Hz.
//!
//! `cargo run --release --example hu_validation`

use gait_core::hu::validation::{inverse_forward_divergence, ReferenceMotion};
use gait_core::hu::BodyParams;
use gait_core::integrate::Dopri5Options;

fn main() -> gait_core::Result<()> {
    let body = BodyParams::from_height_mass(1.80, 75.0)?;
    let motion = ReferenceMotion::single_support();
    let opts = Dopri5Options::default().rtol(1e-11).atol(1e-13);
    let checkpoints = [0.1, 0.2, 0.3];
    for (label, dt) in [("1 kHz", 1e-3), ("69.9 Hz", 1.0 / 69.9)] {
        println!("moments sampled at {label}: divergence max|θ − θ_ref| (rad)");
        println!("{:>8} {:>11} {:>11} {:>11}", "g", "0.1 s", "0.2 s", "0.3 s");
        for g in [0.0, 2.0, 9.8] {
            let d = inverse_forward_divergence(&body, g, &motion, dt, &checkpoints, opts)?;
            println!("{g:>8.1} {:>11.3e} {:>11.3e} {:>11.3e}", d[0], d[1], d[2]);
        }
        println!();
    }
    Ok(())
}
