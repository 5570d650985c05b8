//! One description of the vehicle drives its aerodynamics, and every flight
//! says which aerodynamics it flew (`Summary::aerodynamics`, the static margin
//! at rail exit and over the powered ascent, the defaults it assumed).
//!
//! References: Barrowman's result that a fin's normal force acts aft of the CG,
//! so larger fins move the CP aft and raise the static margin; the coefficient
//! table a case gives (its drag must be the axial force flown); and the
//! flight's own recorded history (the summary's margins are samples of the
//! same function the `static_margin_cal` column records).

use nalgebra::Vector3;
use sdps_core::build;
use sdps_core::case::Case;
use sdps_core::dynamics::models::AeroInput;
use sdps_core::flight::summary::{SOURCE_COMPONENTS, SOURCE_TABLE};
use sdps_core::flight::{history, EndReason, FlightSetup};
use std::path::PathBuf;

fn examples() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn validation_vehicle() -> toml::Table {
    std::fs::read_to_string(examples().join("validation-vehicle.toml"))
        .unwrap()
        .parse()
        .unwrap()
}

fn case_of(t: &toml::Table) -> Case {
    Case::from_toml_str(&toml::to_string(t).unwrap(), &examples()).unwrap()
}

fn set_fin_span(t: &mut toml::Table, span_m: f64) {
    for c in t["vehicle"]["components"].as_array_mut().unwrap() {
        if c["shape"].as_str() == Some("trapezoidal_fins") {
            c.as_table_mut()
                .unwrap()
                .insert("span_m".into(), toml::Value::Float(span_m));
        }
    }
}

fn without_table(mut t: toml::Table) -> toml::Table {
    t.remove("aerodynamics");
    t
}

/// A drag-only curve (Mach, CD) in a temporary folder; returns its path.
fn drag_curve(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sdps-aero-sources-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, "mach,cd\n0.0,0.50\n0.8,0.55\n1.2,0.70\n2.5,0.45\n").unwrap();
    path
}

fn input(mach: f64, alpha_deg: f64) -> AeroInput {
    let a = alpha_deg.to_radians();
    AeroInput {
        mach,
        airflow_body: Vector3::new(a.cos(), 0.0, a.sin()),
        airspeed_m_s: mach * 340.294,
        dynamic_pressure_pa: 0.5 * 1.225 * (mach * 340.294f64).powi(2),
        density_kg_m3: 1.225,
        viscosity_pa_s: 1.7894e-5,
        altitude_m: 0.0,
        omega_body_rad_s: Vector3::new(0.1, 0.2, -0.1),
        cg_body_m: Vector3::new(-2.5, 0.0, 0.0),
        thrust_fraction: 0.0,
    }
}

#[test]
fn without_a_table_the_components_fly_and_larger_fins_raise_the_margin() {
    let small = case_of(&without_table(validation_vehicle()));
    let mut big = without_table(validation_vehicle());
    set_fin_span(&mut big, 0.30);
    let big = case_of(&big);
    let f_small = FlightSetup::from_case(&small).unwrap().run(false);
    let f_big = FlightSetup::from_case(&big).unwrap().run(false);
    for f in [&f_small, &f_big] {
        assert_eq!(f.end_reason, EndReason::Impact);
        let a = &f.summary.aerodynamics;
        assert_eq!(a.kind, "estimated");
        assert_eq!(a.drag, SOURCE_COMPONENTS);
        assert_eq!(a.centre_of_pressure, SOURCE_COMPONENTS);
        assert!(f.summary.assumed_defaults.iter().any(|d| d.contains("roughness")));
    }
    let (m_small, m_big) = (
        f_small.summary.static_margin_at_rail_exit_cal.unwrap(),
        f_big.summary.static_margin_at_rail_exit_cal.unwrap(),
    );
    // Half again the span: the fins' CN_alpha grows by roughly (0.3/0.2)^2 and
    // their CP (aft of the CG) dominates, so the margin grows by calibres.
    assert!(m_big > m_small + 0.5, "margin {m_small} -> {m_big}");
}

