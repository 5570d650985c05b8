//! Wall time of whole flights of the paper's validation vehicle
//! (examples/validation-vehicle*.toml): ballistic, and with the parachute
//! descent; with the history recorded (as `sdps run` does) and without (as a
//! Monte Carlo sample does). Prints the steps and evaluations of each flight.

use criterion::{criterion_group, criterion_main, Criterion};
use sdps_core::case::Case;
use sdps_core::flight::FlightSetup;
use std::path::PathBuf;

fn setup(file: &str) -> FlightSetup {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(file);
    FlightSetup::from_case(&Case::from_path(&path).unwrap()).unwrap()
}

fn bench(c: &mut Criterion) {
    for (name, file) in [
        ("ballistic", "validation-vehicle.toml"),
        ("parachute", "validation-vehicle-parachute.toml"),
    ] {
        let s = setup(file);
        let f = s.run(false);
        println!(
            "{name}: apogee {:.1} m, {} steps, {} evaluations, {}",
            f.summary.apogee_agl_m.unwrap_or(f64::NAN),
            f.summary.steps,
            f.summary.evaluations,
            f.summary.end_reason
        );
        c.bench_function(&format!("flight_{name}_no_history"), |b| b.iter(|| s.run(false)));
        c.bench_function(&format!("flight_{name}_with_history"), |b| b.iter(|| s.run(true)));
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
