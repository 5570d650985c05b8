//! Strap-on boosters (a parallel stage) and a core motor lit at launch,
//! against closed forms: the vehicle flies vertically on a flat Earth with
//! constant gravity and its aerodynamic forces scaled to zero (a vacuum).
//!
//! - Every motor is a constant thrust F_i with a constant mass flow ṁ_i, so
//!   while a set of them burns, v(t) = v_0 + (ΣF/Σṁ) ln(m_0 / (m_0 - Σṁ τ)) - g τ
//!   (Tsiolkovsky with gravity, exact for a vertical flight).
//! - Before the separation the core motor and both boosters burn in the stack;
//!   between the boosters' burnout and the separation the core alone; after
//!   it the core goes on burning in the upper stage with the propellant it had.
//! - At the separation each booster is its own body at its pod's place with
//!   the stack's speed less J/m_b, and the upper stage gains 2 J/m_u: the
//!   momentum is conserved. Each booster then flies its own parabola.

use std::path::Path;

use sdps_core::build;
use sdps_core::case::Case;
use sdps_core::flight::history::column;
use sdps_core::flight::Flight;

const G: f64 = 9.80665;
const CORE_THRUST_N: f64 = 600.0;
const CORE_BURN_S: f64 = 4.0;
const CORE_PROPELLANT_KG: f64 = 1.2;
const BOOSTER_THRUST_N: f64 = 300.0;
const BOOSTER_BURN_S: f64 = 2.0;
const BOOSTER_PROPELLANT_KG: f64 = 0.4;
const SEPARATION_DELAY_S: f64 = 0.5;
const POD_RADIUS_M: f64 = 0.1;

fn case_text(impulse_n_s: f64, extra: &str) -> String {
    format!(
        r#"
name = "core and two boosters in a vacuum"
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
[[vehicle.pods]]
name = "boosters"
count = 2
radial_offset_m = {POD_RADIUS_M}
angle_deg = 0.0
[[vehicle.components]]
name = "nose"
shape = "tangent_ogive"
length_m = 0.4
outer_diameter_m = 0.1
wall_m = 0.003
material = "fiberglass"
[[vehicle.components]]
name = "body"
shape = "tube"
position_m = 0.4
length_m = 1.2
outer_diameter_m = 0.1
wall_m = 0.002
material = "fiberglass"
[[vehicle.components]]
name = "payload"
shape = "point_mass"
position_m = 0.6
mass_kg = 1.0
[[vehicle.components]]
name = "booster_nose"
shape = "conical"
position_m = 0.9
length_m = 0.1
outer_diameter_m = 0.05
wall_m = 0.002
material = "fiberglass"
stage = "boosters"
pod = "boosters"
[[vehicle.components]]
name = "booster_body"
shape = "tube"
position_m = 1.0
length_m = 0.5
outer_diameter_m = 0.05
wall_m = 0.002
material = "fiberglass"
stage = "boosters"
pod = "boosters"
[aerodynamics.scale]
cd = 0.0
cn = 0.0
cm = 0.0
damping = 0.0
[motor]
kind = "constant_thrust"
thrust_n = {CORE_THRUST_N}
burn_time_s = {CORE_BURN_S}
propellant_mass_kg = {CORE_PROPELLANT_KG}
propellant_cg_station_m = 1.3
{extra}
[[stages]]
name = "boosters"
[stages.motor]
kind = "constant_thrust"
thrust_n = {BOOSTER_THRUST_N}
burn_time_s = {BOOSTER_BURN_S}
propellant_mass_kg = {BOOSTER_PROPELLANT_KG}
propellant_cg_station_m = 1.3
count = 2
radial_offset_m = {POD_RADIUS_M}
angle_deg = 0.0
[stages.separation]
trigger = "burnout"
delay_s = {SEPARATION_DELAY_S}
impulse_n_s = {impulse_n_s}
[simulation]
rtol = 1e-10
atol = 1e-8
max_time_s = 300.0
output_step_s = 0.05
"#
    )
}

fn case(impulse_n_s: f64, extra: &str) -> Case {
    Case::from_toml_str(&case_text(impulse_n_s, extra), Path::new(".")).unwrap()
}

fn value(f: &Flight, row: usize, name: &str) -> f64 {
    f.history.column_at(column(name))[row]
}

/// The first row of `f` at time t (an event row).
fn row_at(f: &Flight, t: f64) -> usize {
    f.history
        .column("time_s")
        .iter()
        .position(|r| (r - t).abs() < 1e-9)
        .expect("a row at the time")
}

fn event_time(f: &Flight, name: &str) -> f64 {
    f.events
        .iter()
        .find(|e| e.name == name)
        .unwrap_or_else(|| panic!("event {name}"))
        .time_s
}

