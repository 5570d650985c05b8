//! Where a Monte Carlo sample's time goes: drawing its values, making its case
//! (the base case's value tree with the values set, deserialised and checked),
//! building the models (`FlightSetup::from_case`: tables, motor, mass
//! primitives), the flight without a history, and the per-flight table; then
//! whole samples (`Plan::run_sample`) and a 100-sample batch on 1 and 2 threads.
//! The case is examples/validation-vehicle.toml with 10 % sd on the four
//! aerodynamic coefficient families (as scripts/bench_montecarlo.py).
//! `cargo bench -p sdps-core --bench montecarlo`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use sdps_core::case::Case;
use sdps_core::flight::FlightSetup;
use sdps_core::montecarlo::{table, Plan};
use std::path::PathBuf;

fn plan(file: &str) -> Plan {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let vary: String = ["cd", "cn", "cm", "damping"]
        .iter()
        .map(|k| {
            format!("\n[[montecarlo.vary]]\nkey = \"aerodynamics.scale.{k}\"\ndist = \"normal\"\nrelative_sd = 0.10\n")
        })
        .collect();
    let text = std::fs::read_to_string(dir.join(file)).unwrap() + "\n[montecarlo]\nseed = 1\nsamples = 500\n" + &vary;
    let case = Case::from_toml_str(&text, &dir).unwrap();
    Plan::monte_carlo(&case, None, None).unwrap()
}

fn bench(c: &mut Criterion) {
    for (name, file) in [
        ("ballistic", "validation-vehicle.toml"),
        ("hybrid", "phoenix-hybrid.toml"),
    ] {
        let p = plan(file);
        let draw = p.draw(7);
        let case = p.case_for(&draw).unwrap();
        let setup = FlightSetup::from_case(&case).unwrap();
        c.bench_function(&format!("mc_{name}_draw"), |b| b.iter(|| p.draw(black_box(7))));
        c.bench_function(&format!("mc_{name}_case"), |b| {
            b.iter(|| p.case_for(black_box(&draw)).unwrap())
        });
        c.bench_function(&format!("mc_{name}_build"), |b| {
            b.iter(|| FlightSetup::from_case(black_box(&case)).unwrap())
        });
        c.bench_function(&format!("mc_{name}_flight"), |b| b.iter(|| setup.run(false)));
        c.bench_function(&format!("mc_{name}_sample"), |b| b.iter(|| p.run_sample(black_box(7))));
        let results = p.run(&(0..500).collect::<Vec<u64>>(), 2).unwrap();
        c.bench_function(&format!("mc_{name}_table_500"), |b| {
            b.iter(|| table(&p, black_box(&results)))
        });
    }
    let p = plan("validation-vehicle.toml");
    let indices: Vec<u64> = (0..100).collect();
    let mut group = c.benchmark_group("mc_ballistic_100");
    group.sample_size(10);
    for threads in [1, 2] {
        group.bench_function(format!("{threads}_threads"), |b| {
            b.iter(|| p.run(&indices, threads).unwrap())
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
