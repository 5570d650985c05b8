//! The launch with rail guides: the slide until the forward guide leaves, the
//! tip-off about the aft guide, the rail exit when the aft guide leaves
//! (flight/tipoff.rs, docs/models/launch-rail.md), each against an independent
//! reference: conservation of energy, the closed-form angular acceleration of
//! a body pivoting about a point that slides along a line, the kinematics of the
//! guide's constraint, the 1-D rail equation, and RocketPy's guide-exit travels.

use nalgebra::Vector3;
use sdps_core::case::Case;
use sdps_core::dynamics::eom::SixDof;
use sdps_core::dynamics::models::{NoAero, NoThrust};
use sdps_core::dynamics::state;
use sdps_core::flight::history;
use sdps_core::flight::tipoff::{across_rail, TipOffSystem};
use sdps_core::flight::{EndReason, FlightSetup, Start};
use sdps_core::integrate::{Integrator, IntegratorKind, IntegratorSettings};
use std::path::Path;

const G0: f64 = 9.80665;

/// A 1.5 m rocket of 1.5 kg at ignition, guides at 0.6 and 1.4 m, on a 3 m rail.
struct Rocket {
    earth: &'static str,
    elevation_deg: f64,
    rail_length_m: f64,
    thrust_n: f64,
    burn_time_s: f64,
    cd: f64,
    cn_alpha_per_rad: f64,
    guides: Option<(f64, f64)>,
    /// Whether it has its motor (without: 1.4 kg, constant).
    motor: bool,
}

impl Default for Rocket {
    fn default() -> Self {
        Rocket {
            earth: "flat",
            elevation_deg: 85.0,
            rail_length_m: 3.0,
            thrust_n: 176.0,
            burn_time_s: 1.5,
            cd: 0.5,
            cn_alpha_per_rad: 10.0,
            guides: Some((0.6, 1.4)),
            motor: true,
        }
    }
}

impl Rocket {
    fn toml(&self) -> String {
        let guides = match self.guides {
            Some((fore, aft)) => format!("fore_guide_station_m = {fore}\naft_guide_station_m = {aft}"),
            None => String::new(),
        };
        let motor = if self.motor {
            format!(
                "[motor]\nkind = \"constant_thrust\"\nthrust_n = {}\nburn_time_s = {}\npropellant_mass_kg = 0.1\n\
                 propellant_cg_station_m = 1.35",
                self.thrust_n, self.burn_time_s
            )
        } else {
            String::new()
        };
        format!(
            r#"
name = "tip-off check"
[launch]
latitude_deg = 45.0
longitude_deg = 10.0
[launch.rail]
length_m = {length}
elevation_deg = {elevation}
azimuth_deg = 0.0
{guides}
[environment]
earth = "{earth}"
gravity = "constant"
[vehicle]
reference_diameter_m = 0.066
length_m = 1.5
[vehicle.mass]
mass_kg = 1.4
cg_station_m = 0.9
inertia_kg_m2 = [0.001, 0.25, 0.25]
[aerodynamics]
cd = {cd}
cn_alpha_per_rad = {cn_alpha}
cp_station_m = 1.15
{motor}
[simulation]
rtol = 1e-10
atol = 1e-10
max_time_s = 30.0
"#,
            length = self.rail_length_m,
            elevation = self.elevation_deg,
            earth = self.earth,
            cd = self.cd,
            cn_alpha = self.cn_alpha_per_rad,
        )
    }

    fn case(&self) -> Case {
        Case::from_toml_str(&self.toml(), Path::new(".")).unwrap()
    }

    fn setup(&self) -> FlightSetup {
        FlightSetup::from_case(&self.case()).unwrap()
    }
}

/// The rail direction (toward the nose) in Earth-fixed axes, as the runner builds it.
fn rail_direction_ecef(setup: &FlightSetup) -> Vector3<f64> {
    let Start::Rail(rail) = setup.start else {
        panic!("a rail start")
    };
    let (el, az) = (rail.elevation_deg.to_radians(), rail.azimuth_deg.to_radians());
    let dir_ned = Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), -el.sin());
    setup.pad.ned_from_ecef.transpose() * dir_ned
}

