//! Whole flights against closed-form solutions: the drag-free vertical ascent
//! of a constant-thrust rocket of decreasing mass (Tsiolkovsky with gravity
//! loss) and the exit speed of a rail launch (the 1-D rail equation).
//!
//! With constant thrust F, mass flow mdot = m_p / t_b, m(t) = m0 - mdot t and
//! c = F / mdot, along a line inclined at theta under constant gravity g:
//!   v(t) = c ln(m0 / m) - g sin(theta) t
//!   s(t) = c [t - (m / mdot) ln(m0 / m)] - g sin(theta) t^2 / 2
//! (integrate dv/dt = F/m - g sin(theta) twice).

use sdps_core::case::Case;
use sdps_core::flight::FlightSetup;
use std::path::Path;

const G0: f64 = 9.80665;

fn case(rail_elevation_deg: f64, rail_length_m: f64) -> Case {
    let text = format!(
        r#"
name = "closed-form check"
[launch]
latitude_deg = 0.0
longitude_deg = 0.0
[launch.rail]
length_m = {rail_length_m}
elevation_deg = {rail_elevation_deg}
azimuth_deg = 0.0
[environment]
earth = "flat"
gravity = "constant"
[vehicle]
reference_diameter_m = 0.2
[vehicle.mass]
mass_kg = 50.0
cg_station_m = 2.0
inertia_kg_m2 = [0.5, 60.0, 60.0]
[aerodynamics]
cd = 0.0
[motor]
kind = "constant_thrust"
thrust_n = 2500.0
burn_time_s = 10.0
propellant_mass_kg = 20.0
propellant_cg_station_m = 2.0
[simulation]
integrator = "dopri45"
rtol = 1e-11
atol = 1e-9
max_time_s = 400.0
"#
    );
    Case::from_toml_str(&text, Path::new(".")).unwrap()
}

struct Analytic {
    m0: f64,
    mdot: f64,
    c: f64,
    g_along: f64,
}

impl Analytic {
    fn new(theta_deg: f64) -> Self {
        let mdot = 20.0 / 10.0;
        Analytic {
            m0: 70.0,
            mdot,
            c: 2500.0 / mdot,
            g_along: G0 * theta_deg.to_radians().sin(),
        }
    }
    fn v(&self, t: f64) -> f64 {
        let m = self.m0 - self.mdot * t;
        self.c * (self.m0 / m).ln() - self.g_along * t
    }
    fn s(&self, t: f64) -> f64 {
        let m = self.m0 - self.mdot * t;
        self.c * (t - m / self.mdot * (self.m0 / m).ln()) - 0.5 * self.g_along * t * t
    }
}

#[test]
fn vertical_drag_free_ascent_matches_tsiolkovsky_with_gravity_loss() {
    let flight = FlightSetup::from_case(&case(90.0, 2.0)).unwrap().run(false);
    let s = &flight.summary;
    let a = Analytic::new(90.0);
    let (v_b, h_b) = (a.v(10.0), a.s(10.0));
    // In vacuum with constant g, the coast to apogee adds v^2 / 2g.
    let apogee = h_b + v_b * v_b / (2.0 * G0);
    println!(
        "burnout v {:.6} (analytic {v_b:.6}), h {:.6} ({h_b:.6}); apogee {:.6} ({apogee:.6})",
        s.burnout_speed_m_s.unwrap(),
        s.burnout_altitude_agl_m.unwrap(),
        s.apogee_agl_m.unwrap()
    );
    // rtol 1e-11 integration: agreement to 1e-8 relative leaves three orders of margin
    // for the event location (1e-6 s) of apogee, whose height is flat there.
    assert!((s.burnout_speed_m_s.unwrap() / v_b - 1.0).abs() < 1e-8);
    assert!((s.burnout_altitude_agl_m.unwrap() / h_b - 1.0).abs() < 1e-8);
    assert!((s.apogee_agl_m.unwrap() / apogee - 1.0).abs() < 1e-8);
    assert!((s.apogee_time_s.unwrap() - (10.0 + v_b / G0)).abs() < 1e-6);
    // Falling back in vacuum: impact time from h = h_apo - g t^2 / 2.
    let t_fall = (2.0 * apogee / G0).sqrt();
    assert!((s.impact_time_s.unwrap() - (10.0 + v_b / G0 + t_fall)).abs() < 1e-5);
}

