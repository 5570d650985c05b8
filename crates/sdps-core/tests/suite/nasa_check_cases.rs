//! Verification against NASA TM-2015-218675 (Murri, Jackson & Shelton, 2015),
//! atmospheric check cases Atmos_01, 02, 03, 05, 06, 07. Each case is flown
//! from its example file in examples/nasa/ and its state at t = 30 s is
//! compared with SIM 4, the reference solution, whose last second is committed
//! in tests/data/nasa-sim4/ (a U.S. Government work; see its README), so these
//! tests run on any clone.
//!
//! Tolerances come from the spread of the six NASA simulators themselves
//! (docs/validation/nasa-spread.md): on the drag-free cases the independent
//! codes agree on position to about 1 mm and velocity to 3.5e-5 m/s; on the drag
//! cases SIM 4 and SIM 6 (both with the exact US 1976 atmosphere, as we have)
//! agree to 3.3 mm in altitude and 4e-4 m/s, while codes with approximate
//! atmospheres spread to 0.19 m. Attitude of the free brick agrees to 2.3e-3 deg
//! between SIM 4 and SIM 6.

use sdps_core::case::Case;
use sdps_core::flight::{history, FlightSetup};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

const FT: f64 = 0.3048;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn reference_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/nasa-sim4")
}

/// The SIM 4 row nearest t = 30 s, as a column -> value map.
fn reference_final_row(dir: &Path, case: &str) -> HashMap<String, f64> {
    let path = dir.join(format!("{case}_sim_04_final.csv"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').map(str::trim).collect();
    let last = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .map(|c| c.trim().parse::<f64>().unwrap_or(f64::NAN))
                .collect::<Vec<_>>()
        })
        .min_by(|a, b| (a[0] - 30.0).abs().partial_cmp(&(b[0] - 30.0).abs()).unwrap())
        .unwrap();
    header.iter().map(|h| h.to_string()).zip(last).collect()
}

struct Bands {
    position_m: f64,
    velocity_m_s: f64,
    attitude_deg: Option<f64>,
    rates_deg_s: Option<f64>,
}

fn wrap_deg(d: f64) -> f64 {
    (d + 180.0).rem_euclid(360.0) - 180.0
}

fn check(folder: &str, case: &str, bands: Bands) {
    let reference = reference_final_row(&reference_dir(), case);
    let r = |k: &str| *reference.get(k).unwrap_or_else(|| panic!("column {k}"));
    let file = root().join("examples/nasa").join(format!("{folder}.toml"));
    let case_def = Case::from_path(&file).unwrap();
    let flight = FlightSetup::from_case(&case_def).unwrap().run(true);
    assert_eq!(flight.summary.flight_time_s, 30.0, "{}", flight.summary.end_reason);
    let y = &flight.final_state;

    let mut report = Vec::new();
    let mut compare = |name: &str, got: f64, want: f64, tol: f64| {
        let err = got - want;
        report.push(format!(
            "{case} {name}: ours {got:.6} ref {want:.6} diff {err:.3e} (tol {tol:.1e})"
        ));
        err.abs() <= tol
    };
    let mut ok = true;
    for (i, axis) in ["X", "Y", "Z"].iter().enumerate() {
        ok &= compare(
            &format!("ECI position {axis} m"),
            y[i],
            r(&format!("eiPosition_ft_{axis}")) * FT,
            bands.position_m,
        );
        ok &= compare(
            &format!("ECI velocity {axis} m/s"),
            y[3 + i],
            r(&format!("eiVelocity_ft_s_{axis}")) * FT,
            bands.velocity_m_s,
        );
    }
    let last = flight.history.last().unwrap();
    let col = |n: &str| last[history::column(n)];
    assert!((col("time_s") - 30.0).abs() < 1e-9);
    ok &= compare(
        "altitude m",
        col("altitude_msl_m"),
        r("altitudeMsl_ft") * FT,
        bands.position_m,
    );
    for (name, ours, theirs) in [
        ("v_north", "v_north_m_s", "feVelocity_ft_s_X"),
        ("v_east", "v_east_m_s", "feVelocity_ft_s_Y"),
        ("v_down", "v_down_m_s", "feVelocity_ft_s_Z"),
    ] {
        ok &= compare(&format!("{name} m/s"), col(ours), r(theirs) * FT, bands.velocity_m_s);
    }
    if let Some(tol) = bands.attitude_deg {
        for (ours, theirs) in [
            ("yaw_deg", "eulerAngle_deg_Yaw"),
            ("pitch_deg", "eulerAngle_deg_Pitch"),
            ("roll_deg", "eulerAngle_deg_Roll"),
        ] {
            let diff = wrap_deg(col(ours) - r(theirs));
            ok &= compare(ours, r(theirs) + diff, r(theirs), tol);
        }
    }
    if let Some(tol) = bands.rates_deg_s {
        for (ours, theirs) in [
            ("p_deg_s", "bodyAngularRateWrtEi_deg_s_Roll"),
            ("q_deg_s", "bodyAngularRateWrtEi_deg_s_Pitch"),
            ("r_deg_s", "bodyAngularRateWrtEi_deg_s_Yaw"),
        ] {
            ok &= compare(ours, col(ours), r(theirs), tol);
        }
    }
    for line in &report {
        println!("{line}");
    }
    assert!(ok, "deviations beyond tolerance:\n{}", report.join("\n"));
}

