//! `accelerations` per phase, N times at seeded states near the walking posture (the states
//! of the `onyshko_winter/accelerations` bench), for instruction-count profiles:
//!
//! ```text
//! cargo build --release --example profile_accelerations
//! valgrind --tool=callgrind target/release/examples/profile_accelerations 10000
//! callgrind_annotate --inclusive=yes callgrind.out.<pid> | grep accelerations
//! ```
use gait_core::onyshko_winter::fixtures::{double_support_s, SplitMix};
use gait_core::onyshko_winter::{OnyshkoWinter, Phase};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: usize = std::env::args().nth(1).map_or(Ok(10_000), |s| s.parse())?;
    let model = OnyshkoWinter::table_a1();
    let (_, s) = double_support_s(&model);
    for phase in Phase::ALL {
        let mut rng = SplitMix(42);
        let inputs: Vec<_> = (0..n)
            .map(|_| {
                let (q, qd) = rng.state(0.2, 2.0);
                (q, qd, rng.moments(50.0))
            })
            .collect();
        let mut checksum = 0.0;
        for (q, qd, m) in &inputs {
            let qdd = std::hint::black_box(model.accelerations(phase, q, qd, m, s))?;
            checksum += qdd.sum();
        }
        println!("phase {}: checksum {checksum:.6e}", phase.number());
    }
    Ok(())
}