/// Speed after burning with total thrust `f` and flow `mdot` for `tau` from mass `m0` and speed `v0`.
fn rocket(v0: f64, m0: f64, f: f64, mdot: f64, tau: f64) -> f64 {
    v0 + f / mdot * (m0 / (m0 - mdot * tau)).ln() - G * tau
}

#[test]
fn core_and_boosters_burn_together_and_the_core_burns_on_after_the_separation() {
    let impulse = 5.0;
    let flight = build::simulate(&case(impulse, "")).unwrap();
    let mdot_core = CORE_PROPELLANT_KG / CORE_BURN_S;
    let mdot_booster = BOOSTER_PROPELLANT_KG / BOOSTER_BURN_S;
    let m0 = value(&flight, 0, "mass_kg");
    // Lift-off at once (the thrust exceeds the weight): the closed form holds from t = 0.
    let t_b = BOOSTER_BURN_S;
    let (f1, q1) = (CORE_THRUST_N + 2.0 * BOOSTER_THRUST_N, mdot_core + 2.0 * mdot_booster);
    let v_b = rocket(0.0, m0, f1, q1, t_b);
    let m_b = m0 - q1 * t_b;
    let t_s = event_time(&flight, "separation_boosters");
    // 1e-9 s: the separation is a scheduled time the integrator steps to exactly.
    assert!((t_s - (t_b + SEPARATION_DELAY_S)).abs() < 1e-9, "separation at {t_s}");
    let v_s = rocket(v_b, m_b, CORE_THRUST_N, mdot_core, SEPARATION_DELAY_S);
    let m_s = m_b - mdot_core * SEPARATION_DELAY_S;
    let i = row_at(&flight, t_s);
    // The stack at the separation: mass drained by every motor that burned (1e-12
    // relative: the curves' propellant is exact), speed by the rocket equation (1e-8:
    // the integrator's tolerance, rtol 1e-10, over 2.5 s of burn).
    assert!((value(&flight, i, "mass_kg") - m_s).abs() < 1e-12 * m_s);
    let w = -value(&flight, i, "v_down_m_s");
    assert!((w - v_s).abs() < 1e-8 * v_s, "stack speed {w} vs {v_s}");
    // The parts: the upper stage and the two boosters add up to the stack.
    assert_eq!(flight.bodies.len(), 2);
    let names: Vec<&str> = flight.bodies.iter().map(|b| b.summary.name.as_str()).collect();
    assert_eq!(names, ["boosters_1", "boosters_2"]);
    // The upper stage's first row is the next output time: its mass moved back to t_s.
    let tu = value(&flight, i + 1, "time_s");
    let mu = value(&flight, i + 1, "mass_kg") + mdot_core * (tu - t_s);
    let md: Vec<f64> = flight.bodies.iter().map(|b| value(b, 0, "mass_kg")).collect();
    assert!((mu + md[0] + md[1] - m_s).abs() < 1e-9 * m_s, "{mu} + {md:?} vs {m_s}");
    // The upper stage's first row after the separation, moved back to t_s: the
    // core burns on (thrust and flow) from the split state, + 2 J / m_u.
    let wu = -value(&flight, i + 1, "v_down_m_s");
    let wu_expected = rocket(w + 2.0 * impulse / mu, mu, CORE_THRUST_N, mdot_core, tu - t_s);
    assert!(
        (wu - wu_expected).abs() < 1e-8 * wu,
        "upper speed {wu} vs {wu_expected}"
    );
    assert!((value(&flight, i + 1, "thrust_n") - CORE_THRUST_N).abs() < 1e-9);
    // Momentum at the separation (1e-9 relative: round-off of the split).
    let wd: Vec<f64> = flight.bodies.iter().map(|b| -value(b, 0, "v_down_m_s")).collect();
    let wu0 = w + 2.0 * impulse / mu;
    let p_after = mu * wu0 + md[0] * wd[0] + md[1] * wd[1];
    assert!(
        (p_after - m_s * w).abs() < 1e-9 * m_s * w,
        "momentum {p_after} vs {}",
        m_s * w
    );
    for (b, (&m, &v)) in flight.bodies.iter().zip(md.iter().zip(&wd)) {
        assert!((v - (w - impulse / m)).abs() < 1e-9 * w, "booster speed {v}");
        assert_eq!(b.summary.end_reason, "ground impact");
        // Its own parabola from its own CG height (1e-6: the tolerance over the coast).
        let z0 = value(b, 0, "altitude_agl_m");
        let apogee = z0 + v * v / (2.0 * G);
        let a = b.summary.apogee_agl_m.unwrap();
        assert!((a - apogee).abs() < 1e-6 * a, "booster apogee {a} vs {apogee}");
    }
    // The two boosters separate at their pods' places, 2 r apart across the axis, and,
    // flying straight up and down in a vacuum, land that far apart (1e-6 m).
    let across = |b: &Flight, row: usize| (value(b, row, "north_m"), value(b, row, "east_m"));
    let gap = |r0: (f64, f64), r1: (f64, f64)| ((r0.0 - r1.0).powi(2) + (r0.1 - r1.1).powi(2)).sqrt();
    let (b1, b2) = (&flight.bodies[0], &flight.bodies[1]);
    assert!((gap(across(b1, 0), across(b2, 0)) - 2.0 * POD_RADIUS_M).abs() < 1e-9);
    let (l1, l2) = (b1.history.len() - 1, b2.history.len() - 1);
    assert!((gap(across(b1, l1), across(b2, l2)) - 2.0 * POD_RADIUS_M).abs() < 1e-6);
    // The core burns out at its own time, in the upper stage, at the speed the
    // rocket equation gives from the split (1e-8 relative).
    let t_core = flight.summary.burnout_time_s.unwrap();
    assert!((t_core - CORE_BURN_S).abs() < 1e-9, "core burnout at {t_core}");
    // The stack's own motors, the boosters' ring, burnt out as events of their own.
    for label in ["burnout_motor_1", "burnout_motor_2"] {
        assert!((event_time(&flight, label) - BOOSTER_BURN_S).abs() < 1e-9, "{label}");
    }
    let v_core = rocket(wu0, mu, CORE_THRUST_N, mdot_core, CORE_BURN_S - t_s);
    let burnout_speed = flight.summary.burnout_speed_m_s.unwrap();
    assert!(
        (burnout_speed - v_core).abs() < 1e-8 * v_core,
        "burnout speed {burnout_speed} vs {v_core}"
    );
}