/// The tip-off system of a setup with the given models, its guide line
/// through the aft guide of the state y.
fn tip_off<'a>(setup: &'a FlightSetup, six: SixDof<'a>, t: f64, y: &[f64]) -> TipOffSystem<'a> {
    let aft = setup.start.rail_guides().unwrap().aft_station_m;
    let mut sys = TipOffSystem {
        six,
        direction_ecef: rail_direction_ecef(setup),
        guide_origin_ecef_m: Vector3::zeros(),
        guide_body_m: Vector3::new(-aft, 0.0, 0.0),
    };
    let e = sys.six.evaluate(t, y, None);
    sys.guide_origin_ecef_m = sys.guide_state(t, y, &e.mass.cg_body_m, &Vector3::zeros()).0;
    sys
}

/// The state on the pad, moved up the rail at `speed_m_s` (flat Earth: the
/// inertial frame is the Earth-fixed one).
fn sliding_state(setup: &FlightSetup, speed_m_s: f64) -> Vec<f64> {
    let mut y = setup.initial_state();
    let v = speed_m_s * rail_direction_ecef(setup);
    y[3..6].copy_from_slice(v.as_slice());
    y
}

/// Kinetic plus potential energy (constant gravity: V = -m g . r), J.
fn energy(sys: &TipOffSystem, t: f64, y: &[f64]) -> f64 {
    let e = sys.six.evaluate(t, y, None);
    let (v, w) = (state::velocity(y), state::rates(y));
    let kinetic = 0.5 * e.mass.mass_kg * v.norm_squared() + 0.5 * w.dot(&(e.mass.inertia_kg_m2 * w));
    kinetic - e.mass.mass_kg * e.gravitation_inertial_m_s2.dot(&state::position(y))
}

#[test]
fn tip_off_in_vacuum_conserves_energy_and_keeps_the_guide_on_the_rail() {
    // Released at the moment the forward guide is free, moving up a 30 deg
    // (from vertical) rail at 5 m/s, no thrust, no air, constant gravity: the
    // frictionless guide force is perpendicular to the guide's velocity, so it
    // does no work and T + V is constant. 0.6 s is long enough for the body to
    // turn through ~20 deg about the guide and slide back past its start.
    let rocket = Rocket {
        elevation_deg: 60.0,
        motor: false,
        ..Rocket::default()
    };
    let setup = rocket.setup();
    let six = SixDof {
        env: &setup.env,
        mass: setup.mass.as_ref(),
        aero: &NoAero,
        propulsion: &NoThrust,
        options: setup.options,
        last_evaluation: None,
    };
    let mut y = sliding_state(&setup, 5.0);
    let mut t = 0.0;
    let mut sys = tip_off(&setup, six, t, &y);
    let e0 = energy(&sys, t, &y);
    let kinetic0 = 0.5 * 1.4 * 25.0;
    let settings = IntegratorSettings {
        step_s: 1e-4,
        rtol: 1e-12,
        atol: 1e-12,
        min_step_s: 1e-12,
        max_step_s: 0.01,
    };
    let mut integ = Integrator::new(IntegratorKind::Dopri45, y.len(), settings).unwrap();
    let (mut worst_energy, mut worst_offset, mut turned) = (0.0f64, 0.0f64, 0.0f64);
    while t < 0.6 {
        integ.step(&mut sys, &mut t, &mut y, 0.6).unwrap();
        worst_energy = worst_energy.max((energy(&sys, t, &y) - e0).abs());
        let e = sys.six.evaluate(t, &y, None);
        worst_offset = worst_offset.max(sys.guide_offset_m(t, &y, &e));
        let along = (e.inertial_from_body * Vector3::x()).dot(&sys.direction_ecef);
        turned = turned.max(along.clamp(-1.0, 1.0).acos());
    }
    println!(
        "vacuum tip-off: |dE| <= {worst_energy:.3e} J of E_kin0 {kinetic0} J, guide offset <= {worst_offset:.3e} m, \
         turned {:.2} deg, {} steps",
        turned.to_degrees(),
        integ.accepted_steps()
    );
    // The body really turns (so the test exercises the constraint force) ...
    assert!(turned.to_degrees() > 5.0);
    // ... and with rtol = atol = 1e-12 over ~100 steps the global error of the
    // states stays near 1e-10 of their scale: 1e-9 of the initial kinetic
    // energy is an order of margin above it, and orders below the work a
    // constraint force with a component along the motion would do (m g d ~ 7 J).
    assert!(worst_energy < 1e-9 * kinetic0, "energy drift {worst_energy:e} J");
    // The guide stays on its line to the integration's error (the body's
    // motion across the rail is ~0.1 m by the end).
    assert!(worst_offset < 1e-8, "guide off its line by {worst_offset:e} m");
}

