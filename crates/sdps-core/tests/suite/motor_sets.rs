//! Sets of motors (clusters, motors off the axis, motors lit later) against
//! closed forms, in a vacuum (aerodynamic coefficients zero) on a flat Earth
//! with constant gravity:
//!
//! - a ring of four motors flies vertically as one motor of four times the
//!   thrust: the rocket equation, h(t) = (c/ṁ)[(m0 − m) − m ln(m0/m)] − g t²/2;
//! - one motor off the axis turns the vehicle at t = 0 by I⁻¹ (r − c) × F, with
//!   the CG and inertia tensor of the vehicle and the off-axis propellant;
//! - a ring burning propellant that sits at the ring keeps its roll rate: the
//!   jet carries away the angular momentum of the mass it removes, so the
//!   jet-damping spread ṁR² exactly cancels the inertia loss −İω;
//! - ignitions at a time, at a burnout plus a delay and at an altitude happen
//!   at the instants the ballistic solution between them gives.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use sdps_core::build;
use sdps_core::case::Case;
use sdps_core::flight::history::column;
use sdps_core::flight::Flight;

const G: f64 = 9.80665;
const DRY_KG: f64 = 10.0;
const DRY_CG_M: f64 = 1.0;
const DRY_INERTIA: [f64; 3] = [0.05, 2.0, 2.0];

fn case_text(start: &str, motors: &str, sim: &str) -> String {
    format!(
        r#"
name = "motor set"
[launch]
latitude_deg = 0.0
longitude_deg = 0.0
{start}
[environment]
earth = "flat"
gravity = "constant"
[vehicle]
reference_diameter_m = 0.15
[vehicle.mass]
mass_kg = {DRY_KG}
cg_station_m = {DRY_CG_M}
inertia_kg_m2 = [{}, {}, {}]
[aerodynamics]
cd = 0.0
{motors}
[simulation]
rtol = 1e-11
atol = 1e-9
{sim}
"#,
        DRY_INERTIA[0], DRY_INERTIA[1], DRY_INERTIA[2]
    )
}

const RAIL: &str = "[launch.rail]\nlength_m = 2.0\nelevation_deg = 90.0";

fn fly(text: &str) -> Flight {
    let case = Case::from_toml_str(text, Path::new(".")).unwrap_or_else(|e| panic!("{e}"));
    build::simulate(&case).unwrap()
}

fn event_time(f: &Flight, name: &str) -> f64 {
    f.events
        .iter()
        .find(|e| e.name == name)
        .unwrap_or_else(|| panic!("no event {name}: {:?}", f.events))
        .time_s
}

/// Height of a vertical constant-thrust burn from rest (the rocket equation).
fn burn_height_m(thrust_n: f64, mdot_kg_s: f64, m0_kg: f64, t_s: f64) -> (f64, f64) {
    let m = m0_kg - mdot_kg_s * t_s;
    let c = thrust_n / mdot_kg_s;
    let v = c * (m0_kg / m).ln() - G * t_s;
    let h = c / mdot_kg_s * ((m0_kg - m) - m * (m0_kg / m).ln()) - 0.5 * G * t_s * t_s;
    (h, v)
}

#[test]
fn a_ring_of_four_flies_as_one_motor_of_four_times_the_thrust() {
    let (thrust, burn, propellant) = (200.0, 2.0, 0.2);
    let ring = format!(
        "[motor]\nkind = \"constant_thrust\"\nthrust_n = {thrust}\nburn_time_s = {burn}\npropellant_mass_kg = {propellant}\n\
         propellant_cg_station_m = 1.5\nnozzle_exit_station_m = 2.0\ncount = 4\nradial_offset_m = 0.04\nangle_deg = 45.0"
    );
    let f = fly(&case_text(RAIL, &ring, "max_time_s = 60.0\noutput_step_s = 0.1"));
    // Four motors: 4 F from 4 m_p burning together.
    let m0 = DRY_KG + 4.0 * propellant;
    let mdot = 4.0 * propellant / burn;
    let (hb, vb) = burn_height_m(4.0 * thrust, mdot, m0, burn);
    let apogee = hb + vb * vb / (2.0 * G);
    let got = f.summary.apogee_agl_m.unwrap();
    // rtol 1e-11: the integration error is far below 1e-6 of the apogee.
    assert!((got - apogee).abs() < 1e-6 * apogee, "apogee {got} vs {apogee}");
    assert!((f.summary.burnout_time_s.unwrap() - burn).abs() < 1e-9);
    // A symmetric ring turns nothing.
    let p = f
        .history
        .rows()
        .iter()
        .map(|r| r[column("q_deg_s")].abs())
        .fold(0.0, f64::max);
    assert!(p < 1e-9, "pitch rate {p} deg/s from a symmetric ring");
    // Each copy is an event of its own.
    for k in 1..=4 {
        assert!((event_time(&f, &format!("burnout_motor_{k}")) - burn).abs() < 1e-9);
    }
}

