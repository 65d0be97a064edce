//! Whole-body ground reactions of the nine-segment model over Winter's stride
//! (`hu::winter_stride`): plausibility against body weight and Winter's force plate.
//!
//! Independent witnesses: Winter's force plate (A.5, and the same plate half a stride away
//! for the left foot) — the model never sees it in single support; and momentum balance over
//! a periodic stride, ∫ F_y dt = W T.

use gait_core::hu::winter_stride::{
    vertical_impulse, DoubleSupportSplit, Side, StrideFrame, WinterStride, GRAVITY,
};
use gait_core::hu::{fixtures, RawModel};

fn stride() -> WinterStride {
    fixtures::winter_stride().unwrap()
}

/// Single-support frames at least 4 frames (57 ms) from a change of stance foot.
fn mid_single_support(f: &StrideFrame) -> bool {
    !f.double_support && ((40..=58).contains(&f.frame) || (74..=93).contains(&f.frame))
}

/// Tolerances (measured values printed):
/// * the stride's vertical impulse within 25 % of W T (measured −18 %; Winter's own plates,
///   summed with the half-stride symmetry, give −4 %): the shortfall is the chain's vertical
///   momentum jumping where it is re-rooted on the other toe (module docs of
///   `hu::winter_stride`), a misfit of the rigid pinned chain to the marker data, not of the
///   dynamics;
/// * the largest vertical force of each single support between 0.9 and 1.4 W (measured ≈ 1.0);
/// * mid single support (≥ 4 frames from a root change): every value within [0.6, 1.4] W and
///   RMS within 0.25 W of the force plate (measured 0.13 W).
#[test]
fn whole_body_vertical_grf_is_plausible() {
    let s = stride();
    let w = s.body.total_mass() * GRAVITY;
    let frames = s.ground_reactions(DoubleSupportSplit::Measured).unwrap();
    assert_eq!(frames.len(), 70);
    let period = frames.last().unwrap().t;
    let impulse = vertical_impulse(&frames, StrideFrame::total);
    let plates = vertical_impulse(&frames, |f| f.measured_right + f.measured_left);
    println!(
        "W = {w:.1} N, T = {period:.4} s: ∫F_y dt = {impulse:.1} N·s ({:+.1} % of W T = {:.1}); \
         plates {plates:.1} N·s ({:+.1} %)",
        100.0 * (impulse / (w * period) - 1.0),
        w * period,
        100.0 * (plates / (w * period) - 1.0)
    );
    assert!((impulse / (w * period) - 1.0).abs() < 0.25);

    for side in [Side::Right, Side::Left] {
        let peak = frames
            .iter()
            .filter(|f| !f.double_support && f.stance == side)
            .map(|f| f.total().y / w)
            .fold(f64::MIN, f64::max);
        println!("{side:?} single support: largest F_y = {peak:.3} W");
        assert!((0.9..=1.4).contains(&peak), "{side:?}: {peak}");
    }
    let mid: Vec<&StrideFrame> = frames.iter().filter(|f| mid_single_support(f)).collect();
    let mut sq = 0.0;
    for f in &mid {
        let model = f.total().y / w;
        let plate = (f.measured_right.y + f.measured_left.y) / w;
        sq += (model - plate).powi(2);
        assert!((0.6..=1.4).contains(&model), "frame {}: {model}", f.frame);
    }
    let rms = (sq / mid.len() as f64).sqrt();
    println!(
        "mid single support ({} frames): RMS |model − plate| = {rms:.3} W",
        mid.len()
    );
    assert!(rms < 0.25, "{rms}");
}

/// The bookkeeping is exact: in single support the swing heel carries nothing and the stance
/// toe everything Newton's law needs; in double support with the measured split the swing
/// heel carries exactly its plate reading and the two feet together what the whole body
/// needs (`RawModel::total_ground_force`, computed independently from eq. (5)); the friction
/// split obeys its ratios.
#[test]
fn stride_bookkeeping_is_exact() {
    let s = stride();
    let w = s.body.total_mass() * GRAVITY;
    let measured = s.ground_reactions(DoubleSupportSplit::Measured).unwrap();
    let friction = s
        .ground_reactions(DoubleSupportSplit::Friction {
            toe: 0.2,
            heel: -0.2,
        })
        .unwrap();
    let model = RawModel::new(&s.body, GRAVITY).unwrap();
    assert!(model.body().total_mass() > 56.6 && model.body().total_mass() < 56.8);
    for (m, fr) in measured.iter().zip(&friction) {
        assert!(m.total().iter().all(|v| v.is_finite()) && m.tau.iter().all(|v| v.is_finite()));
        // The total is the same whatever the split.
        assert!((m.total() - fr.total()).amax() < 1e-9 * w);
        let (heel, toe, heel_plate) = match m.stance {
            Side::Right => (m.left, m.right, m.measured_left),
            Side::Left => (m.right, m.left, m.measured_right),
        };
        if m.double_support {
            assert!((heel - heel_plate).amax() < 1e-9 * w, "frame {}", m.frame);
            let (fh, ft) = match fr.stance {
                Side::Right => (fr.left, fr.right),
                Side::Left => (fr.right, fr.left),
            };
            assert!((fh.x + 0.2 * fh.y).abs() < 1e-9 * w);
            assert!((ft.x - 0.2 * ft.y).abs() < 1e-9 * w);
        } else {
            assert_eq!(heel.norm(), 0.0);
            assert!(toe.norm() > 0.0);
        }
    }
}