#[test]
fn initial_angular_acceleration_matches_the_pivot_on_a_sliding_point() {
    // At the start of the tip-off (body along the rail, no rotation relative to
    // the flat, non-rotating Earth, no wind so the air is along the axis), the
    // thrust and the drag act along the axis through the guide and make no
    // moment about it, and only gravity's component across the rail turns the
    // body. For the pivot G sliding along the rail with its acceleration across
    // the rail zero, the CG a distance d ahead of G:
    //   m d phi'' = m g sin(theta) + N  (across the rail, at the CG)
    //   I_t phi'' = -N d                 (the guide force N about the CG)
    // so phi'' = m g sin(theta) d / (I_t + m d^2), theta the rail's angle from
    // vertical, the nose dropping toward the low side (negative pitch rate for
    // a rail leaning north with zero roll).
    for (elevation_deg, speed_m_s, t) in [(85.0, 21.0, 0.2), (60.0, 5.0, 0.05), (89.0, 30.0, 1.0)] {
        let rocket = Rocket {
            elevation_deg,
            ..Rocket::default()
        };
        let setup = rocket.setup();
        let motor = setup.motor.as_ref().unwrap();
        let six = SixDof {
            env: &setup.env,
            mass: setup.mass.as_ref(),
            aero: setup.aero.as_ref(),
            propulsion: motor.as_propulsion(),
            options: setup.options,
            last_evaluation: None,
        };
        let y = sliding_state(&setup, speed_m_s);
        let sys = tip_off(&setup, six, t, &y);
        let e = sys.evaluate(t, &y, None);
        assert!(e.propulsion.thrust_body_n.x > 100.0, "the motor burns");
        let theta = (90.0 - elevation_deg).to_radians();
        let m = e.mass.mass_kg;
        let d = setup.start.rail_guides().unwrap().aft_station_m - e.mass.cg_station_m();
        let i_t = e.mass.inertia_kg_m2[(1, 1)];
        let expected = -m * G0 * theta.sin() * d / (i_t + m * d * d);
        let got = e.omega_dot_body_rad_s2;
        println!(
            "rail {elevation_deg} deg, t {t} s: q_dot {:.12e} rad/s^2 (closed form {expected:.12e}), p_dot {:.1e}, r_dot {:.1e}",
            got.y, got.x, got.z
        );
        // The same arithmetic by another route: round-off only, far below 1e-9.
        assert!((got.y / expected - 1.0).abs() < 1e-9);
        assert!(got.x.abs() < 1e-12 && got.z.abs() < 1e-9 * expected.abs());
    }
}

/// d/dt of f(t, y(t)) by central differences along the derivative dy (second
/// order in h).
fn rate_along<F: Fn(f64, &[f64]) -> Vector3<f64>>(f: F, t: f64, y: &[f64], dy: &[f64], h: f64) -> Vector3<f64> {
    let step = |s: f64| -> Vec<f64> { y.iter().zip(dy).map(|(a, b)| a + s * b).collect() };
    (f(t + h, &step(h)) - f(t - h, &step(-h))) / (2.0 * h)
}