/// The vehicle of `an_off_axis_motor_...` at t = 0: the dry body plus the
/// propellant `mp` at (−station, R, 0); returns (mass, CG, inertia about it).
fn composite(mp: f64, station_m: f64, r_m: f64) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let dry_at = Vector3::new(-DRY_CG_M, 0.0, 0.0);
    let prop_at = Vector3::new(-station_m, r_m, 0.0);
    let m = DRY_KG + mp;
    let c = (DRY_KG * dry_at + mp * prop_at) / m;
    let shift = |mass: f64, d: Vector3<f64>| mass * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
    let i = Matrix3::from_diagonal(&Vector3::from(DRY_INERTIA)) + shift(DRY_KG, dry_at - c) + shift(mp, prop_at - c);
    (m, c, i)
}

#[test]
fn an_off_axis_motor_turns_the_vehicle_by_its_moment_about_the_cg() {
    let (thrust, r, mp, station, exit) = (100.0, 0.05, 0.5, 1.8, 2.0);
    let start = "[initial]\naltitude_m = 1000.0\nvelocity_ned_m_s = [0.0, 0.0, 0.0]\neuler_deg = [0.0, 90.0, 0.0]\n\
                 body_rates_deg_s = [0.0, 0.0, 0.0]";
    let motor = format!(
        "[motor]\nkind = \"constant_thrust\"\nthrust_n = {thrust}\nburn_time_s = 5.0\npropellant_mass_kg = {mp}\n\
         propellant_cg_station_m = {station}\nnozzle_exit_station_m = {exit}\nradial_offset_m = {r}"
    );
    let dt = 1e-3;
    let f = fly(&case_text(
        start,
        &motor,
        &format!("max_time_s = {dt}\noutput_step_s = {dt}\nstop = \"max_time\""),
    ));
    let (_, c, i) = composite(mp, station, r);
    let arm = Vector3::new(-exit, r, 0.0) - c;
    let omega_dot = i.try_inverse().unwrap() * arm.cross(&Vector3::new(thrust, 0.0, 0.0));
    let last = f.history.last().unwrap();
    let got = Vector3::new(
        last[column("p_deg_s")],
        last[column("q_deg_s")],
        last[column("r_deg_s")],
    )
    .map(f64::to_radians);
    let expected = omega_dot * dt;
    // Over 1 ms the mass and inertia change by 1e-5 of themselves and the
    // rates stay near zero, so omega = omega_dot(0) dt to 1e-4.
    assert!(expected.z.abs() > 1e-4, "the yaw acceleration is real: {expected:?}");
    assert!(
        (got - expected).norm() < 1e-4 * expected.norm(),
        "rates {got:?} vs {expected:?}"
    );
}

#[test]
fn a_ring_burning_propellant_at_the_ring_keeps_its_roll_rate() {
    let start = "[initial]\naltitude_m = 1000.0\nvelocity_ned_m_s = [0.0, 0.0, 0.0]\neuler_deg = [0.0, 90.0, 0.0]\n\
                 body_rates_deg_s = [360.0, 0.0, 0.0]";
    let motor = "[motor]\nkind = \"constant_thrust\"\nthrust_n = 100.0\nburn_time_s = 2.0\npropellant_mass_kg = 0.5\n\
                 propellant_cg_station_m = 2.0\nnozzle_exit_station_m = 2.0\ncount = 4\nradial_offset_m = 0.06";
    let f = fly(&case_text(
        start,
        motor,
        "max_time_s = 3.0\noutput_step_s = 0.1\nstop = \"max_time\"",
    ));
    // The roll inertia falls by 4 x 0.5 kg x 0.06^2 = 7.2e-3 of 0.05 + that
    // (13 %): without the nozzles' spread the roll rate would rise 15 %.
    let p_end = f.history.last().unwrap()[column("p_deg_s")];
    assert!((p_end - 360.0).abs() < 1e-6 * 360.0, "roll rate {p_end} deg/s");
}

