//! Ground reaction forces of the nine-segment model over Winter's stride (whole-body inverse
//! dynamics, `hu::winter_stride`), against Winter's force plate, as an SVG plot.
//!
//! `cargo run --release --example hu_winter_grf -- OUT.svg`
//!
//! Top: vertical force, bottom: horizontal force, in body weights, against % of the stride
//! (right heel contact to right heel contact). Solid: the model (right foot red, left blue,
//! total black); dotted: Winter's plate (right foot, and the same plate half a stride later
//! for the left). Double support uses the measured split; grey bands mark it.

use std::fmt::Write as _;

use gait_core::hu::fixtures;
use gait_core::hu::winter_stride::{DoubleSupportSplit, StrideFrame, GRAVITY};

const WIDTH: f64 = 720.0;
const PANEL: f64 = 260.0;
const LEFT: f64 = 60.0;
const TOP: f64 = 30.0;

struct Panel {
    y0: f64,
    lo: f64,
    hi: f64,
}

impl Panel {
    fn x(&self, percent: f64) -> f64 {
        LEFT + (WIDTH - LEFT - 20.0) * percent / 100.0
    }
    fn y(&self, v: f64) -> f64 {
        self.y0 + PANEL * (self.hi - v) / (self.hi - self.lo)
    }
    fn polyline(
        &self,
        frames: &[StrideFrame],
        f: impl Fn(&StrideFrame) -> f64,
        style: &str,
    ) -> String {
        let pts: Vec<String> = frames
            .iter()
            .map(|fr| format!("{:.1},{:.1}", self.x(fr.percent), self.y(f(fr))))
            .collect();
        format!(
            "<polyline fill=\"none\" {style} points=\"{}\"/>\n",
            pts.join(" ")
        )
    }
    fn axes(&self, label: &str, ticks: &[f64], frames: &[StrideFrame]) -> String {
        let mut s = String::new();
        // Double-support bands.
        let mut k = 0;
        while k < frames.len() {
            if frames[k].double_support {
                let start = k;
                while k + 1 < frames.len() && frames[k + 1].double_support {
                    k += 1;
                }
                let (a, b) = (self.x(frames[start].percent), self.x(frames[k].percent));
                let _ = writeln!(
                    s,
                    "<rect x=\"{a:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{PANEL}\" fill=\"#eee\"/>",
                    self.y0,
                    (b - a).max(1.0)
                );
            }
            k += 1;
        }
        for &t in ticks {
            let y = self.y(t);
            let _ = writeln!(
                s,
                "<line x1=\"{LEFT}\" x2=\"{:.1}\" y1=\"{y:.1}\" y2=\"{y:.1}\" stroke=\"#ccc\"/>\
                 <text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"end\">{t}</text>",
                WIDTH - 20.0,
                LEFT - 6.0,
                y + 4.0
            );
        }
        for p in [0.0, 20.0, 40.0, 60.0, 80.0, 100.0] {
            let x = self.x(p);
            let _ = writeln!(
                s,
                "<text x=\"{x:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"middle\">{p:.0} %</text>",
                self.y0 + PANEL + 14.0
            );
        }
        let _ = writeln!(
            s,
            "<rect x=\"{LEFT}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{PANEL}\" fill=\"none\" stroke=\"#333\"/>\
             <text x=\"{LEFT}\" y=\"{:.1}\" font-size=\"13\">{label}</text>",
            self.y0,
            WIDTH - LEFT - 20.0,
            self.y0 - 8.0
        );
        s
    }
}

fn main() -> gait_core::Result<()> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "hu_winter_grf.svg".to_string());
    let stride = fixtures::winter_stride()?;
    let w = stride.body.total_mass() * GRAVITY;
    let frames = stride.ground_reactions(DoubleSupportSplit::Measured)?;
    let vertical = Panel {
        y0: TOP,
        lo: -0.2,
        hi: 1.8,
    };
    let horizontal = Panel {
        y0: TOP + PANEL + 50.0,
        lo: -1.0,
        hi: 1.0,
    };
    let height = horizontal.y0 + PANEL + 60.0;
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"{height}\" \
         font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    let red = "#c0392b";
    let blue = "#2e6db4";
    for (panel, comp, label, ticks) in [
        (
            &vertical,
            1usize,
            "vertical ground reaction / body weight",
            &[0.0, 0.5, 1.0, 1.5][..],
        ),
        (
            &horizontal,
            0usize,
            "horizontal ground reaction / body weight",
            &[-1.0, -0.5, 0.0, 0.5, 1.0][..],
        ),
    ] {
        svg += &panel.axes(label, ticks, &frames);
        svg += &panel.polyline(
            &frames,
            |f| f.measured_right[comp] / w,
            &format!("stroke=\"{red}\" stroke-width=\"1.5\" stroke-dasharray=\"2 3\""),
        );
        svg += &panel.polyline(
            &frames,
            |f| f.measured_left[comp] / w,
            &format!("stroke=\"{blue}\" stroke-width=\"1.5\" stroke-dasharray=\"2 3\""),
        );
        svg += &panel.polyline(
            &frames,
            |f| f.right[comp] / w,
            &format!("stroke=\"{red}\" stroke-width=\"2\""),
        );
        svg += &panel.polyline(
            &frames,
            |f| f.left[comp] / w,
            &format!("stroke=\"{blue}\" stroke-width=\"2\""),
        );
        svg += &panel.polyline(
            &frames,
            |f| f.total()[comp] / w,
            "stroke=\"black\" stroke-width=\"1.2\"",
        );
    }
    let _ = writeln!(
        svg,
        "<text x=\"{LEFT}\" y=\"{:.1}\" font-size=\"11\">solid: nine-segment model (right red, left blue, total black); \
         dotted: Winter's force plate (left = right half a stride later); grey: double support</text>\n</svg>",
        height - 14.0
    );
    std::fs::write(&out, svg).map_err(|source| gait_core::GaitError::Io {
        path: out.clone(),
        source,
    })?;
    println!(
        "{:>5} {:>7} {:>8} {:>8} {:>8}",
        "frame", "%", "Fy/W", "plate", "Fx/W"
    );
    for f in frames.iter().step_by(5) {
        println!(
            "{:>5} {:>7.1} {:>8.3} {:>8.3} {:>8.3}",
            f.frame,
            f.percent,
            f.total().y / w,
            (f.measured_right.y + f.measured_left.y) / w,
            f.total().x / w
        );
    }
    println!("wrote {out}");
    Ok(())
}