#[test]
fn atmos_01_dragless_sphere() {
    check(
        "atmos_01_dragless_sphere",
        "Atmos_01",
        Bands {
            // The NASA codes agree to ~1 mm and 3.5e-5 m/s (derived ECI of SIM 1/3 vs SIM 4).
            position_m: 1e-3,
            velocity_m_s: 1e-4,
            attitude_deg: Some(1e-4),
            rates_deg_s: None,
        },
    );
}

#[test]
fn atmos_02_tumbling_brick() {
    check(
        "atmos_02_tumbling_brick",
        "Atmos_02",
        Bands {
            position_m: 1e-3,
            velocity_m_s: 1e-4,
            // SIM 4 vs SIM 6: 2.3e-3 deg and 2.9e-3 deg/s.
            attitude_deg: Some(5e-3),
            rates_deg_s: Some(5e-3),
        },
    );
}

#[test]
fn atmos_03_damped_brick() {
    check(
        "atmos_03_damped_brick",
        "Atmos_03",
        Bands {
            position_m: 1e-3,
            velocity_m_s: 1e-4,
            // The family spreads 0.05-0.56 deg here (SIM 6 damps Earth-relative rates, SIM 1
            // uses a 1 % longer chord); with SIM 4's inertial-rate damping we hold 0.02 deg.
            attitude_deg: Some(0.02),
            rates_deg_s: Some(5e-3),
        },
    );
}

#[test]
fn atmos_05_sphere_round_earth() {
    check(
        "atmos_05_sphere_round_earth",
        "Atmos_05",
        Bands {
            // SIM 6 vs SIM 4: 3.2 mm, 3.8e-4 m/s.
            position_m: 5e-3,
            velocity_m_s: 1e-3,
            attitude_deg: Some(1e-3),
            rates_deg_s: Some(1e-6),
        },
    );
}

#[test]
fn atmos_06_sphere_wgs84() {
    check(
        "atmos_06_sphere_wgs84",
        "Atmos_06",
        Bands {
            // SIM 6 vs SIM 4: 3.3 mm in altitude, 3.8e-4 m/s.
            position_m: 5e-3,
            velocity_m_s: 1e-3,
            attitude_deg: Some(1e-4),
            rates_deg_s: None,
        },
    );
}

#[test]
fn atmos_07_sphere_wgs84_wind() {
    check(
        "atmos_07_sphere_wgs84_wind",
        "Atmos_07",
        Bands {
            // SIM 6 vs SIM 4: 3.3 mm in altitude, 3.8e-4 m/s.
            position_m: 5e-3,
            velocity_m_s: 1e-3,
            attitude_deg: Some(1e-4),
            rates_deg_s: None,
        },
    );
}
