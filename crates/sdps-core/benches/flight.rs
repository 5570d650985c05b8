//! Wall time of whole flights of the paper's validation vehicle
//! (examples/validation-vehicle*.toml) and of the hybrid example
//! (examples/phoenix-hybrid.toml): ballistic, with the parachute descent, and
//! hybrid; with the history recorded (as `sdps run` does) and without (as a
//! Monte Carlo sample does). Each flight is flown with the default integrator
//! (ROS34PW2 at rtol 1e-6, atol 1e-4, max_step_s 10 s) and with the former
//! default (DOPRI5 at rtol 1e-8, atol 1e-6, max_step_s 1 s) in the same run,
//! so the ratio is measured on the same machine load. Prints the steps and
//! evaluations of each.

use criterion::{criterion_group, criterion_main, Criterion};
use sdps_core::case::Case;
use sdps_core::flight::FlightSetup;
use sdps_core::integrate::IntegratorKind;
use std::path::PathBuf;

fn setup(file: &str, former_default: bool) -> FlightSetup {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(file);
    let mut case = Case::from_path(&path).unwrap();
    if former_default {
        let s = &mut case.simulation;
        s.integrator = IntegratorKind::Dopri45;
        s.rtol = 1e-8;
        s.atol = 1e-6;
        s.max_step_s = 1.0;
    }
    FlightSetup::from_case(&case).unwrap()
}

/// CPU time of this thread, ns (/proc/thread-self/schedstat, first field): on
/// a shared machine the wall time grows with the other processes' load, the
/// CPU time hardly.
fn thread_cpu_ns() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

/// CPU milliseconds per flight over `n` flights.
fn cpu_ms_per_flight(s: &FlightSetup, record: bool, n: u32) -> Option<f64> {
    let start = thread_cpu_ns()?;
    for _ in 0..n {
        criterion::black_box(s.run(record));
    }
    Some((thread_cpu_ns()? - start) / f64::from(n) / 1e6)
}

fn bench(c: &mut Criterion) {
    for (name, file) in [
        ("ballistic", "validation-vehicle.toml"),
        ("parachute", "validation-vehicle-parachute.toml"),
        ("hybrid", "phoenix-hybrid.toml"),
    ] {
        for (label, former) in [("ros34pw2", false), ("dopri45_former_default", true)] {
            let s = setup(file, former);
            let f = s.run(false);
            println!(
                "{name} {label}: apogee {:.3} m, {} steps, {} evaluations, {}",
                f.summary.apogee_agl_m.unwrap_or(f64::NAN),
                f.summary.steps,
                f.summary.evaluations,
                f.summary.end_reason
            );
            let ms = |record| cpu_ms_per_flight(&s, record, 30).map_or("n/a".to_string(), |v| format!("{v:.3} ms"));
            println!(
                "  CPU time per flight: {} without the history, {} with it",
                ms(false),
                ms(true)
            );
            c.bench_function(&format!("flight_{name}_{label}_no_history"), |b| {
                b.iter(|| s.run(false))
            });
            c.bench_function(&format!("flight_{name}_{label}_with_history"), |b| {
                b.iter(|| s.run(true))
            });
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