#[test]
fn guide_acceleration_across_the_rail_is_zero_on_the_rotating_earth() {
    // The constraint's kinematics, checked by differentiating the guide's
    // Earth-relative velocity numerically along the computed derivative: its
    // rate across the rail must vanish, whatever the state. On the rotating
    // WGS 84 Earth, 30 m/s up the rail and a body pitching and yawing at 0.2 and
    // -0.1 rad/s, the Coriolis (~4e-3 m/s^2), centrifugal (~3e-2 m/s^2) and
    // w x (w x d) (~3e-2 m/s^2) terms are each far above the tolerance.
    let rocket = Rocket {
        earth: "wgs84",
        ..Rocket::default()
    };
    let setup = rocket.setup();
    let motor = setup.motor.as_ref().unwrap();
    let six = SixDof {
        env: &setup.env,
        mass: setup.mass.as_ref(),
        aero: setup.aero.as_ref(),
        propulsion: motor.as_propulsion(),
        options: setup.options,
        last_evaluation: None,
    };
    let t = 0.3;
    let mut y = setup.initial_state();
    // 30 m/s up the rail relative to the Earth, at t = 0 where ECI and ECEF coincide.
    let u = rail_direction_ecef(&setup);
    let w_earth = Vector3::new(0.0, 0.0, sdps_core::env::earth::WGS84_OMEGA_RAD_S);
    let v_i = 30.0 * u + w_earth.cross(&state::position(&y));
    y[3..6].copy_from_slice(v_i.as_slice());
    let sys = tip_off(&setup, six, 0.0, &y);
    y[11] += 0.2;
    y[12] -= 0.1;
    let mut dy = vec![0.0; y.len()];
    sys.evaluate(t, &y, Some(&mut dy));
    // The guide's velocity includes the CG's motion through the structure (the
    // propellant aft of the CG burns): the system's own differences of the
    // mass model, at each point of the outer difference.
    let guide_velocity = |tt: f64, yy: &[f64]| {
        let mut d = vec![0.0; yy.len()];
        let e = sys.evaluate(tt, yy, Some(&mut d));
        let (cg_rate, _) = sys.cg_motion_body(tt, yy, &d, &e);
        sys.guide_state(tt, yy, &e.mass.cg_body_m, &cg_rate).1
    };
    let a_rel = rate_along(guide_velocity, t, &y, &dy, 1e-3);
    let (n1, n2) = across_rail(&u);
    let across = n1.dot(&a_rel).hypot(n2.dot(&a_rel));
    println!(
        "guide acceleration across the rail {across:.3e} m/s^2, along {:.3} m/s^2",
        u.dot(&a_rel)
    );
    // Truncation error h^2/6 |d3v/dt3| ~ 2e-7 * 1e-2 m/s^4 across the rail and the
    // round-off of differencing velocities of ~330 m/s (the Earth's rotation at
    // the pad): 1e-16 * 330 / 2e-3 ~ 2e-11 m/s^2, with the inner differences of
    // the CG's rate (~1e-12 m/s) adding 1e-12 / 2e-3. 1e-7 m/s^2 leaves a
    // margin and is four orders below the smallest term the constraint must
    // balance (2 w x d', 2 x 0.2 rad/s x 0.02 m/s = 8e-3 m/s^2).
    assert!(across < 1e-7, "across-rail guide acceleration {across:e} m/s^2");
    assert!(u.dot(&a_rel) > 50.0, "the guide accelerates up the rail");
}

/// The CG's station of the test rocket with propellant m_p left, m: 1.4 kg at
/// 0.9 m and the propellant at 1.35 m.
fn cg_station_m(propellant_kg: f64) -> f64 {
    (1.4 * 0.9 + propellant_kg * 1.35) / (1.4 + propellant_kg)
}

