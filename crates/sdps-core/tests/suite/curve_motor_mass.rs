//! A curve motor is a body of the vehicle: its hardware (the curve file's
//! loaded mass less its propellant, or `motor.hardware_mass_kg`) joins the
//! empty vehicle at the motor, and its propellant drains there; a file that
//! states no propellant or no loaded mass is an error naming the key.
//!
//! References: the curve file's own header masses and length (AeroTech J570W
//! of the shipped database: loaded 0.886144 kg, propellant 0.547904 kg,
//! 479 mm long), composed by hand with the two-body CG and the thin-walled
//! cylinder inertia I_yy = m (r²/2 + L²/12) about its middle.

use std::path::Path;

use sdps_core::build;
use sdps_core::case::Case;
use sdps_core::dynamics::models::MassModel;
use sdps_core::dynamics::models::PropulsionSample;
use sdps_core::flight::motor::Motor;

const LOADED_KG: f64 = 0.886144;
const PROPELLANT_KG: f64 = 0.547904;
const LENGTH_M: f64 = 0.479;
const RADIUS_M: f64 = 0.019;

fn case_with(vehicle_length: &str, motor: &str) -> sdps_core::SdpsResult<Case> {
    let text = format!(
        r#"
name = "curve motor mass"
[launch]
latitude_deg = 0.0
longitude_deg = 0.0
[launch.rail]
length_m = 5.0
elevation_deg = 85.0
[vehicle]
reference_diameter_m = 0.1
{vehicle_length}
[vehicle.mass]
mass_kg = 2.0
cg_station_m = 0.8
inertia_kg_m2 = [0.002, 0.3, 0.3]
[aerodynamics]
cd = 0.5
cn_alpha_per_rad = 10.0
cp_station_m = 1.1
cmq = -100.0
cnr = -100.0
[motor]
kind = "curve"
{motor}
"#
    );
    Case::from_toml_str(&text, Path::new("."))
}

