//! Cost of the hot path: one right-hand-side evaluation and one RK4 step of
//! the 6-DOF equations for a representative rocket (Mach-table aerodynamics
//! with a centre of pressure and damping, J2 gravity on the rotating WGS 84
//! Earth, US 1976 atmosphere, constant wind, constant-thrust motor with a
//! draining propellant mass). `make bench` runs it.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use sdps_core::aero::{CoefficientScale, MachTable, TableAero};
use sdps_core::dynamics::eom::{DynamicsOptions, Environment, SixDof};
use sdps_core::dynamics::models::{AeroModel, MassModel, Propulsion};
use sdps_core::dynamics::state::RigidBodyState;
use sdps_core::dynamics::EarthFrame;
use sdps_core::env::earth::Geodetic;
use sdps_core::env::{Atmosphere, Gravity, GravityModel, Wind};
use sdps_core::flight::motor::{BurnPhase, CurveMotor};
use sdps_core::integrate::{Integrator, IntegratorKind, IntegratorSettings, OdeSystem};
use sdps_core::propulsion::curve::ThrustCurve;
use sdps_core::vehicle::{MassProperties, PropellantPart, VehicleMass};
use std::path::Path;

/// CPU time of this thread, ns (/proc/thread-self/schedstat, first field):
/// unlike the wall time it does not grow when other processes share the cores.
fn thread_cpu_ns() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

/// CPU time per call of `f`, ns, over `n` calls (None off Linux).
fn cpu_ns_per_call(n: u32, mut f: impl FnMut()) -> Option<f64> {
    let start = thread_cpu_ns()?;
    for _ in 0..n {
        f();
    }
    Some((thread_cpu_ns()? - start) / f64::from(n))
}

const TABLE: &str = "mach,cd,cn_alpha_per_rad,cp_station_m,cmq\n\
0.0,0.45,10.0,2.90,-40\n0.5,0.44,10.1,2.91,-40\n0.8,0.46,10.4,2.92,-41\n0.95,0.55,11.0,2.95,-42\n\
1.05,0.68,11.2,2.97,-43\n1.2,0.62,10.5,2.93,-42\n1.5,0.55,9.6,2.88,-40\n2.0,0.47,8.4,2.82,-37\n3.0,0.38,7.0,2.75,-33\n";