/// The 1-D rail equation of a constant-thrust, drag-free rocket (1.5 kg, 0.1 kg
/// of propellant) during its burn: the time at which its CG has travelled s, or
/// with `structure` its structure: the CG's travel s_cg(t) plus the CG's motion
/// forward through the structure, cg(t) - cg(0).
fn rail_time(thrust_n: f64, burn_s: f64, elevation_deg: f64, s: f64, structure: bool) -> f64 {
    let m0 = 1.5;
    let mdot = 0.1 / burn_s;
    let c = thrust_n / mdot;
    let g_along = G0 * elevation_deg.to_radians().sin();
    let travel = |t: f64| {
        let m = m0 - mdot * t;
        let shift = if structure {
            cg_station_m(m - 1.4) - cg_station_m(0.1)
        } else {
            0.0
        };
        c * (t - (m / mdot) * (m0 / m).ln()) - 0.5 * g_along * t * t + shift
    };
    let (mut lo, mut hi) = (0.0, burn_s);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if travel(mid) < s {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn the_guides_leave_where_rocketpy_says_and_the_tip_off_rate_has_the_closed_forms_size() {
    // A 1.5 m rocket leaving a 5 deg rail at ~25 m/s. The forward guide (0.6 m)
    // leaves after L - (1.5 - 0.6) = 2.1 m of travel, the aft one (1.4 m) after
    // L - (1.5 - 1.4) = 2.9 m (RocketPy's effective_1rl, effective_2rl). Without
    // drag the slide is the 1-D rail equation, and the tip-off moves the CG
    // along the rail as the slide would but for a d (1 - cos phi) ~ 1e-7 m
    // (the guides' travel is the structure's, the CG's less the CG's ~4 mm
    // forward motion through it by then).
    let rocket = Rocket {
        cd: 0.0,
        ..Rocket::default()
    };
    let setup = rocket.setup();
    let flight = setup.run(true);
    let s = &flight.summary;
    let t_fore = rail_time(176.0, 1.5, 85.0, 2.1, true);
    let t_aft = rail_time(176.0, 1.5, 85.0, 2.9, true);
    let (fore, exit) = (s.fore_guide_exit_time_s.unwrap(), s.rail_exit_time_s.unwrap());
    println!(
        "forward guide leaves at {fore:.7} s (1-D rail {t_fore:.7}), {:.4} m/s; aft guide at {exit:.7} s ({t_aft:.7}), \
         {:.4} m/s; tip-off {:.2} ms, rate {:.4} deg/s, turned {:.5} deg",
        s.fore_guide_exit_speed_m_s.unwrap(),
        s.rail_exit_speed_m_s.unwrap(),
        (exit - fore) * 1e3,
        s.tip_off_rate_deg_s.unwrap(),
        s.tip_off_attitude_change_deg.unwrap()
    );
    // Events are located to 1e-6 s (EVENT_TOL_S); the bisection above is exact.
    assert!((fore - t_fore).abs() < 2e-6);
    assert!((exit - t_aft).abs() < 2e-6);
    let names: Vec<&str> = flight.events.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(&names[..2], &["fore_guide_exit", "rail_exit"]);

    // The closed form's rate after the tip-off's duration: omega = phi''_0 dt,
    // with the mass, CG and inertia when the forward guide left (history row).
    let row = |time: f64| {
        flight
            .history
            .rows()
            .iter()
            .find(|r| (r[0] - time).abs() < 1e-12)
            .copied()
            .unwrap()
    };
    let at_fore = row(fore);
    let m = at_fore[history::column("mass_kg")];
    // The mass model as the reference assumes it (propellant burnt at a constant rate).
    let cg_expected = cg_station_m(m - 1.4);
    assert!((at_fore[history::column("cg_station_m")] - cg_expected).abs() < 1e-12);
    let d = 1.4 - at_fore[history::column("cg_station_m")];
    let i_t = at_fore[history::column("iyy_kg_m2")];
    let theta = 5f64.to_radians();
    let phi_ddot = m * G0 * theta.sin() * d / (i_t + m * d * d);
    let dt = exit - fore;
    let rate = phi_ddot * dt;
    let turned = 0.5 * phi_ddot * dt * dt;
    // What the closed form leaves out: the thrust's specific force F/m ~ 117
    // m/s^2 tips the body further once it has turned (the term (F/m) sin(phi)
    // beside g sin(theta) = 0.85 m/s^2 in the pivot's moment), ~ (F/m) phi/3 /
    // (g sin theta) ~ 3 % of the rate over the tip-off, and the normal force of
    // the small angle of attack (~1e-3 rad: ~0.01 N m against 0.6 N m). 10 %
    // bounds both with a margin; a sign or a factor-2 error fails.
    let (got_rate, got_turned) = (s.tip_off_rate_deg_s.unwrap(), s.tip_off_attitude_change_deg.unwrap());
    println!(
        "closed form: rate {:.4} deg/s, turned {:.5} deg",
        rate.to_degrees(),
        turned.to_degrees()
    );
    assert!((got_rate / rate.to_degrees() - 1.0).abs() < 0.1);
    assert!((got_turned / turned.to_degrees() - 1.0).abs() < 0.1);
    // Small: a few deg/s for a vehicle leaving at ~25 m/s.
    assert!(got_rate < 5.0);
    // The sign: the nose drops toward the low side of the rail, which leans
    // north: a negative pitch rate, the pitch below the rail's 85 deg.
    let at_exit = row(exit);
    assert!(at_exit[history::column("q_deg_s")] < 0.0);
    assert!((at_exit[history::column("q_deg_s")].abs() / got_rate - 1.0).abs() < 1e-6);
    assert!((85.0 - at_exit[history::column("pitch_deg")] - got_turned).abs() < 1e-6);
    assert!(!matches!(flight.end_reason, EndReason::Failed(_)));
    assert!(!s.warnings.iter().any(|w| w.code == "large_tip_off"));
}

#[test]
fn without_guides_the_rail_exit_is_the_whole_length_and_no_tip_off_is_reported() {
    let rocket = Rocket {
        cd: 0.0,
        guides: None,
        ..Rocket::default()
    };
    let setup = rocket.setup();
    let flight = setup.run(false);
    let s = &flight.summary;
    // Without guides length_m is the travel to the rail exit (the rail equation at 3 m).
    let t_exit = rail_time(176.0, 1.5, 85.0, 3.0, false);
    assert!((s.rail_exit_time_s.unwrap() - t_exit).abs() < 2e-6);
    assert!(s.fore_guide_exit_time_s.is_none() && s.tip_off_rate_deg_s.is_none());
    assert!(!flight.events.iter().any(|e| e.name == "fore_guide_exit"));
}

#[test]
fn a_vehicle_that_stalls_in_the_tip_off_ends_as_fallen_back_on_the_rail() {
    // A 19 N motor burning 1.1 s barely lifts the 1.5 kg vehicle: it coasts up
    // past the forward guide's exit (2.1 m of structure travel) but not to the
    // aft guide's (2.9 m), slides back and ends when the forward guide would
    // meet the rail again, having turned far about the aft guide meanwhile.
    // The reference: without air forces (cd = cn_alpha = 0) after burnout the rail's force is
    // across the rail, so the CG's travel along it is the 1-D coast
    // s(t) = s_b + v_b (t - t_b) - g cos(theta) (t - t_b)^2 / 2 exactly, and the
    // guide, |d| = 0.5 m behind the CG, is back where it was when the forward
    // guide left when s(t_end) - s(t_fore) = |d| (cos(phi_end) - 1).
    let rocket = Rocket {
        cd: 0.0,
        cn_alpha_per_rad: 0.0,
        thrust_n: 19.0,
        burn_time_s: 1.1,
        ..Rocket::default()
    };
    let (m0, mdot, tb): (f64, f64, f64) = (1.5, 0.1 / 1.1, 1.1);
    let c = 19.0 / mdot;
    let g_along = G0 * 85f64.to_radians().sin();
    let mb = m0 - mdot * tb;
    let v_b = c * (m0 / mb).ln() - g_along * tb;
    let s_b = c * (tb - (mb / mdot) * (m0 / mb).ln()) - 0.5 * g_along * tb * tb;
    let cg_travel = |t: f64| s_b + v_b * (t - tb) - 0.5 * g_along * (t - tb).powi(2);
    // The structure's travel is the CG's plus the CG's shift through it (fixed after burnout).
    let shift = cg_station_m(0.0) - cg_station_m(0.1);
    let peak = s_b + shift + v_b * v_b / (2.0 * g_along);
    assert!(
        s_b + shift < 2.1 && peak > 2.1 && peak < 2.9,
        "the test's premise: burnout at {s_b} m, the peak at {peak} m"
    );

    let setup = rocket.setup();
    let flight = setup.run(true);
    let s = &flight.summary;
    let (t_fore, t_end) = (s.fore_guide_exit_time_s.unwrap(), s.flight_time_s);
    let u = rail_direction_ecef(&setup);
    let y0 = setup.initial_state();
    let y = &flight.final_state;
    let travel_end = (state::position(y) - state::position(&y0)).dot(&u);
    let phi_end = (state::attitude(y) * Vector3::x()).dot(&u).clamp(-1.0, 1.0).acos();
    let d = 1.4 - cg_station_m(0.0);
    let guide_travel = cg_travel(t_end) - cg_travel(t_fore) - d * (phi_end.cos() - 1.0);
    println!(
        "{:?} at {t_end:.6} s, forward guide out at {t_fore:.6} s, peak {peak:.4} m; CG travel {travel_end:.9} m \
         (1-D coast {:.9} m), turned {:.2} deg, guide travel since the forward guide left {guide_travel:.2e} m",
        flight.end_reason,
        cg_travel(t_end),
        phi_end.to_degrees()
    );
    assert_eq!(flight.end_reason, EndReason::FellBackOnRail);
    assert!(s.rail_exit_time_s.is_none());
    assert!(t_fore > tb, "the forward guide leaves in the coast");
    assert!(flight.final_state.iter().all(|v| v.is_finite()));
    let names: Vec<&str> = flight.events.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(names.last(), Some(&"fell_back_on_rail"));
    // rtol = atol = 1e-10 over ~0.7 s: the CG's travel is held to ~1e-8 m; 1e-6 m
    // is a margin over it and far below what a force along the rail would do
    // (the slightest friction, 1e-3 g over 0.6 s, moves it by 2e-3 m).
    assert!((travel_end - cg_travel(t_end)).abs() < 1e-6);
    // The end is located to 1e-6 s at a guide speed of ~2 m/s.
    assert!(guide_travel.abs() < 1e-5);
    // The body turned far about the guide: the tip-off's turn is reported and warned of.
    assert!((s.tip_off_attitude_change_deg.unwrap() - phi_end.to_degrees()).abs() < 1e-9);
    assert!(phi_end.to_degrees() > 1.0);
    assert!(s.warnings.iter().any(|w| w.code == "large_tip_off"));
}

#[test]
fn the_guide_keys_are_checked() {
    let base = Rocket::default().toml();
    let with = |from: &str, to: &str| {
        let text = base.replace(from, to);
        assert_ne!(text, base);
        Case::from_toml_str(&text, Path::new(".")).unwrap_err().to_string()
    };
    let cases = [
        // Only one of the two stations.
        ("aft_guide_station_m = 1.4", "", "launch.rail.fore_guide_station_m"),
        // The aft guide ahead of the forward one.
        (
            "aft_guide_station_m = 1.4",
            "aft_guide_station_m = 0.5",
            "launch.rail.aft_guide_station_m",
        ),
        // The aft guide beyond the vehicle's aft end (1.5 m).
        (
            "aft_guide_station_m = 1.4",
            "aft_guide_station_m = 1.6",
            "launch.rail.aft_guide_station_m",
        ),
        // A forward station ahead of the nose tip.
        (
            "fore_guide_station_m = 0.6",
            "fore_guide_station_m = -0.1",
            "launch.rail.fore_guide_station_m",
        ),
        // A rail shorter than the aft end to the forward guide (0.9 m).
        ("length_m = 3", "length_m = 0.8", "launch.rail.length_m"),
    ];
    for (from, to, key) in cases {
        let message = with(from, to);
        println!("{message}");
        assert!(message.contains(key), "{message}");
        assert_eq!(message.lines().count(), 1);
    }
    // The aft end comes from the case: the vehicle's length.
    let guides = Rocket::default().setup().start.rail_guides().unwrap();
    assert_eq!(
        (guides.fore_station_m, guides.aft_station_m, guides.aft_end_station_m),
        (0.6, 1.4, 1.5)
    );
}

#[test]
fn the_tip_off_on_the_rotating_earth_matches_the_flat_one() {
    // The same rocket on the rotating WGS 84 Earth, its rail leaning north. The
    // rates are taken relative to the Earth, so the tip-off differs from the flat,
    // non-rotating Earth's only by the Coriolis force of the climb, 2 W cos(lat)
    // v ~ 3e-3 m/s^2 toward the west (the centrifugal force is part of the
    // plumb-line gravity, g0 along the local vertical, in both). The Coriolis force turns the body
    // like gravity's component across the rail (0.85 m/s^2, toward the north)
    // but at a right angle to it, so the magnitudes add in quadrature:
    // (3e-3 / 0.85)^2 / 2 ~ 6e-6. 1e-4 bounds that. Leaving the Earth's rate in
    // the reported rate (5e-5 rad/s across the axis, 0.15 %) would fail.
    let flat = Rocket::default().setup().run(false).summary;
    let round = Rocket {
        earth: "wgs84",
        ..Rocket::default()
    }
    .setup()
    .run(false)
    .summary;
    let (a, b) = (flat.tip_off_rate_deg_s.unwrap(), round.tip_off_rate_deg_s.unwrap());
    let (ta, tb) = (
        flat.tip_off_attitude_change_deg.unwrap(),
        round.tip_off_attitude_change_deg.unwrap(),
    );
    println!("tip-off rate flat {a:.5} deg/s, WGS 84 {b:.5} deg/s; turned {ta:.6} / {tb:.6} deg");
    assert!((b / a - 1.0).abs() < 1e-4);
    assert!((tb / ta - 1.0).abs() < 1e-4);
}

#[test]
fn guide_exit_travels_are_rocketpys_effective_rail_lengths() {
    // RocketPy's own test of effective_1rl / effective_2rl (Calisto: a 5.2 m
    // rail, buttons at +0.082 and -0.618 m and the nozzle at -1.373 m, tail to
    // nose): 5.2 - 1.455 = 3.745 m and 5.2 - 0.755 = 4.445 m. As stations aft
    // of a nose tip 1.0 m above RocketPy's origin:
    let nose = 1.0;
    let rail = sdps_core::flight::Rail {
        length_m: 5.2,
        elevation_deg: 85.0,
        azimuth_deg: 0.0,
        guides: Some(sdps_core::flight::RailGuides {
            fore_station_m: nose - 0.082,
            aft_station_m: nose + 0.618,
            aft_end_station_m: nose + 1.373,
        }),
    };
    // Sums of a few decimals: round-off only.
    assert!((rail.slide_travel_m() - 3.745).abs() < 1e-12);
    assert!((rail.exit_travel_m() - 4.445).abs() < 1e-12);
    let bare = sdps_core::flight::Rail { guides: None, ..rail };
    assert_eq!((bare.slide_travel_m(), bare.exit_travel_m()), (5.2, 5.2));
}

#[test]
fn the_directions_across_the_rail_are_orthonormal_to_it() {
    for u in [
        Vector3::new(0.0, 0.0, -1.0),
        Vector3::new(0.087, 0.0, -0.996).normalize(),
        Vector3::new(0.3, -0.4, 0.5).normalize(),
        Vector3::new(1.0, 0.0, 0.0),
    ] {
        let (n1, n2) = across_rail(&u);
        for (a, b) in [(n1, u), (n2, u), (n1, n2)] {
            assert!(a.dot(&b).abs() < 1e-15);
        }
        assert!((n1.norm() - 1.0).abs() < 1e-15 && (n2.norm() - 1.0).abs() < 1e-15);
    }
}
