//! Staged flights against closed forms: a two-stage vehicle flown vertically
//! with its aerodynamic forces scaled to zero on a flat Earth with constant
//! gravity (a vacuum), so that after the separation each body is a free
//! particle: z_k(t) = z_k0 + w_k (t - t_s) - g (t - t_s)^2 / 2.
//!
//! - At the separation the total momentum is conserved (to round-off), and a
//!   separation impulse J changes the bodies' speeds by +J/m_u and -J/m_d.
//! - Each body's apogee is z_k0 + w_k^2 / (2 g), at t_s + w_k / g (to the
//!   integrator's tolerance).
//! - The parts' masses add up to the stack's.

use std::path::Path;

use sdps_core::build;
use sdps_core::case::Case;
use sdps_core::flight::Flight;

const G: f64 = 9.80665;

fn case(impulse_n_s: f64, extra: &str) -> Case {
    Case::from_toml_str(&case_text(impulse_n_s, extra), Path::new(".")).unwrap()
}

fn case_text(impulse_n_s: f64, extra: &str) -> String {
    format!(
        r#"
name = "two stages in a vacuum"
[launch]
latitude_deg = 0.0
longitude_deg = 0.0
[launch.rail]
length_m = 2.0
elevation_deg = 90.0
[environment]
earth = "flat"
gravity = "constant"
[vehicle]
reference_diameter_m = 0.1
[[vehicle.components]]
name = "nose"
shape = "tangent_ogive"
length_m = 0.4
outer_diameter_m = 0.1
wall_m = 0.003
material = "fiberglass"
[[vehicle.components]]
name = "upper_body"
shape = "tube"
position_m = 0.4
length_m = 0.8
outer_diameter_m = 0.1
wall_m = 0.002
material = "fiberglass"
[[vehicle.components]]
name = "payload"
shape = "point_mass"
position_m = 0.6
mass_kg = 1.0
[[vehicle.components]]
name = "booster_body"
shape = "tube"
position_m = 1.2
length_m = 0.8
outer_diameter_m = 0.1
wall_m = 0.002
material = "fiberglass"
stage = "booster"
[[vehicle.components]]
name = "booster_fins"
shape = "trapezoidal_fins"
position_m = 1.8
count = 4
root_chord_m = 0.2
tip_chord_m = 0.1
span_m = 0.1
sweep_m = 0.1
thickness_m = 0.004
material = "fiberglass"
stage = "booster"
[aerodynamics.scale]
cd = 0.0
cn = 0.0
cm = 0.0
damping = 0.0
{extra}
[[stages]]
name = "booster"
[stages.motor]
kind = "constant_thrust"
thrust_n = 400.0
burn_time_s = 2.0
propellant_mass_kg = 0.4
propellant_cg_station_m = 1.6
[stages.separation]
trigger = "burnout"
delay_s = 1.0
impulse_n_s = {impulse_n_s}
[simulation]
rtol = 1e-10
atol = 1e-8
max_time_s = 300.0
output_step_s = 0.05
"#
    )
}

fn value(f: &Flight, row: usize, name: &str) -> f64 {
    f.history.column(name)[row]
}

/// The row of `f` at time t (an event row, or the first output row there).
fn row_at(f: &Flight, t: f64) -> usize {
    f.history
        .rows()
        .iter()
        .position(|r| (r[0] - t).abs() < 1e-9)
        .expect("a row at the time")
}

#[test]
fn separation_conserves_momentum_and_each_body_flies_its_own_parabola() {
    for impulse in [0.0, 20.0] {
        let c = case(impulse, "");
        let flight = build::simulate(&c).unwrap();
        assert_eq!(flight.bodies.len(), 1);
        let booster = &flight.bodies[0];
        assert_eq!(booster.summary.name, "booster");
        let t_s = flight
            .events
            .iter()
            .find(|e| e.name == "separation_booster")
            .expect("separated")
            .time_s;
        assert!((t_s - 3.0).abs() < 1e-9, "burnout at 2 s + 1 s: {t_s}");
        // The stack's row at t_s (the event row), the upper's first row after it and the booster's first.
        let i = row_at(&flight, t_s);
        let (m, w) = (value(&flight, i, "mass_kg"), -value(&flight, i, "v_down_m_s"));
        let (mu, wu) = (value(&flight, i + 1, "mass_kg"), -value(&flight, i + 1, "v_down_m_s"));
        let tu = value(&flight, i + 1, "time_s");
        let (md, wd) = (value(booster, 0, "mass_kg"), -value(booster, 0, "v_down_m_s"));
        assert!((value(booster, 0, "time_s") - t_s).abs() < 1e-12);
        // Masses: the parts' mass models add up to the stack's (the same components and propellant).
        assert!(((mu + md) - m).abs() < 1e-9 * m, "{mu} + {md} vs {m}");
        // Momentum at the separation: the upper's speed moved back to t_s by gravity alone.
        let wu0 = wu + G * (tu - t_s);
        assert!((mu * wu0 + md * wd - m * w).abs() < 1e-7 * m * w, "momentum");
        assert!(
            (wu0 - (w + impulse / mu)).abs() < 1e-7,
            "upper speed {wu0} vs {w} + J/m_u"
        );
        assert!((wd - (w - impulse / md)).abs() < 1e-9, "booster speed {wd}");
        // Apogees: the free particle's, from each body's own CG height at t_s.
        let z_stack = value(&flight, i, "altitude_agl_m");
        let cg = value(&flight, i, "cg_station_m");
        let (cg_u, cg_d) = (value(&flight, i + 1, "cg_station_m"), value(booster, 0, "cg_station_m"));
        let (zu, zd) = (z_stack - (cg_u - cg), z_stack - (cg_d - cg));
        assert!((value(booster, 0, "altitude_agl_m") - zd).abs() < 1e-9);
        let apogee = |z0: f64, w0: f64| z0 + w0 * w0 / (2.0 * G);
        let (au, ad) = (
            flight.summary.apogee_agl_m.unwrap(),
            booster.summary.apogee_agl_m.unwrap(),
        );
        // 1e-6 relative: the integrator's tolerance (rtol 1e-10) over a 100 s coast.
        assert!(
            (au - apogee(zu, wu0)).abs() < 1e-6 * au,
            "upper apogee {au} vs {}",
            apogee(zu, wu0)
        );
        assert!(
            (ad - apogee(zd, wd)).abs() < 1e-6 * ad,
            "booster apogee {ad} vs {}",
            apogee(zd, wd)
        );
        let t_apogee = booster.summary.apogee_time_s.unwrap();
        assert!((t_apogee - (t_s + wd / G)).abs() < 1e-5, "{t_apogee}");
        // Both land on their own: the booster's flight ends at the ground too.
        assert_eq!(booster.summary.end_reason, "ground impact");
        assert_eq!(flight.summary.end_reason, "ground impact");
    }
}

