//! Simulate one step from a scenario file (initial state, moment schedule, options, body; TOML)
//! and write the trajectory CSV (one row per sample, header with units).
//!
//! `cargo run --release --example simulate_scenario -- SCENARIO.toml OUT.csv`
//! (`python -m gaitdyn scenario --out default.toml` writes the default scenario as a start.)

use gait_core::scenario::Scenario;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 {
        eprintln!("usage: simulate_scenario SCENARIO.toml OUT.csv");
        std::process::exit(2);
    }
    if let Err(e) = run(&args[1], &args[2]) {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}

fn run(scenario_path: &str, csv_path: &str) -> gait_core::Result<()> {
    let scenario = Scenario::from_toml_path(scenario_path)?;
    let model = scenario.model()?;
    let result = scenario.simulate()?;
    print!("{}", result.summary.event_table());
    result
        .trajectory
        .write_csv(csv_path, &model, &scenario.schedule, scenario.initial.s)?;
    println!(
        "wrote {} samples to {csv_path}",
        result.trajectory.samples.len()
    );
    Ok(())
}
