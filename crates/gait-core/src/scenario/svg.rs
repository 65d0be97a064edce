//! Hand-written SVG stick figures of the 7-segment model (no dependency).

use crate::onyshko_winter::{OnyshkoWinter, Phase, Point, Q};

/// One stick-figure frame: a label and the posture.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Caption, e.g. `"(b) RFF 13 %"`.
    pub label: String,
    /// Phase of the posture.
    pub phase: Phase,
    /// θ (rad).
    pub theta: Q,
    /// Phase 1 S (m).
    pub s: f64,
}

/// An SVG with the frames side by side (each at its own floor position), right side solid
/// red, left side dashed blue, HAT black; 1 m = `scale` px.
pub fn stick_figures(model: &OnyshkoWinter, frames: &[Frame], scale: f64) -> String {
    let mut body = String::new();
    let mut xmin = f64::INFINITY;
    let mut xmax = f64::NEG_INFINITY;
    let mut ymax: f64 = 1.7;
    let mut figs = Vec::new();
    for (k, fr) in frames.iter().enumerate() {
        let p = model.points(fr.phase, &fr.theta, fr.s);
        let offset = k as f64 * 0.9;
        let pt = |q: Point| {
            let v = p.get(q);
            (v.x + offset, v.y)
        };
        for q in Point::ALL {
            let (x, y) = pt(q);
            xmin = xmin.min(x);
            xmax = xmax.max(x);
            ymax = ymax.max(y);
        }
        figs.push((
            fr.label.clone(),
            offset,
            pt(Point::RightHeel),
            [
                (
                    vec![
                        pt(Point::RightHeel),
                        pt(Point::RightAnkle),
                        pt(Point::RightToe),
                        pt(Point::RightHeel),
                    ],
                    "#c0392b",
                    "",
                ),
                (
                    vec![
                        pt(Point::RightAnkle),
                        pt(Point::RightKnee),
                        pt(Point::RightHip),
                    ],
                    "#c0392b",
                    "",
                ),
                (
                    vec![
                        pt(Point::LeftHeel),
                        pt(Point::LeftAnkle),
                        pt(Point::LeftToe),
                        pt(Point::LeftHeel),
                    ],
                    "#2e6fb7",
                    "6,4",
                ),
                (
                    vec![
                        pt(Point::LeftAnkle),
                        pt(Point::LeftKnee),
                        pt(Point::LeftHip),
                    ],
                    "#2e6fb7",
                    "6,4",
                ),
                (vec![pt(Point::LeftHip), pt(Point::HatCg)], "#000", ""),
            ],
        ));
    }
    let (x0, x1) = (xmin - 0.2, xmax + 0.2);
    let w = (x1 - x0) * scale;
    let h = (ymax + 0.25) * scale;
    let tx = |x: f64| (x - x0) * scale;
    let ty = |y: f64| (ymax + 0.1 - y) * scale;
    for (label, offset, _heel, lines) in &figs {
        for (pts, colour, dash) in lines {
            let d: Vec<String> = pts
                .iter()
                .map(|(x, y)| format!("{:.1},{:.1}", tx(*x), ty(*y)))
                .collect();
            body.push_str(&format!(
                "  <polyline points=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"3\" stroke-linejoin=\"round\"{}/>\n",
                d.join(" "),
                if dash.is_empty() { String::new() } else { format!(" stroke-dasharray=\"{dash}\"") }
            ));
        }
        body.push_str(&format!(
            "  <text x=\"{:.1}\" y=\"{:.1}\" font-family=\"sans-serif\" font-size=\"14\" text-anchor=\"middle\">{}</text>\n",
            tx(offset + 0.1),
            h - 5.0,
            xml_escape(label)
        ));
    }
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\">\n  <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n  <line x1=\"0\" y1=\"{fy:.1}\" x2=\"{w:.0}\" y2=\"{fy:.1}\" stroke=\"#888\" stroke-width=\"1\"/>\n{body}</svg>\n",
        fy = ty(0.0)
    )
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
