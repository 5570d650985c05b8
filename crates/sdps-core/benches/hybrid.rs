//! Cost of one evaluation of the coupled hybrid motor (tank + injector + grain +
//! chamber-pressure root + nozzle) at three points of a burn: ignition
//! (two-phase tank, Dyer injector), mid-burn, and after liquid runout (vapour).
//! Also: building the motor (tank fill and blowdown path), a whole static fire
//! (DOPRI5 to burnout), and the flight of examples/phoenix-hybrid.toml against
//! the same vehicle with constant thrust.
//! `cargo bench -p sdps-core --bench hybrid` runs it.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use sdps_core::case::Case;
use sdps_core::flight::FlightSetup;
use sdps_core::propulsion::grain::{self, GrainConfig};
use sdps_core::propulsion::{
    HybridMotor, HybridMotorConfig, InjectorConfig, InjectorModel, NozzleConfig, TankConfig, TankFill,
};
use sdps_core::reports::static_fire::{self, StaticFireOptions};

fn motor() -> HybridMotor {
    let preset = grain::paraffin_n2o();
    let at = std::f64::consts::PI * 0.0155f64.powi(2);
    HybridMotor::new(HybridMotorConfig {
        tank: TankConfig {
            volume_m3: 0.040,
            vapour_gamma: 1.3,
        },
        fill: TankFill::MassAtTemperature {
            n2o_mass_kg: 30.0,
            temperature_k: 288.15,
        },
        injector: InjectorConfig {
            model: InjectorModel::Dyer,
            discharge_coefficient: 0.66,
            area_m2: 24.0 * std::f64::consts::PI * 0.0008f64.powi(2),
        },
        grain: GrainConfig::with_preset(&preset, 1, 0.029, 0.075, 0.43),
        propellant: preset.combustion_table.to_string(),
        c_star_efficiency: 0.92,
        nozzle: NozzleConfig {
            throat_area_m2: at,
            exit_area_m2: 4.0 * at,
            divergence_half_angle_rad: 15f64.to_radians(),
        },
    })
    .unwrap()
}

fn bench(c: &mut Criterion) {
    let t0 = std::time::Instant::now();
    sdps_core::propulsion::injector::hem_table();
    println!("HEM table (once per process): {:?}", t0.elapsed());
    let m = motor();
    let y0 = m.initial_state();
    let runout = m.tank.runout;
    let mid = [
        0.5 * (y0[0] + runout.n2o_mass_kg),
        0.5 * (y0[1] + runout.internal_energy_j),
        0.05,
    ];
    let vapour = [0.8 * runout.n2o_mass_kg, 0.0, 0.07];
    c.bench_function("hybrid evaluate, ignition", |b| {
        b.iter(|| m.evaluate(0.0, black_box(&y0), black_box(101_325.0)).unwrap())
    });
    c.bench_function("hybrid evaluate, mid-burn", |b| {
        b.iter(|| m.evaluate(0.0, black_box(&mid), black_box(60_000.0)).unwrap())
    });
    c.bench_function("hybrid evaluate, vapour phase", |b| {
        b.iter(|| m.evaluate(0.0, black_box(&vapour), black_box(20_000.0)).unwrap())
    });
    c.bench_function("hybrid motor construction", |b| b.iter(motor));
    let opts = StaticFireOptions::default();
    let fire = static_fire::fire_hybrid(&m, "bench", &opts).unwrap();
    println!(
        "static fire: {} evaluations, burn {:.2} s",
        fire.summary.evaluations, fire.summary.burn_time_s
    );
    c.bench_function("hybrid static fire to burnout", |b| {
        b.iter(|| static_fire::fire_hybrid(&m, "bench", &opts).unwrap())
    });
    let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    for name in ["phoenix-hybrid.toml", "validation-vehicle.toml"] {
        let case = Case::from_path(&examples.join(name)).unwrap();
        let setup = FlightSetup::from_case(&case).unwrap();
        let flight = setup.run(false);
        println!("{name}: {} evaluations", flight.summary.evaluations);
        c.bench_function(&format!("flight {name}"), |b| b.iter(|| setup.run(false)));
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