#[test]
fn a_core_motor_lit_after_the_separation_rides_unlit_on_the_boosters() {
    // The same vehicle with the core lit at the separation: only the boosters push
    // the stack, the core's propellant rides along, then the core burns all of it.
    let flight = build::simulate(&case(0.0, "ignition_after = \"separation\"")).unwrap();
    let m0 = value(&flight, 0, "mass_kg");
    let q = 2.0 * BOOSTER_PROPELLANT_KG / BOOSTER_BURN_S;
    let v_b = rocket(0.0, m0, 2.0 * BOOSTER_THRUST_N, q, BOOSTER_BURN_S);
    let t_s = event_time(&flight, "separation_boosters");
    let i = row_at(&flight, t_s);
    let w = -value(&flight, i, "v_down_m_s");
    let v_s = v_b - G * SEPARATION_DELAY_S;
    assert!((w - v_s).abs() < 1e-8 * v_s, "stack speed {w} vs {v_s}");
    // The upper stage's first row is the next output time, the core lit since t_s.
    let mdot_core = CORE_PROPELLANT_KG / CORE_BURN_S;
    let tu = value(&flight, i + 1, "time_s");
    let mu = value(&flight, i + 1, "mass_kg") + mdot_core * (tu - t_s);
    let v_core = rocket(w, mu, CORE_THRUST_N, mdot_core, CORE_BURN_S);
    let burnout_speed = flight.summary.burnout_speed_m_s.unwrap();
    assert!(
        (burnout_speed - v_core).abs() < 1e-8 * v_core,
        "{burnout_speed} vs {v_core}"
    );
    // The upper stage's burnout (the stack's own, the boosters', is an event before it).
    let t_core = flight.summary.burnout_time_s.unwrap();
    assert!((t_core - (t_s + CORE_BURN_S)).abs() < 1e-9, "core burnout at {t_core}");
}

#[test]
fn a_parallel_stage_needs_one_motor_on_each_pod() {
    let text = case_text(0.0, "").replace(
        "count = 2\nradial_offset_m = 0.1\nangle_deg = 0.0\n[stages.separation]",
        "count = 2\nradial_offset_m = 0.05\nangle_deg = 0.0\n[stages.separation]",
    );
    let err = Case::from_toml_str(&text, Path::new(".")).unwrap_err().to_string();
    assert!(
        err.starts_with("stages[0].motor.count = 2: expected one motor on each pod's axis"),
        "{err}"
    );
}

/// The summary of a one-sample Monte Carlo of the vehicle with `what` failing for sure.
fn failed_sample(what: &str) -> sdps_core::flight::Summary {
    failed_sample_with(what, "")
}