fn bench(c: &mut Criterion) {
    let env = Environment {
        atmosphere: Atmosphere::default(),
        wind: Wind::constant(10.0, 270.0).unwrap(),
        gravity: Gravity::wgs84(GravityModel::J2),
        earth: EarthFrame::wgs84_rotating(),
    };
    let aero = TableAero {
        table: MachTable::from_csv_str(Path::new("bench.csv"), TABLE).unwrap(),
        reference_area_m2: 0.0314,
        reference_length_m: Vector3::repeat(0.2),
        cn_alpha_default_per_rad: 0.0,
        cp_station_default_m: None,
        damping_default_per_rad: Vector3::zeros(),
        scale: CoefficientScale::default(),
        damping_reference: None,
    };
    let motor = CurveMotor {
        curve: ThrustCurve::constant(2500.0, 25.0, 36.0).unwrap(),
        ignition_time_s: 0.0,
        propellant_mass_kg: 36.0,
        nozzle_exit_body_m: Vector3::new(-4.0, 0.0, 0.0),
        thrust_direction_body: Vector3::x(),
        thrust_scale: 1.0,
        cutoff_s: f64::INFINITY,
        nominal_thrust_n: 2500.0,
        phase: BurnPhase::Burning,
    };
    let mass = VehicleMass {
        dry: MassProperties::new(
            36.0,
            Vector3::new(-2.2, 0.0, 0.0),
            Matrix3::from_diagonal(&Vector3::new(0.25, 45.0, 45.0)),
        ),
        parts: vec![PropellantPart::Point { station_m: 2.6 }],
        oxidizer_mass_kg: 0.0,
        fuel_mass_kg: 0.0,
    };
    let mut sys = SixDof {
        env: &env,
        mass: &mass,
        aero: &aero,
        propulsion: &motor,
        options: DynamicsOptions::default(),
        last_evaluation: None,
    };
    // In flight at 3 km, 300 m/s, a few degrees off the wind.
    let pad = Geodetic {
        latitude_deg: -34.5833,
        longitude_deg: 20.3167,
        altitude_m: 3000.0,
    };
    let (r, v) = env
        .earth
        .inertial_from_local(10.0, &pad, &Vector3::new(-20.0, 5.0, -300.0));
    let y0 = RigidBodyState {
        position_inertial_m: r,
        velocity_inertial_m_s: v,
        q_body_to_inertial: UnitQuaternion::from_euler_angles(0.1, -1.2, 0.3),
        omega_body_rad_s: Vector3::new(0.1, 0.05, -0.02),
        extra: vec![],
    }
    .to_vec();

    let mut dy = vec![0.0; y0.len()];
    c.bench_function("rhs_evaluation", |b| {
        b.iter(|| {
            sys.derivative(black_box(10.0), black_box(&y0), &mut dy).unwrap();
            black_box(&dy);
        })
    });

    let mut integ = Integrator::new(
        IntegratorKind::Rk4,
        y0.len(),
        IntegratorSettings {
            step_s: 0.01,
            ..Default::default()
        },
    )
    .unwrap();
    let mut y = y0.clone();
    let mut t = 10.0;
    // Steady stepping as in a flight: each step reuses the previous step's end
    // derivative as its first stage, so a step costs 4 evaluations.
    c.bench_function("rk4_step", |b| {
        b.iter(|| {
            if t > 19.0 {
                y.copy_from_slice(&y0);
                t = 10.0;
                integ.reset();
            }
            integ.step(&mut sys, &mut t, &mut y, 1e9).unwrap();
            black_box(&y);
        })
    });
    println!(
        "evaluations per RK4 step: {:.3}",
        integ.evaluations() as f64 / integ.accepted_steps() as f64
    );

    // The same on the thread's CPU clock, and the parts of one evaluation.
    let n = 400_000;
    let cpu = |name: &str, ns: Option<f64>| match ns {
        Some(ns) => println!("CPU time per call, {name}: {ns:.0} ns"),
        None => println!("CPU time per call, {name}: not available"),
    };
    cpu(
        "rhs_evaluation",
        cpu_ns_per_call(n, || {
            sys.derivative(black_box(10.0), black_box(&y0), &mut dy).unwrap();
        }),
    );
    cpu(
        "rk4_step",
        cpu_ns_per_call(n, || {
            if t > 19.0 {
                y.copy_from_slice(&y0);
                t = 10.0;
                integ.reset();
            }
            integ.step(&mut sys, &mut t, &mut y, 1e9).unwrap();
        }),
    );
    let r = Vector3::new(y0[0], y0[1], y0[2]);
    let v = Vector3::new(y0[3], y0[4], y0[5]);
    cpu(
        "earth frame (local)",
        cpu_ns_per_call(n, || {
            black_box(env.earth.local(black_box(10.0), &r, &v));
        }),
    );
    let local = env.earth.local(10.0, &r, &v);
    cpu(
        "atmosphere",
        cpu_ns_per_call(n, || {
            black_box(env.atmosphere.at_unchecked(black_box(local.altitude_m)));
        }),
    );
    cpu(
        "gravitation",
        cpu_ns_per_call(n, || {
            black_box(env.earth.gravitation_inertial(&env.gravity, 10.0, black_box(&local)));
        }),
    );
    let e = sys.evaluate(10.0, &y0, None);
    let input = sdps_core::dynamics::models::AeroInput {
        mach: e.mach,
        airflow_body: e.airflow_body,
        airspeed_m_s: e.airspeed_m_s,
        dynamic_pressure_pa: e.dynamic_pressure_pa,
        density_kg_m3: e.air.density_kg_m3,
        viscosity_pa_s: e.air.viscosity_pa_s,
        altitude_m: local.altitude_m,
        omega_body_rad_s: e.omega_body_rad_s,
        cg_body_m: e.mass.cg_body_m,
        thrust_fraction: e.propulsion.thrust_fraction,
    };
    cpu(
        "aerodynamics",
        cpu_ns_per_call(n, || {
            black_box(aero.evaluate(black_box(&input)));
        }),
    );
    let mut d_extra = [0.0; 4];
    cpu(
        "propulsion",
        cpu_ns_per_call(n, || {
            black_box(motor.evaluate(black_box(10.0), &[], 70_000.0, &mut d_extra[..0]));
        }),
    );
    cpu(
        "mass",
        cpu_ns_per_call(n, || {
            black_box(mass.mass_at(black_box(10.0), &[], &e.propulsion));
        }),
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
