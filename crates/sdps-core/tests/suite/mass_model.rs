//! The one mass model (`vehicle::VehicleMass`, built by `build::mass`) on the
//! two cases the three former models got wrong:
//!
//! - a hybrid motor on a component-built vehicle must put its N2O and fuel at
//!   the stations of `[motor.tank]` and `[motor.grain]`, not at the dry CG;
//! - `sdps vehicle` on a hybrid with `vehicle.mass` must count the propellant
//!   at ignition (phoenix-hybrid: 36 kg empty + 30 kg N2O + the paraffin grain).
//!
//! References are independent of the model: the grain's mass from its
//! geometry, m = ρ π (R² − r²) L, and the first-moment law: moving a part of
//! mass m by Δ moves the vehicle's CG by m Δ / M, whatever the part's shape.

use sdps_core::build;
use sdps_core::case::Case;
use sdps_core::dynamics::models::MassModel;
use sdps_core::flight::{EndReason, FlightSetup};
use sdps_core::propulsion::grain::paraffin_n2o;
use sdps_core::reports::vehicle_report::vehicle_report;
use std::f64::consts::PI;
use std::path::PathBuf;

fn examples() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn read_table(name: &str) -> toml::Table {
    let text = std::fs::read_to_string(examples().join(name)).unwrap();
    text.parse().unwrap()
}

/// The validation vehicle's components without their propellant parts, flown
/// by phoenix-hybrid's motor with its tank and grain moved by the given offsets.
fn hybrid_on_components(tank_shift_m: f64, grain_shift_m: f64) -> Case {
    let mut case = read_table("validation-vehicle.toml");
    let components = case["vehicle"]["components"].as_array().unwrap().clone();
    let kept: Vec<toml::Value> = components
        .into_iter()
        .filter(|c| !matches!(c["shape"].as_str(), Some("oxidizer_tank" | "fuel_grain")))
        .collect();
    case["vehicle"].as_table_mut().unwrap()["components"] = toml::Value::Array(kept);
    let mut motor = read_table("phoenix-hybrid.toml")["motor"].clone();
    for (section, shift) in [("tank", tank_shift_m), ("grain", grain_shift_m)] {
        let s = motor[section].as_table_mut().unwrap();
        let x = s["position_m"].as_float().unwrap();
        s.insert("position_m".into(), toml::Value::Float(x + shift));
    }
    case.insert("motor".into(), motor);
    Case::from_toml_str(&toml::to_string(&case).unwrap(), &examples()).unwrap()
}

/// Mass (kg) and CG station (m) at ignition, as the flight sees them.
fn at_ignition(case: &Case) -> (f64, f64) {
    let mass = build::mass(case).unwrap();
    let motor = build::motor(case).unwrap().unwrap();
    let s = mass.mass_at(0.0, &[], &motor.ignition_sample());
    (s.mass_kg, s.cg_station_m())
}

fn phoenix_fuel_kg() -> f64 {
    // [motor.grain] of phoenix-hybrid: 0.45 m long, 150 mm outside, 64 mm port.
    paraffin_n2o().density_kg_m3 * PI * (0.075f64.powi(2) - 0.032f64.powi(2)) * 0.45
}