#[test]
fn motors_light_at_a_burnout_plus_a_delay_and_at_an_altitude() {
    let motors = "[motor]\nkind = \"constant_thrust\"\nthrust_n = 400.0\nburn_time_s = 2.0\npropellant_mass_kg = 0.4\n\
        propellant_cg_station_m = 1.5\nnozzle_exit_station_m = 2.0\n\
        [[motors]]\nname = \"second\"\nkind = \"constant_thrust\"\nthrust_n = 300.0\nburn_time_s = 1.5\n\
        propellant_mass_kg = 0.3\npropellant_cg_station_m = 1.5\nnozzle_exit_station_m = 2.0\n\
        ignition_after = \"burnout\"\nignition_time_s = 1.0\n\
        [[motors]]\nname = \"third\"\nkind = \"constant_thrust\"\nthrust_n = 200.0\nburn_time_s = 1.0\n\
        propellant_mass_kg = 0.2\npropellant_cg_station_m = 1.5\nnozzle_exit_station_m = 2.0\n\
        ignition_after = \"altitude\"\nignition_altitude_m = 300.0\nignition_time_s = 0.5";
    let f = fly(&case_text(RAIL, motors, "max_time_s = 120.0\noutput_step_s = 0.1"));
    // The second lights 1 s after the first burns out (stepped to exactly).
    assert!((event_time(&f, "ignition_second") - 3.0).abs() < 1e-9);
    let second_out = event_time(&f, "burnout_second");
    assert!((second_out - 4.5).abs() < 1e-9);
    // From the second's burnout the vehicle coasts: z(t) = z0 + w (t - t0) - g (t - t0)^2 / 2
    // reaches 300 m at t_h; the third lights 0.5 s later.
    let row = f
        .history
        .rows()
        .into_iter()
        .find(|r| (r[0] - second_out).abs() < 1e-9)
        .unwrap();
    let (z0, w) = (row[column("altitude_agl_m")], -row[column("v_down_m_s")]);
    assert!(z0 < 300.0, "the second burns out below the third's altitude ({z0} m)");
    let t_h = second_out + (w - (w * w - 2.0 * G * (300.0 - z0)).sqrt()) / G;
    let lit = event_time(&f, "ignition_third");
    assert!(
        (lit - (t_h + 0.5)).abs() < 1e-6,
        "third lit at {lit} s, expected {}",
        t_h + 0.5
    );
    // The stage's burnout is the last motor's.
    assert!((f.summary.burnout_time_s.unwrap() - (lit + 1.0)).abs() < 1e-9);

    // An altitude never reached: the motor does not light, and says so.
    let high = motors.replace("ignition_altitude_m = 300.0", "ignition_altitude_m = 1.0e5");
    let f = fly(&case_text(RAIL, &high, "max_time_s = 120.0\noutput_step_s = 0.1"));
    assert!(f.events.iter().all(|e| e.name != "ignition_third"));
    assert!(f
        .summary
        .warnings
        .iter()
        .any(|w| w.code == "motor_not_lit" && w.message.contains("third")));
}