#[test]
fn an_upper_motor_lit_after_separation_burns_from_then() {
    // The upper stage's motor lit 0.5 s after the separation: the events say so, and its thrust
    // adds I / m to the upper's speed (a vacuum: no drag) against the unpowered flight.
    let lit = "[motor]\nkind = \"constant_thrust\"\nthrust_n = 100.0\nburn_time_s = 1.0\npropellant_mass_kg = 0.0\n\
               ignition_after = \"separation\"\nignition_time_s = 0.5\n";
    let flight = build::simulate(&case(0.0, lit)).unwrap();
    let t_s = flight
        .events
        .iter()
        .find(|e| e.name == "separation_booster")
        .unwrap()
        .time_s;
    let burnouts: Vec<f64> = flight
        .events
        .iter()
        .filter(|e| e.name == "burnout")
        .map(|e| e.time_s)
        .collect();
    assert_eq!(burnouts.len(), 2, "{burnouts:?}");
    assert!((burnouts[1] - (t_s + 1.5)).abs() < 1e-9, "{burnouts:?}");
    let dry = build::simulate(&case(0.0, "")).unwrap();
    // Same coast before ignition; after the burn the speed is higher by I/m_u at equal times.
    let speed_at = |f: &Flight, t: f64| -value(f, row_at(f, t), "v_down_m_s");
    let t = t_s + 2.0;
    let mu = value(&flight, row_at(&flight, t), "mass_kg");
    let dv = speed_at(&flight, t) - speed_at(&dry, t);
    assert!((dv - 100.0 / mu).abs() < 1e-6, "dv {dv} vs {}", 100.0 / mu);
}

#[test]
fn bad_stages_are_one_line_naming_the_key() {
    let error = |from: &str, to: &str| {
        let text = case_text(0.0, "").replacen(from, to, 1);
        let e = Case::from_toml_str(&text, Path::new(".")).unwrap_err().to_string();
        assert!(!e.contains('\n'), "{e}");
        e
    };
    let e = error("stage = \"booster\"", "stage = \"boster\"");
    assert!(
        e.starts_with("vehicle.components.booster_body.stage = boster: expected one of the [[stages]]"),
        "{e}"
    );
    let e = error("trigger = \"burnout\"", "trigger = \"altitude\"");
    assert!(e.starts_with("stages[0].separation.altitude_m: missing"), "{e}");
    let e = error("thrust_n = 400.0", "thrust_n = -400.0");
    assert!(e.starts_with("stages[0].motor.thrust_n"), "{e}");
    // A one-body command refuses a staged case rather than flying it as one body.
    let e = sdps_core::flight::FlightSetup::from_case(&case(0.0, ""))
        .err()
        .unwrap()
        .to_string();
    assert!(e.starts_with("stages:"), "{e}");
}

#[test]
fn a_booster_that_does_not_ignite_leaves_the_stack_on_the_rail() {
    use sdps_core::montecarlo::{Plan, Status};
    // `stages.booster.motor.no_ignition` with probability 1: the stack has no thrust of its own
    // (the sustainer waits for the separation), so every sample stays on the rail; with
    // probability 0 the flight is the nominal one.
    let fail = |p: f64| {
        format!("[montecarlo]\nsamples = 1\n[[montecarlo.fail]]\nwhat = \"stages.booster.motor.no_ignition\"\nprobability = {p}")
    };
    let run = |p: f64| {
        let plan = Plan::monte_carlo(&case(0.0, &fail(p)), Some(1), None).unwrap();
        plan.run(&[0], 1).unwrap().remove(0)
    };
    assert_eq!(run(1.0).status, Status::StayedOnRail);
    let nominal = build::simulate(&case(0.0, "")).unwrap();
    let ok = run(0.0);
    assert_eq!(ok.status, Status::Ok);
    let apogee = ok.summary.unwrap().apogee_agl_m.unwrap();
    assert!((apogee - nominal.summary.apogee_agl_m.unwrap()).abs() < 1e-9 * apogee);
}