#[test]
fn rail_exit_speed_matches_the_rail_equation() {
    for (theta, length) in [(60.0, 10.0), (85.0, 5.0), (90.0, 20.0)] {
        let flight = FlightSetup::from_case(&case(theta, length)).unwrap().run(false);
        let a = Analytic::new(theta);
        // Solve s(t) = L by bisection (s is increasing while thrust exceeds weight).
        let (mut lo, mut hi) = (0.0, 10.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if a.s(mid) < length {
                lo = mid
            } else {
                hi = mid
            }
        }
        let t_exit = 0.5 * (lo + hi);
        let v_exit = a.v(t_exit);
        let s = &flight.summary;
        println!(
            "rail {theta} deg, {length} m: exit t {:.7} (analytic {t_exit:.7}), v {:.7} ({v_exit:.7})",
            s.rail_exit_time_s.unwrap(),
            s.rail_exit_speed_m_s.unwrap()
        );
        // The exit is located to 1e-6 s; at ~30 m/s^2 that is 3e-5 m/s, i.e. ~2e-6 of the speed.
        assert!((s.rail_exit_time_s.unwrap() - t_exit).abs() < 2e-6);
        assert!((s.rail_exit_speed_m_s.unwrap() / v_exit - 1.0).abs() < 1e-5);
    }
}

#[test]
fn a_motor_too_weak_to_lift_stays_on_the_rail_and_ends_at_burnout() {
    let mut c = case(90.0, 2.0);
    // Weight is 70 kg x 9.81 = 687 N at ignition and 50 kg x 9.81 = 490 N at burnout.
    c.motor.thrust_n = Some(400.0);
    c.simulation.max_time_s = 3600.0;
    let flight = FlightSetup::from_case(&c).unwrap().run(true);
    assert_eq!(flight.summary.end_reason, "the vehicle never left the rail");
    assert!(flight.summary.rail_exit_time_s.is_none());
    // Ended at the burnout (10 s), not after an hour on the rail.
    assert!(
        (flight.summary.flight_time_s - 10.0).abs() < 1e-9,
        "{}",
        flight.summary.flight_time_s
    );
    assert!(flight.history.len() < 200);
}

#[test]
fn a_vehicle_that_lifts_late_and_burns_out_on_the_rail_falls_back_to_its_foot() {
    let mut c = case(90.0, 2.0);
    // 500 N lifts the vehicle once it is lighter than 51 kg, i.e. for the last
    // 0.49 s of the 10 s burn, at up to 0.19 m/s^2: it rises about 8 mm, then
    // slides back after burnout. The rail holds it in both directions: the flight
    // ends at the foot of the rail, not below the pad.
    c.motor.thrust_n = Some(500.0);
    c.simulation.max_time_s = 3600.0;
    let flight = FlightSetup::from_case(&c).unwrap().run(true);
    assert_eq!(flight.summary.end_reason, "the vehicle fell back on the rail");
    assert!(flight.summary.rail_exit_time_s.is_none());
    assert!(flight.events.iter().any(|e| e.name == "fell_back_on_rail"));
    let t_end = flight.summary.flight_time_s;
    assert!(t_end > 10.0 && t_end < 11.0, "{t_end}");
    let agl = sdps_core::flight::history::column("altitude_agl_m");
    let lowest = flight.history.rows().iter().map(|r| r[agl]).fold(f64::MAX, f64::min);
    let highest = flight.history.rows().iter().map(|r| r[agl]).fold(f64::MIN, f64::max);
    assert!(lowest > -1e-6, "below the pad: {lowest} m");
    assert!(highest > 1e-4 && highest < 0.01, "rose {highest} m");
}

#[test]
fn a_diverging_integration_ends_the_flight_and_names_the_step() {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/validation-vehicle.toml");
    let mut c = Case::from_path(&path).unwrap();
    c.simulation.integrator = sdps_core::integrate::IntegratorKind::Euler;
    c.simulation.step_s = 10.0;
    let flight = FlightSetup::from_case(&c).unwrap().run(false);
    let why = &flight.summary.end_reason;
    assert!(why.starts_with("failed: integration diverged at t = "), "{why}");
    assert!(
        why.contains("after a step of") && why.contains("smaller simulation.step_s"),
        "{why}"
    );
}