/// As [`failed_sample`], with more keys of the failure (`extra`: TOML lines).
fn failed_sample_with(what: &str, extra: &str) -> sdps_core::flight::Summary {
    use sdps_core::montecarlo::{Plan, Status};
    let fail = format!("[montecarlo]\nsamples = 1\n[[montecarlo.fail]]\nwhat = \"{what}\"\nprobability = 1.0\n{extra}");
    let text = case_text(0.0, "") + &fail;
    let plan = Plan::monte_carlo(&Case::from_toml_str(&text, Path::new(".")).unwrap(), Some(1), None).unwrap();
    let result = plan.run(&[0], 1).unwrap().remove(0);
    assert_eq!(result.status, Status::Ok, "{what}: {:?}", result.reason);
    assert_eq!(result.bodies.len(), 2, "both boosters' landing points");
    result.summary.unwrap()
}

#[test]
fn a_failed_core_or_failed_boosters_fail_in_every_phase_that_flies_them() {
    let mdot_core = CORE_PROPELLANT_KG / CORE_BURN_S;
    let nominal = build::simulate(&case(0.0, "")).unwrap();
    let m0 = value(&nominal, 0, "mass_kg");
    let t_s = BOOSTER_BURN_S + SEPARATION_DELAY_S;
    let i = row_at(&nominal, t_s);
    let tu = value(&nominal, i + 1, "time_s");
    // The upper stage's mass at the split does not depend on the boosters' burn.
    let mu = value(&nominal, i + 1, "mass_kg") + mdot_core * (tu - t_s);

    // The core does not ignite: the boosters alone push the stack with the core's
    // propellant on board, and the upper stage coasts from their burnout to its
    // apogee at t_b + v_b / g (1e-5 s: the apogee's location over a 22 s coast).
    let q = 2.0 * BOOSTER_PROPELLANT_KG / BOOSTER_BURN_S;
    let v_b = rocket(0.0, m0, 2.0 * BOOSTER_THRUST_N, q, BOOSTER_BURN_S);
    let core_failed = failed_sample("motor.no_ignition");
    let t_apogee = core_failed.apogee_time_s.unwrap();
    let expected = BOOSTER_BURN_S + v_b / G;
    assert!((t_apogee - expected).abs() < 1e-5, "apogee at {t_apogee} vs {expected}");

    // The boosters do not ignite: the core lifts the stack and its dead boosters,
    // which still separate at their scheduled burnout + delay, then burns on.
    let boosters_failed = failed_sample("stages.boosters.motor.no_ignition");
    let v_s = rocket(0.0, m0, CORE_THRUST_N, mdot_core, t_s);
    let v_core = rocket(v_s, mu, CORE_THRUST_N, mdot_core, CORE_BURN_S - t_s);
    let burnout = boosters_failed.burnout_speed_m_s.unwrap();
    assert!(
        (burnout - v_core).abs() < 1e-8 * v_core,
        "burnout speed {burnout} vs {v_core}"
    );
}

#[test]
fn boosters_burning_out_early_separate_early() {
    // `stages.boosters.motor.early_burnout` at half the burn (the fraction drawn from [0.5, 0.5 + 1e-12)):
    // the boosters' thrust ends at 1 s, with half their propellant left in them; the stack separates
    // 0.5 s later, and the core burns on in the upper stage. Its burnout speed by the rocket equation
    // over the three phases (1e-8 relative, the integrator's tolerance).
    let mdot_core = CORE_PROPELLANT_KG / CORE_BURN_S;
    let mdot_booster = BOOSTER_PROPELLANT_KG / BOOSTER_BURN_S;
    let nominal = build::simulate(&case(0.0, "")).unwrap();
    let m0 = value(&nominal, 0, "mass_kg");
    let t_nominal = BOOSTER_BURN_S + SEPARATION_DELAY_S;
    let i = row_at(&nominal, t_nominal);
    let tu = value(&nominal, i + 1, "time_s");
    let mu_nominal = value(&nominal, i + 1, "mass_kg") + mdot_core * (tu - t_nominal);
    let cut = 0.5 * BOOSTER_BURN_S;
    let t_s = cut + SEPARATION_DELAY_S;
    // The upper stage at the early split: the core's propellant burnt for t_s instead of t_nominal.
    let mu = mu_nominal + mdot_core * (t_nominal - t_s);
    let (f1, q1) = (CORE_THRUST_N + 2.0 * BOOSTER_THRUST_N, mdot_core + 2.0 * mdot_booster);
    let v_cut = rocket(0.0, m0, f1, q1, cut);
    let v_s = rocket(v_cut, m0 - q1 * cut, CORE_THRUST_N, mdot_core, SEPARATION_DELAY_S);
    let v_core = rocket(v_s, mu, CORE_THRUST_N, mdot_core, CORE_BURN_S - t_s);
    let s = failed_sample_with(
        "stages.boosters.motor.early_burnout",
        "min_fraction = 0.5\nmax_fraction = 0.500000000001",
    );
    let burnout = s.burnout_speed_m_s.unwrap();
    assert!(
        (burnout - v_core).abs() < 1e-8 * v_core,
        "burnout speed {burnout} vs {v_core}"
    );
}