#[test]
fn a_table_is_an_explicit_override_and_says_so() {
    let mut t = validation_vehicle();
    set_fin_span(&mut t, 0.30);
    let flight = FlightSetup::from_case(&case_of(&t)).unwrap().run(true);
    let a = &flight.summary.aerodynamics;
    assert_eq!(
        (a.kind.as_str(), a.drag.as_str(), a.normal_force.as_str()),
        ("table", SOURCE_TABLE, SOURCE_TABLE)
    );
    assert_eq!(a.table.as_deref(), Some("aero/validation-vehicle.csv"));
    assert_eq!(a.damping, "clp: none, cmq: table, cnr: none");
    assert!(flight
        .summary
        .assumed_defaults
        .iter()
        .any(|d| d.contains("undamped in roll")));
    // The summary's margins are samples of the recorded static-margin function.
    let time = history::column("time_s");
    let margin = history::column("static_margin_cal");
    let phase = history::column("phase");
    let rail_exit = flight.summary.rail_exit_time_s.unwrap();
    let row = flight
        .history
        .rows()
        .into_iter()
        .find(|r| (r[time] - rail_exit).abs() < 1e-12)
        .expect("an event row at rail exit");
    let at_exit = flight.summary.static_margin_at_rail_exit_cal.unwrap();
    assert!((row[margin] - at_exit).abs() < 1e-9, "{} vs {at_exit}", row[margin]);
    let powered: Vec<f64> = flight
        .history
        .rows()
        .iter()
        .filter(|r| r[phase] == 1.0 && r[time] > rail_exit)
        .map(|r| r[margin])
        .collect();
    let (lo, hi) = powered
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &m| (a.min(m), b.max(m)));
    let (min, max) = (
        flight.summary.static_margin_min_powered_cal.unwrap(),
        flight.summary.static_margin_max_powered_cal.unwrap(),
    );
    // Step ends sample the same function more densely than the 0.1 s history.
    assert!(min <= lo + 1e-9 && max >= hi - 1e-9, "[{min}, {max}] vs [{lo}, {hi}]");
    assert!(lo - min < 0.05 && max - hi < 0.05, "[{min}, {max}] vs [{lo}, {hi}]");
}

#[test]
fn a_drag_curve_with_components_flies_its_drag_and_their_normal_force() {
    let curve = drag_curve("drag-only.csv");
    let mut t = validation_vehicle();
    t["aerodynamics"]
        .as_table_mut()
        .unwrap()
        .insert("table".into(), toml::Value::String(curve.display().to_string()));
    let mixed = build::flown_aerodynamics(&case_of(&t)).unwrap();
    let estimate = build::flown_aerodynamics(&case_of(&without_table(validation_vehicle()))).unwrap();
    assert_eq!(mixed.sources.kind, "mixed");
    assert_eq!(mixed.sources.drag, SOURCE_TABLE);
    assert_eq!(mixed.sources.normal_force, SOURCE_COMPONENTS);
    let area = std::f64::consts::PI * 0.2 * 0.2 / 4.0;
    for (mach, cd) in [(0.0f64, 0.50), (0.4, 0.525), (1.0, 0.625), (2.5, 0.45)] {
        let i = input(mach.max(0.05), 3.0);
        let (m, e) = (mixed.model.evaluate(&i), estimate.model.evaluate(&i));
        let cd_at = if mach == 0.0 { 0.50 + 0.05 * 0.05 / 0.8 } else { cd };
        // Axial force: the curve's CD read as the axial coefficient.
        assert!(
            (m.force_body_n.x + i.dynamic_pressure_pa * area * cd_at).abs() < 1e-9 * i.dynamic_pressure_pa,
            "Mach {mach}: {} vs {}",
            m.force_body_n.x,
            -i.dynamic_pressure_pa * area * cd_at
        );
        // Across the axis and the moments: the components' estimate, exactly.
        assert_eq!(
            (m.force_body_n.y, m.force_body_n.z),
            (e.force_body_n.y, e.force_body_n.z)
        );
        assert_eq!(m.moment_body_n_m, e.moment_body_n_m);
        assert_eq!(m.cp_station_m, e.cp_station_m);
    }
}