#[test]
fn set_keys_are_checked_with_their_key_paths() {
    let bad = |motors: &str| -> String {
        let text = case_text(RAIL, motors, "max_time_s = 10.0");
        match Case::from_toml_str(&text, Path::new(".")).and_then(|c| build::simulate(&c)) {
            Ok(_) => panic!("accepted: {motors}"),
            Err(e) => e.to_string(),
        }
    };
    let base = "[motor]\nkind = \"constant_thrust\"\nthrust_n = 400.0\nburn_time_s = 2.0\npropellant_mass_kg = 0.4\n\
                propellant_cg_station_m = 1.5\nnozzle_exit_station_m = 2.0\n";
    let e = bad(&format!("{base}count = 3"));
    assert!(e.contains("motor.radial_offset_m") && e.contains("ring"), "{e}");
    let e = bad(&format!(
        "{base}[[motors]]\nname = \"b\"\nkind = \"constant_thrust\"\nthrust_n = 1.0\nburn_time_s = 1.0\n\
         propellant_mass_kg = 0.1\npropellant_cg_station_m = 1.5\nignition_after = \"burnout\"\nignition_after_motor = \"x\""
    ));
    assert!(
        e.contains("motors[0].ignition_after_motor") && e.contains("\"x\""),
        "{e}"
    );
    let e = bad(&format!(
        "{base}[[motors]]\nname = \"b\"\nkind = \"constant_thrust\"\nthrust_n = 1.0\nburn_time_s = 1.0\n\
         propellant_mass_kg = 0.1\nignition_after = \"altitude\""
    ));
    assert!(e.contains("motors[0].ignition_altitude_m: missing"), "{e}");
    let e = bad(&format!(
        "{base}[[motors]]\nname = \"b\"\nkind = \"constant_thrust\"\nthrust_n = 1.0\nburn_time_s = 1.0\npropellant_mass_kg = 0.1"
    ));
    assert!(e.contains("motors[0].propellant_cg_station_m: missing"), "{e}");
}

#[test]
fn a_failed_motor_of_a_pair_pushes_the_vehicle_off_its_course() {
    use sdps_core::montecarlo::Plan;
    // A pair of 200 N motors 0.05 m either side of the axis, in a vacuum: with both, a vertical
    // flight to the rocket equation's apogee; with motor_2 dead (`motors.motor_2.no_ignition`,
    // probability 1) the live one's moment turns the vehicle, which must then fall short of the
    // apogee the live motor would give on the axis carrying the dead one's propellant (an upper
    // bound: thrust spent sideways), and land away from the pad.
    let pair = "[motor]\nkind = \"constant_thrust\"\nthrust_n = 200.0\nburn_time_s = 2.0\npropellant_mass_kg = 0.2\n\
                propellant_cg_station_m = 1.5\nnozzle_exit_station_m = 2.0\ncount = 2\nradial_offset_m = 0.05";
    let failing = |p: f64| {
        format!("{pair}\n[montecarlo]\nsamples = 1\nseed = 1\n[[montecarlo.fail]]\nwhat = \"motors.motor_2.no_ignition\"\nprobability = {p}")
    };
    let run = |p: f64| {
        let text = case_text(RAIL, &failing(p), "max_time_s = 120.0\noutput_step_s = 0.1");
        let case = Case::from_toml_str(&text, Path::new(".")).unwrap();
        let plan = Plan::monte_carlo(&case, Some(1), None).unwrap();
        plan.run(&[0], 1).unwrap().remove(0).summary.unwrap()
    };
    let (nominal, failed) = (run(0.0), run(1.0));
    let m0 = DRY_KG + 0.4;
    let (hb, vb) = burn_height_m(400.0, 0.2, m0, 2.0);
    let both = hb + vb * vb / (2.0 * G);
    assert!((nominal.apogee_agl_m.unwrap() - both).abs() < 1e-6 * both);
    assert!(nominal.impact_distance_m.unwrap() < 1e-3);
    let (hb, vb) = burn_height_m(200.0, 0.1, m0, 2.0);
    let one_on_axis = hb + vb * vb / (2.0 * G);
    let got = failed.apogee_agl_m.unwrap();
    assert!(
        got < one_on_axis && got > 0.0,
        "apogee {got} m with one motor (on the axis: {one_on_axis} m)"
    );
    assert!(
        failed.impact_distance_m.unwrap() > 1.0,
        "{:?}",
        failed.impact_distance_m
    );

    // A label that is not one of the set's is an error naming the motors.
    let text = case_text(
        RAIL,
        &failing(0.5).replace("motor_2.no", "motor_3.no"),
        "max_time_s = 10.0",
    );
    let case = Case::from_toml_str(&text, Path::new(".")).unwrap();
    let e = Plan::monte_carlo(&case, Some(1), None).unwrap_err().to_string();
    assert!(
        e.contains("motors.motor_3.no_ignition") && e.contains("motor_1, motor_2"),
        "{e}"
    );
}
