//! The hybrid motor as a case section, in a static fire and in flight.
//!
//! References: conservation laws (consumed propellant = integral of the
//! reported flows; impulse = integral of the thrust, by an independent
//! quadrature of the recorded series), the nozzle's pressure term
//! (F(p_a1) - F(p_a2) = (p_a2 - p_a1) A_e at equal chamber state, Sutton &
//! Biblarz eq. 3-29), and the tank's thermodynamics (pressure falls in an
//! adiabatic blowdown; vapour only after liquid runout).

use sdps_core::case::Case;
use sdps_core::flight::FlightSetup;
use sdps_core::reports::static_fire::{self, StaticFireOptions, COLUMNS};
use sdps_core::SdpsError;
use std::path::{Path, PathBuf};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn phoenix() -> Case {
    Case::from_path(&examples().join("phoenix-hybrid.toml")).unwrap()
}

fn col(name: &str) -> usize {
    COLUMNS.iter().position(|c| *c == name).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn field_of(e: &SdpsError) -> String {
    match e {
        SdpsError::InvalidValue { field, .. } => field.clone(),
        other => other.to_string(),
    }
}

fn phoenix_text() -> String {
    std::fs::read_to_string(examples().join("phoenix-hybrid.toml")).unwrap()
}

/// The example with `key = old` replaced by `key = new` (a line of the file).
fn variant(old: &str, new: &str) -> Result<Case, SdpsError> {
    let text = phoenix_text();
    assert!(text.contains(old), "{old} not in the example");
    Case::from_toml_str(&text.replacen(old, new, 1), &examples())
}

/// Trapezoidal integral of column `c` over time.
fn trapezoid(rows: &[[f64; COLUMNS.len()]], c: usize) -> f64 {
    rows.windows(2)
        .map(|w| 0.5 * (w[0][c] + w[1][c]) * (w[1][0] - w[0][0]))
        .sum()
}

#[test]
fn static_fire_conserves_mass_and_impulse() {
    let fire = static_fire::fire_case(&phoenix(), Some(101_325.0)).unwrap();
    let s = &fire.summary;
    // Consumed (loaded minus left, from the states) = integral of the reported flows.
    // Integrated together by the same DOPRI5 steps; agreement to 1e-7 (tolerance of
    // the integrator, rtol 1e-8, on ~30 kg).
    assert!(rel(s.oxidizer_consumed_kg.unwrap(), s.oxidizer_flow_integral_kg.unwrap()) < 1e-7);
    assert!(rel(s.fuel_consumed_kg.unwrap(), s.fuel_flow_integral_kg.unwrap()) < 1e-6);
    // The reported total impulse against an independent quadrature of the
    // recorded thrust (rows every 0.02 s; trapezoid error ~ h^2 F'' T / 12 < 1e-4).
    let quad = trapezoid(&fire.rows, col("thrust_n"));
    assert!(rel(quad, s.total_impulse_ns) < 1e-4, "{quad} vs {}", s.total_impulse_ns);
    // Average thrust and Isp follow from the totals.
    assert!(rel(s.average_thrust_n * s.burn_time_s, s.total_impulse_ns) < 1e-12);
    let isp = s.total_impulse_ns / (9.80665 * s.propellant_mass_kg);
    assert!(rel(isp, s.specific_impulse_s.unwrap()) < 1e-6);
    // The exported curve (61 points, linear) carries the same impulse to 0.5 %.
    assert!(rel(fire.curve.total_impulse_ns(), s.total_impulse_ns) < 5e-3);
    assert!(rel(fire.curve.burn_time_s(), s.burn_time_s) < 1e-12);
    // The design targets of the example: about 2500 N for about 25 s from 30 kg N2O + 6 kg paraffin.
    assert!((2300.0..2700.0).contains(&s.average_thrust_n), "{}", s.average_thrust_n);
    assert!((23.0..28.0).contains(&s.burn_time_s), "{}", s.burn_time_s);
    assert!(rel(s.fuel_loaded_kg.unwrap(), 6.0) < 0.02);
    assert!(fire.warnings.is_empty(), "{:?}", fire.warnings);
}

#[test]
fn tank_pressure_falls_and_vapour_follows_runout() {
    // A thicker web burns longer than the liquid lasts: the vapour phase is seen.
    let case = variant("outer_diameter_m = 0.150", "outer_diameter_m = 0.170").unwrap();
    let fire = static_fire::fire_case(&case, Some(101_325.0)).unwrap();
    let runout = fire.summary.liquid_runout_time_s.expect("liquid runout before burnout");
    assert!(runout < fire.summary.burn_time_s);
    let burning: Vec<_> = fire.rows.iter().filter(|r| r[col("burning")] > 0.5).collect();
    for w in burning.windows(2) {
        // Adiabatic blowdown: the tank pressure falls monotonically.
        assert!(
            w[1][col("tank_pressure_pa")] < w[0][col("tank_pressure_pa")],
            "t {}",
            w[1][0]
        );
    }
    for r in &burning {
        let (liquid, vapour, total) = (
            r[col("oxidizer_liquid_mass_kg")],
            r[col("oxidizer_vapour_mass_kg")],
            r[col("oxidizer_mass_kg")],
        );
        assert!((liquid + vapour - total).abs() < 1e-9 * total);
        if r[0] < runout - 1e-6 {
            assert!(liquid > 0.0, "liquid before runout at t {}", r[0]);
        } else if r[0] > runout + 1e-6 {
            assert_eq!(liquid, 0.0, "no liquid after runout at t {}", r[0]);
        }
    }
    assert!(
        fire.summary.burnout_reason.starts_with("oxidizer exhausted"),
        "{}",
        fire.summary.burnout_reason
    );
    // Less thrust on vapour than on liquid: the injector flow drops at runout.
    let f = |t: f64| fire.rows.iter().find(|r| r[0] >= t).unwrap()[col("thrust_n")];
    assert!(f(runout + 0.1) < 0.5 * f(runout - 0.1));
}

#[test]
fn thrust_gains_the_pressure_term_at_lower_ambient_pressure() {
    let case = phoenix();
    let sea = static_fire::fire_case(&case, Some(101_325.0)).unwrap();
    let high = static_fire::fire_case(&case, Some(30_000.0)).unwrap();
    let ae = std::f64::consts::PI * 0.062f64.powi(2) / 4.0;
    let expected = (101_325.0 - 30_000.0) * ae;
    // The chamber state does not depend on the ambient pressure while the nozzle
    // chokes, so at equal times F(30 kPa) - F(101 kPa) = (101325 - 30000) A_e
    // (Sutton & Biblarz eq. 3-29); the two integrations agree to ~1e-8.
    let mut compared = 0;
    for (a, b) in sea.rows.iter().zip(&high.rows) {
        if a[col("burning")] < 0.5 || (a[0] - b[0]).abs() > 1e-12 || a[0] > sea.summary.burn_time_s - 0.05 {
            continue;
        }
        let d = b[col("thrust_n")] - a[col("thrust_n")];
        assert!((d - expected).abs() < 1e-3 * expected, "t {}: {d} vs {expected}", a[0]);
        assert!(rel(a[col("chamber_pressure_pa")], b[col("chamber_pressure_pa")]) < 1e-6);
        compared += 1;
    }
    assert!(compared > 1000, "{compared}");
}

#[test]
fn flight_integrates_the_motor_with_its_events() {
    let case = phoenix();
    let setup = FlightSetup::from_case(&case).unwrap();
    let flight = setup.run(true);
    let fire = static_fire::fire_case(&case, Some(101_325.0)).unwrap();
    let s = &flight.summary;
    // The same chamber evolution as on the stand (the flows do not depend on the
    // ambient pressure while the nozzle chokes): the same burn-through time.
    let tb = s.burnout_time_s.expect("burnout event");
    assert!(
        (tb - fire.summary.burn_time_s).abs() < 1e-4,
        "{tb} vs {}",
        fire.summary.burn_time_s
    );
    let names: Vec<&str> = flight.events.iter().map(|e| e.name.as_str()).collect();
    assert!(names.contains(&"burnout"), "{names:?}");
    // Conservation inside the flight: the expelled-mass states (integrals of the
    // flows) equal the propellant the motor states say is gone.
    let y = &flight.final_state;
    let motor = match setup.motor.as_ref().unwrap() {
        sdps_core::flight::motor::Motor::Hybrid(h) => &h.motor,
        _ => unreachable!(),
    };
    let n = 13;
    let tank = motor
        .tank
        .evaluate(&sdps_core::propulsion::TankState {
            n2o_mass_kg: y[n],
            internal_energy_j: y[n + 1],
        })
        .unwrap();
    let ox_used = 30.0 - (tank.liquid_mass_kg + tank.vapour_mass_kg);
    assert!(rel(ox_used, y[n + 4]) < 1e-7, "{ox_used} vs {}", y[n + 4]);
    let g = &motor.config.grain;
    let fuel_used = g.fuel_mass_kg(g.initial_port_radius_m) - g.fuel_mass_kg(y[n + 2]);
    assert!(rel(fuel_used, y[n + 5]) < 1e-6, "{fuel_used} vs {}", y[n + 5]);
    // Impulse: the integrated state against the recorded history's thrust.
    let h = flight.history.rows();
    let (ti, fi) = (
        sdps_core::flight::history::column("time_s"),
        sdps_core::flight::history::column("thrust_n"),
    );
    let mut quad = 0.0;
    for w in h.windows(2) {
        if w[1][ti] > w[0][ti] {
            quad += 0.5 * (w[0][fi] + w[1][fi]) * (w[1][ti] - w[0][ti]);
        }
    }
    let total = s.total_impulse_ns.unwrap();
    assert!(rel(quad, total) < 2e-3, "{quad} vs {total}");
    // Thrust rises with altitude by exactly the pressure term at equal chamber state.
    let (pi, mi) = (
        sdps_core::flight::history::column("pressure_pa"),
        sdps_core::flight::history::column("mass_kg"),
    );
    let ae = std::f64::consts::PI * 0.062f64.powi(2) / 4.0;
    let mut compared = 0;
    for r in &h {
        let t = r[ti];
        if t <= 1.0 || t > tb - 0.1 || (t * 10.0 - (t * 10.0).round()).abs() > 1e-6 {
            continue;
        }
        let stand = fire.rows.iter().find(|x| (x[0] - t).abs() < 1e-9).unwrap();
        let d = r[fi] - stand[col("thrust_n")];
        let expected = (101_325.0 - r[pi]) * ae;
        assert!(
            (d - expected).abs() < 1e-6 * stand[col("thrust_n")] + 1e-3,
            "t {t}: {d} vs {expected}"
        );
        compared += 1;
    }
    assert!(compared > 200, "{compared}");
    // The vehicle's mass follows the motor: full at lift-off, dry + leftover vapour at the end.
    let m0 = h[0][mi];
    assert!(
        rel(m0, 36.0 + 30.0 + g.fuel_mass_kg(g.initial_port_radius_m)) < 1e-12,
        "{m0}"
    );
    let m_end = h.last().unwrap()[mi];
    assert!(
        rel(m_end, 36.0 + 30.0 - y[n + 4] + g.fuel_mass_kg(y[n + 2])) < 1e-9,
        "{m_end}"
    );
    // More impulse in flight than on the stand at sea level (the pressure term grows).
    assert!(total > fire.summary.total_impulse_ns);
}

#[test]
fn mass_model_rates_match_the_motor_flows() {
    let case = phoenix();
    let setup = FlightSetup::from_case(&case).unwrap();
    let sdps_core::flight::motor::Motor::Hybrid(h) = setup.motor.as_ref().unwrap() else {
        unreachable!()
    };
    let mass = sdps_core::build::mass(&case).unwrap();
    use sdps_core::dynamics::models::Propulsion;
    let mut y = h.initial();
    let runout = h.motor.tank.runout;
    // Mid-burn, two-phase; and after runout, vapour only.
    for (m, u, r) in [
        (
            0.5 * (y[0] + runout.n2o_mass_kg),
            0.5 * (y[1] + runout.internal_energy_j),
            0.05,
        ),
        (0.9 * runout.n2o_mass_kg, 0.0, 0.06),
    ] {
        (y[0], y[1], y[2]) = (m, u, r);
        let mut d = [0.0; 6];
        let p = h.evaluate(1.0, &y, 101_325.0, &mut d);
        let st = mass.state(p.propellant.as_ref().expect("a hybrid motor reports its propellant"));
        // d(mass)/dt of the placed propellant = -(oxidizer + fuel flow).
        assert!(
            rel(st.mass_rate_kg_s, -p.mass_flow_kg_s) < 1e-9,
            "{} vs {}",
            st.mass_rate_kg_s,
            p.mass_flow_kg_s
        );
        assert!(rel(st.props.mass_kg, 36.0 + p.propellant_mass_kg) < 1e-12);
    }
}

#[test]
fn bad_motor_input_names_the_field() {
    let cases = [
        (
            "throat_diameter_m = 0.031",
            "throat_diameter_m = -0.031",
            "motor.nozzle.throat_diameter_m",
        ),
        (
            "exit_diameter_m = 0.062",
            "exit_diameter_m = -0.062",
            "motor.nozzle.exit_diameter_m",
        ),
        ("volume_m3 = 0.040", "volume_m3 = -0.040", "motor.tank.volume_m3"),
        (
            "hole_diameter_m = 0.00155",
            "hole_diameter_m = 0.0",
            "motor.injector.hole_diameter_m",
        ),
        (
            "port_diameter_m = 0.064",
            "port_diameter_m = 0.030",
            "motor.nozzle.throat_diameter_m",
        ),
        ("n2o_mass_kg = 30.0", "n2o_mass_kg = 0.0", "motor.tank.n2o_mass_kg"),
        ("n2o_mass_kg = 30.0", "n2o_mass_kg = 40.0", "motor.tank.n2o_mass_kg"),
        (
            "temperature_k = 288.15",
            "temperature_k = 320.0",
            "motor.tank.temperature_k",
        ),
        (
            "port_diameter_m = 0.064",
            "port_diameter_m = 0.2",
            "motor.grain.port_diameter_m",
        ),
        ("cd = 0.66", "cd = 1.5", "motor.injector.cd"),
    ];
    for (old, new, key) in cases {
        let e = variant(old, new).unwrap_err();
        assert_eq!(field_of(&e), key, "{new}: {e}");
        assert!(e.to_string().starts_with(key), "{e}");
    }
    // Unknown names are serde errors naming the key path and the choices.
    for (old, new, key) in [
        (
            "propellant = \"paraffin\"",
            "propellant = \"lox\"",
            "motor.grain.propellant",
        ),
        ("model = \"dyer\"", "model = \"magic\"", "motor.injector.model"),
        (
            "[motor.nozzle]",
            "[motor.nozzle]\nthroat_area_m2 = 1.0",
            "motor.nozzle.throat_area_m2",
        ),
    ] {
        let e = variant(old, new).unwrap_err().to_string();
        assert!(e.starts_with(key), "{e}");
    }
    let e = variant("[motor.tank]\nvolume_m3 = 0.040\n", "[motor.tank]\n").unwrap_err();
    assert!(e.to_string().contains("inner_diameter_m"), "{e}");
    // A propellant mass does not belong to a hybrid.
    let e = variant("kind = \"hybrid\"", "kind = \"hybrid\"\npropellant_mass_kg = 36.0").unwrap_err();
    assert!(e.to_string().starts_with("motor.propellant_mass_kg"), "{e}");
    // Hybrid sections do not belong to a constant-thrust motor.
    let text = std::fs::read_to_string(examples().join("validation-vehicle.toml"))
        .unwrap()
        .replace(
            "[simulation]",
            "[motor.nozzle]\nthroat_diameter_m = 0.03\nexit_diameter_m = 0.06\n\n[simulation]",
        );
    let e = Case::from_toml_str(&text, &examples()).unwrap_err();
    assert!(e.to_string().starts_with("motor.nozzle"), "{e}");
}

#[test]
fn curve_motors_fire_their_curve() {
    let case = Case::from_path(&examples().join("validation-vehicle.toml")).unwrap();
    let fire = static_fire::fire_case(&case, None).unwrap();
    let s = &fire.summary;
    assert!(rel(s.total_impulse_ns, 2500.0 * 25.0) < 1e-12);
    assert!(rel(s.burn_time_s, 25.0) < 1e-12);
    assert!(rel(s.specific_impulse_s.unwrap(), 62_500.0 / (9.80665 * 36.0)) < 1e-12);
    // The export of a hybrid fire flies as a curve motor with the same impulse.
    let hybrid = static_fire::fire_case(&phoenix(), Some(101_325.0)).unwrap();
    let eng = hybrid.curve.to_eng();
    let parsed = sdps_core::propulsion::curve::parse_eng(&eng, "motor.eng").unwrap();
    assert!(rel(parsed[0].total_impulse_ns(), hybrid.curve.total_impulse_ns()) < 1e-6);
    let rse = sdps_core::propulsion::curve::parse_rse(&hybrid.curve.to_rse(), "motor.rse").unwrap();
    assert!(rel(rse[0].total_impulse_ns(), hybrid.curve.total_impulse_ns()) < 1e-6);
    let _ = StaticFireOptions::default();
}

#[test]
fn delayed_ignition_shifts_the_burn_and_flights_repeat_exactly() {
    // Ignition 2 s into the simulation (held on the rail until then): the motor
    // idles (no flow), then burns exactly as before, 2 s later.
    let base = FlightSetup::from_case(&phoenix()).unwrap();
    let first = base.run(false);
    // The warm starts live in each flight's own copy: a second run is identical.
    let again = base.run(false);
    assert_eq!(first.summary, again.summary);
    let late = variant("kind = \"hybrid\"", "kind = \"hybrid\"\nignition_time_s = 2.0").unwrap();
    let late = FlightSetup::from_case(&late).unwrap().run(false);
    let (t0, t1) = (
        first.summary.burnout_time_s.unwrap(),
        late.summary.burnout_time_s.unwrap(),
    );
    assert!((t1 - t0 - 2.0).abs() < 1e-4, "{t0} {t1}");
    assert!(rel(late.summary.apogee_agl_m.unwrap(), first.summary.apogee_agl_m.unwrap()) < 1e-3);
}

#[test]
fn a_motor_built_again_from_the_same_configuration_flies_the_same() {
    // build::motor::hybrid_motor keeps the last motor built and hands out copies of
    // it for an equal configuration (a Monte Carlo's samples that vary no motor
    // key): the copy flies bit for bit as a motor built afresh, and a changed
    // configuration (1 kg less N2O) is built anew (less impulse: a lower apogee).
    use sdps_core::build;
    let case = phoenix();
    let first = build::simulate(&case).unwrap();
    let second = build::simulate(&case).unwrap();
    let summary = |f: &sdps_core::flight::Flight| serde_json::to_string(&f.summary).unwrap();
    assert_eq!(summary(&first), summary(&second));
    assert_eq!(first.final_state, second.final_state);
    let less = variant("n2o_mass_kg = 30.0", "n2o_mass_kg = 29.0").unwrap();
    let other = build::simulate(&less).unwrap();
    assert!(other.summary.apogee_agl_m.unwrap() < first.summary.apogee_agl_m.unwrap());
    // And back: the first configuration again gives the first flight.
    let again = build::simulate(&case).unwrap();
    assert_eq!(summary(&first), summary(&again));
}