#[test]
fn a_drag_curve_alone_is_an_error_not_a_flight_without_normal_force() {
    let curve = drag_curve("drag-alone.csv");
    let text = std::fs::read_to_string(examples().join("phoenix-hybrid.toml"))
        .unwrap()
        .replace("aero/validation-vehicle.csv", &curve.display().to_string());
    let case = Case::from_toml_str(&text, &examples()).unwrap();
    let err = FlightSetup::from_case(&case).err().expect("an error").to_string();
    assert!(err.starts_with("aerodynamics.table: "), "{err}");
    assert!(err.contains("drag only") && err.contains("cn_alpha_per_rad"), "{err}");
}

#[test]
fn a_geometry_next_to_components_is_refused() {
    let geometry: toml::Table = std::fs::read_to_string(examples().join("validation-vehicle-geometry.toml"))
        .unwrap()
        .parse()
        .unwrap();
    let mut t = without_table(validation_vehicle());
    t.insert("aerodynamics".into(), geometry["aerodynamics"].clone());
    let err = Case::from_toml_str(&toml::to_string(&t).unwrap(), &examples())
        .err()
        .expect("an error")
        .to_string();
    assert!(
        err.starts_with("aerodynamics.geometry: not used with [[vehicle.components]]"),
        "{err}"
    );
}

/// Sets a key on every outer component (nose, tubes, transitions, fins).
fn set_on_outer(t: &mut toml::Table, key: &str, value: toml::Value, fins_only: bool) {
    for c in t["vehicle"]["components"].as_array_mut().unwrap() {
        let shape = c["shape"].as_str().unwrap().to_string();
        let fins = shape == "trapezoidal_fins";
        let outer = fins || shape == "tube" || shape == "transition" || shape == "tangent_ogive";
        if (fins_only && fins) || (!fins_only && outer) {
            c.as_table_mut().unwrap().insert(key.into(), value.clone());
        }
    }
}

#[test]
fn each_component_sets_its_own_finish_and_fin_cross_section() {
    let apogee = |t: &toml::Table| {
        let f = FlightSetup::from_case(&case_of(t)).unwrap().run(false);
        (f.summary.apogee_agl_m.unwrap(), f.summary.assumed_defaults.clone())
    };
    let painted = without_table(validation_vehicle());
    let mut polished = painted.clone();
    set_on_outer(&mut polished, "finish", toml::Value::String("polished".into()), false);
    let mut airfoil = painted.clone();
    set_on_outer(
        &mut airfoil,
        "cross_section",
        toml::Value::String("airfoil".into()),
        true,
    );
    let (a_paint, notes_paint) = apogee(&painted);
    let (a_pol, notes_pol) = apogee(&polished);
    let (a_air, _) = apogee(&airfoil);
    // Less skin friction, less fin edge drag: higher apogees.
    assert!(a_pol > a_paint + 100.0, "{a_paint} -> {a_pol}");
    assert!(a_air > a_paint + 10.0, "{a_paint} -> {a_air}");
    assert!(notes_paint.iter().any(|n| n.contains("regular paint")));
    assert!(!notes_pol.iter().any(|n| n.contains("regular paint")), "{notes_pol:?}");
    // A finish and a roughness height on one component contradict each other.
    let mut both = polished.clone();
    set_on_outer(&mut both, "roughness_m", toml::Value::Float(1e-5), true);
    let err = Case::from_toml_str(&toml::to_string(&both).unwrap(), &examples())
        .err()
        .expect("an error")
        .to_string();
    assert!(
        err.contains("roughness_m: give finish or roughness_m, not both"),
        "{err}"
    );
    // A finish on a component that has no outer surface is refused by name.
    let mut wrong = painted.clone();
    for c in wrong["vehicle"]["components"].as_array_mut().unwrap() {
        if c["shape"].as_str() == Some("point_mass") {
            c.as_table_mut()
                .unwrap()
                .insert("finish".into(), toml::Value::String("polished".into()));
            break;
        }
    }
    let err = Case::from_toml_str(&toml::to_string(&wrong).unwrap(), &examples())
        .err()
        .expect("an error")
        .to_string();
    assert!(err.contains(".finish: not used by shape = \"point_mass\""), "{err}");
}