#[test]
fn hybrid_on_a_component_vehicle_places_its_tank_and_grain_at_their_stations() {
    let base = hybrid_on_components(0.0, 0.0);
    let dry = build::mass(&base).unwrap().dry.mass_kg;
    let (m0, x0) = at_ignition(&base);
    let (oxidizer, fuel) = (30.0, phoenix_fuel_kg());
    assert!(
        (m0 - (dry + oxidizer + fuel)).abs() < 1e-9 * m0,
        "{m0} vs {dry} + {oxidizer} + {fuel}"
    );
    // Moving the tank 0.1 m aft moves the CG by 0.1 m_ox / M (N2O liquid and
    // vapour move with the tank); likewise the grain with the fuel.
    let (_, x_tank) = at_ignition(&hybrid_on_components(0.1, 0.0));
    let (_, x_grain) = at_ignition(&hybrid_on_components(0.0, 0.1));
    assert!(((x_tank - x0) - 0.1 * oxidizer / m0).abs() < 1e-9, "{}", x_tank - x0);
    assert!(((x_grain - x0) - 0.1 * fuel / m0).abs() < 1e-9, "{}", x_grain - x0);
    // And the vehicle flies, burning its propellant down to the empty vehicle.
    let flight = FlightSetup::from_case(&base).unwrap().run(false);
    assert_eq!(flight.end_reason, EndReason::Impact, "{}", flight.summary.end_reason);
    assert!(flight.summary.burnout_time_s.is_some());
}

#[test]
fn phoenix_vehicle_report_counts_the_propellant_at_ignition() {
    let case = Case::from_path(&examples().join("phoenix-hybrid.toml")).unwrap();
    let report = vehicle_report(&case).unwrap();
    let expected = 36.0 + 30.0 + phoenix_fuel_kg();
    assert!(
        (report.ignition.mass_kg - expected).abs() < 1e-9 * expected,
        "{} vs {expected}",
        report.ignition.mass_kg
    );
    assert!((report.burnout.mass_kg - 36.0).abs() < 1e-12);
    // The budget lines add up to the totals at ignition and at burnout.
    let lines: f64 = report.components.iter().map(|c| c.mass_kg).sum();
    let empty: f64 = report.components.iter().map(|c| c.burnout_mass_kg).sum();
    assert!((lines - report.ignition.mass_kg).abs() < 1e-9, "{lines}");
    assert!((empty - report.burnout.mass_kg).abs() < 1e-9, "{empty}");
    // The CG at ignition is the first moment of the lines.
    let moment: f64 = report.components.iter().map(|c| c.mass_kg * c.cg_station_m).sum();
    assert!((moment / lines - report.ignition.cg_station_m).abs() < 1e-9);
}

/// A burnt-out thrust-curve motor leaves the grain at its outer radius and the
/// tank empty: the vehicle is its empty self. The mass model returns the empty
/// vehicle directly then (most of a flight is after burnout); it must equal
/// the part-by-part composition of the empty parts, which carries the zero
/// masses through the parallel-axis sums. Tolerance: 1e-12 of each quantity's
/// scale, the round-off of adding zero-mass parts to a 3x3 tensor sum.
#[test]
fn the_burnt_out_vehicle_is_the_composition_of_its_empty_parts() {
    let case = Case::from_path(&examples().join("validation-vehicle.toml")).unwrap();
    let mass = build::mass(&case).unwrap();
    assert!(mass.parts.len() >= 2, "the validation vehicle has a grain and a tank");
    let burnt = mass.mass_at(0.0, &[], &sdps_core::dynamics::models::PropulsionSample::default());
    let composed = mass.state(&mass.burnout_state());
    let scale = composed.props.inertia_cg_kg_m2.abs().max();
    assert!((burnt.mass_kg - composed.props.mass_kg).abs() <= 1e-12 * composed.props.mass_kg);
    assert!((burnt.cg_body_m - composed.props.cg_m).norm() <= 1e-12 * composed.props.cg_m.norm());
    assert!((burnt.inertia_kg_m2 - composed.props.inertia_cg_kg_m2).abs().max() <= 1e-12 * scale);
    assert!(
        burnt.inertia_rate_kg_m2_s.abs().max() == 0.0 && composed.inertia_rate_kg_m2_s.abs().max() <= 1e-12 * scale
    );
    // Any propellant left, or a flow, is composed part by part (not the empty vehicle).
    let mut p = sdps_core::dynamics::models::PropulsionSample::default();
    p.propellant_mass_kg = 1.0;
    assert!(mass.mass_at(0.0, &[], &p).mass_kg > burnt.mass_kg + 0.999);
}
