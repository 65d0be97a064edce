//! Hu et al. Sect. V, inverse → forward: moments from inverse dynamics of a smooth
//! single-support motion fed to the forward model; divergence max_i |θ_i − θ_ref,i| (rad) at
//! 0.1, 0.2, 0.3 s for g = 0, 2, 9.8 m/s², with moments sampled at 1 kHz and at Winter's
//! 69.9 Hz. With a path, also plots the 1 kHz divergence against time (log scale) as SVG.
//!
//! `cargo run --release --example hu_validation [-- divergence.svg]`

use gait_core::hu::validation::{inverse_forward_divergence, ReferenceMotion};
use gait_core::hu::BodyParams;
use gait_core::integrate::Dopri5Options;

fn main() -> Result<(), Box<dyn std::error::Error>> {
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
    if let Some(path) = std::env::args().nth(1) {
        let times: Vec<f64> = (1..=30).map(|k| 0.01 * k as f64).collect();
        let mut curves = Vec::new();
        for g in [0.0, 2.0, 9.8] {
            let d = inverse_forward_divergence(&body, g, &motion, 1e-3, &times, opts)?;
            curves.push((g, d));
        }
        std::fs::write(&path, divergence_svg(&times, &curves))?;
        println!("wrote {path}");
    }
    Ok(())
}

/// log₁₀(divergence) against time, one polyline per gravity; hand-written SVG (no plotting
/// crate for one figure).
fn divergence_svg(times: &[f64], curves: &[(f64, Vec<f64>)]) -> String {
    let (w, h, left, bottom, top, right) = (640.0, 400.0, 70.0, 50.0, 20.0, 120.0);
    let (lo, hi) = (-12.0_f64, 0.0_f64);
    let t_max = times.last().copied().unwrap_or(1.0);
    let x = |t: f64| left + (w - left - right) * t / t_max;
    let y = |d: f64| {
        let l = d.max(1e-300).log10().clamp(lo, hi);
        top + (h - top - bottom) * (hi - l) / (hi - lo)
    };
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    for e in (lo as i32..=hi as i32).step_by(2) {
        let yy = top + (h - top - bottom) * (hi - e as f64) / (hi - lo);
        svg.push_str(&format!(
            "<line x1=\"{left}\" y1=\"{yy:.1}\" x2=\"{:.1}\" y2=\"{yy:.1}\" stroke=\"#ddd\"/>\
             <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">1e{e}</text>\n",
            w - right,
            left - 6.0,
            yy + 4.0
        ));
    }
    for k in 0..=6 {
        let t = t_max * k as f64 / 6.0;
        svg.push_str(&format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{t:.2}</text>\n",
            x(t),
            h - bottom + 18.0
        ));
    }
    svg.push_str(&format!(
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">t (s)</text>\n\
         <text x=\"16\" y=\"{:.1}\" transform=\"rotate(-90 16 {:.1})\" text-anchor=\"middle\">max |θ − θ_ref| (rad)</text>\n",
        (left + w - right) / 2.0,
        h - 10.0,
        h / 2.0,
        h / 2.0
    ));
    let colours = ["#1f77b4", "#ff7f0e", "#d62728"];
    for (n, (g, d)) in curves.iter().enumerate() {
        let points: Vec<String> = times
            .iter()
            .zip(d)
            .map(|(t, v)| format!("{:.1},{:.1}", x(*t), y(*v)))
            .collect();
        let c = colours[n % colours.len()];
        svg.push_str(&format!(
            "<polyline fill=\"none\" stroke=\"{c}\" stroke-width=\"2\" points=\"{}\"/>\n\
             <text x=\"{:.1}\" y=\"{:.1}\" fill=\"{c}\">g = {g} m/s²</text>\n",
            points.join(" "),
            w - right + 8.0,
            top + 20.0 + 18.0 * n as f64
        ));
    }
    svg.push_str("</svg>\n");
    svg
}