fn build_error(c: &Case) -> String {
    match build::mass(c).and_then(|_| build::motor(c)) {
        Ok(_) => panic!("an error expected"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn hardware_and_propellant_join_the_vehicle_at_the_motor() {
    // Length 1.6 m, motor aft end flush with it: the motor's middle is at 1.6 - 0.2395 m.
    let c = case_with("length_m = 1.6", "designation = \"AeroTech J570W\"").unwrap();
    let mass = build::mass(&c).unwrap();
    let Some(Motor::Curve(m)) = build::motor(&c).unwrap() else {
        panic!("a curve motor")
    };
    let middle = 1.6 - LENGTH_M / 2.0;
    let hardware = LOADED_KG - PROPELLANT_KG;
    // Burnout: the empty vehicle and the hardware.
    let empty = mass.mass_at(0.0, &[], &PropulsionSample::default());
    let dry_total = 2.0 + hardware;
    assert!((empty.mass_kg - dry_total).abs() < 1e-12, "{}", empty.mass_kg);
    let cg = (2.0 * 0.8 + hardware * middle) / dry_total;
    assert!((-empty.cg_body_m.x - cg).abs() < 1e-12, "{}", empty.cg_body_m.x);
    // Pitch inertia: both bodies' own plus the parallel-axis terms about the joint CG.
    let own = hardware * (RADIUS_M * RADIUS_M / 2.0 + LENGTH_M * LENGTH_M / 12.0);
    let iyy = 0.3 + own + 2.0 * (0.8 - cg).powi(2) + hardware * (middle - cg).powi(2);
    assert!(
        (empty.inertia_kg_m2[(1, 1)] - iyy).abs() < 1e-12,
        "{}",
        empty.inertia_kg_m2[(1, 1)]
    );
    let ixx = 0.002 + hardware * RADIUS_M * RADIUS_M;
    assert!((empty.inertia_kg_m2[(0, 0)] - ixx).abs() < 1e-12);
    // Launch: the loaded motor, its propellant at the motor's middle too.
    let launch = mass.mass_at(0.0, &[], &Motor::Curve(m.clone()).ignition_sample());
    assert!((launch.mass_kg - (2.0 + LOADED_KG)).abs() < 1e-12, "{}", launch.mass_kg);
    let cg = (2.0 * 0.8 + LOADED_KG * middle) / (2.0 + LOADED_KG);
    assert!((-launch.cg_body_m.x - cg).abs() < 1e-12);
    assert!((m.propellant_mass_kg - PROPELLANT_KG).abs() < 1e-12);
    // The summary says where the hardware came from.
    let setup = sdps_core::flight::FlightSetup::from_case(&c).unwrap();
    let line = setup
        .assumptions
        .iter()
        .find(|a| a.starts_with("motor hardware"))
        .expect("an assumption");
    assert!(
        line.contains("0.3382 kg (the curve file's loaded mass less its propellant)"),
        "{line}"
    );
}

#[test]
fn the_case_places_and_weighs_the_hardware_when_it_says_so() {
    let c = case_with(
        "length_m = 1.6",
        "designation = \"AeroTech J570W\"\nhardware_mass_kg = 0.5\nnozzle_exit_station_m = 1.5\npropellant_cg_station_m = 1.3",
    )
    .unwrap();
    let mass = build::mass(&c).unwrap();
    let empty = mass.mass_at(0.0, &[], &PropulsionSample::default());
    let middle = 1.5 - LENGTH_M / 2.0;
    assert!((empty.mass_kg - 2.5).abs() < 1e-12);
    assert!((-empty.cg_body_m.x - (2.0 * 0.8 + 0.5 * middle) / 2.5).abs() < 1e-12);
    // hardware_mass_kg = 0: the vehicle's mass already holds the case; nothing is added.
    let c = case_with(
        "length_m = 1.6",
        "designation = \"AeroTech J570W\"\nhardware_mass_kg = 0.0",
    )
    .unwrap();
    let empty = build::mass(&c).unwrap().mass_at(0.0, &[], &PropulsionSample::default());
    assert_eq!(empty.mass_kg, 2.0);
}

#[test]
fn a_curve_without_masses_is_an_error_not_a_silent_zero() {
    let dir = std::env::temp_dir().join(format!("sdps-curve-mass-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("static-fire.csv");
    std::fs::write(&csv, "time_s,thrust_n\n0,0\n0.1,1000\n2.0,900\n2.2,0\n").unwrap();
    let file = format!("file = \"{}\"", csv.display().to_string().replace('\\', "/"));
    // No propellant anywhere: the motor would never get lighter.
    let e = build_error(&case_with("length_m = 1.6", &file).unwrap());
    assert!(e.starts_with("motor.propellant_mass_kg: missing:"), "{e}");
    assert!(!e.contains('\n'), "{e}");
    // Propellant given, no loaded mass in the file and no hardware_mass_kg.
    let e = build_error(&case_with("length_m = 1.6", &format!("{file}\npropellant_mass_kg = 1.0")).unwrap());
    assert!(e.starts_with("motor.hardware_mass_kg: missing:"), "{e}");
    // Both given, but a CSV has no length: the propellant needs a station.
    let e = build_error(
        &case_with(
            "length_m = 1.6",
            &format!("{file}\npropellant_mass_kg = 1.0\nhardware_mass_kg = 0.8"),
        )
        .unwrap(),
    );
    assert!(
        e.starts_with("motor.length_m: missing:") || e.starts_with("motor.propellant_cg_station_m: missing:"),
        "{e}"
    );
    // With the length it flies: hardware and propellant at the motor's middle.
    let c = case_with(
        "length_m = 1.6",
        &format!("{file}\npropellant_mass_kg = 1.0\nhardware_mass_kg = 0.8\nlength_m = 0.6"),
    )
    .unwrap();
    let empty = build::mass(&c).unwrap().mass_at(0.0, &[], &PropulsionSample::default());
    assert!((-empty.cg_body_m.x - (2.0 * 0.8 + 0.8 * 1.3) / 2.8).abs() < 1e-12);
    // An explicit zero propellant flies (with the no_propellant warning).
    let c = case_with(
        "length_m = 1.6",
        &format!("{file}\npropellant_mass_kg = 0.0\nhardware_mass_kg = 0.8\nlength_m = 0.6"),
    )
    .unwrap();
    let setup = sdps_core::flight::FlightSetup::from_case(&c).unwrap();
    assert!(setup.warnings.iter().any(|w| w.code == "no_propellant"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn hardware_keys_belong_to_curve_motors() {
    let text = |kind: &str| {
        format!(
            "name = \"x\"\n[launch]\nlatitude_deg = 0.0\nlongitude_deg = 0.0\n[launch.rail]\nlength_m = 5.0\n\
             elevation_deg = 85.0\n[vehicle]\nreference_diameter_m = 0.1\n[vehicle.mass]\nmass_kg = 2.0\n\
             cg_station_m = 0.8\ninertia_kg_m2 = [0.002, 0.3, 0.3]\n[aerodynamics]\ncd = 0.5\n[motor]\n{kind}\n\
             thrust_n = 100.0\nburn_time_s = 1.0\npropellant_mass_kg = 0.1\npropellant_cg_station_m = 1.0\n\
             hardware_mass_kg = 0.3\n"
        )
    };
    let e = Case::from_toml_str(&text("kind = \"constant_thrust\""), Path::new("."))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("motor.hardware_mass_kg: only used by kind = \"curve\""),
        "{e}"
    );
    let e = case_with("", "designation = \"AeroTech J570W\"\nhardware_mass_kg = -1.0")
        .unwrap_err()
        .to_string();
    assert!(e.contains("motor.hardware_mass_kg"), "{e}");
}
