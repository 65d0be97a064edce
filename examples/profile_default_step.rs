//! The shipped default step, N times, for instruction-count profiles (valgrind has no use for
//! criterion's timing loop):
//!
//! ```text
//! cargo build --release --example profile_default_step
//! valgrind --tool=callgrind target/release/examples/profile_default_step 2 [dopri]
//! callgrind_annotate --inclusive=yes callgrind.out.<pid>
//! ```
//!
//! RK4 at h = 1e-4 by default, DOPRI5 at rtol 1e-8 with `dopri` (the benches' settings).
use gait_core::simulate::{simulate, IntegratorChoice, Recording, SimOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).map_or(Ok(3), |s| s.parse())?;
    let integrator = if args.get(2).is_some_and(|s| s == "dopri") {
        IntegratorChoice::Dopri5 {
            rtol: 1e-8,
            atol: 1e-10,
            h_max: 5e-3,
        }
    } else {
        IntegratorChoice::Rk4 { h: 1e-4 }
    };
    let sc = gait_core::scenario::Scenario::normal_walking()?;
    let model = sc.model()?;
    let options = SimOptions {
        integrator,
        recording: Recording::None,
        ..sc.options
    };
    for _ in 0..n {
        let r = simulate(&model, &sc.schedule, &sc.initial, &options)?;
        std::hint::black_box(&r);
    }
    let r = simulate(&model, &sc.schedule, &sc.initial, &options)?;
    println!(
        "{} in {:.6} s, {} right-hand sides",
        r.summary.status.name(),
        r.summary.step_time,
        r.summary.n_rhs
    );
    Ok(())
}
