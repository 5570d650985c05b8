//! Aerodynamic tables: interpolation, clamping, the motor-state blend, the
//! foreign formats (RASAero II, drag curves) and the errors for bad files.

use nalgebra::Vector3;
use sdps_core::aero::import::merge_power;
use sdps_core::aero::{AeroTable, Coef, CoefficientScale, TableAero};
use sdps_core::build::simulate;
use sdps_core::case::Case;
use sdps_core::dynamics::models::{AeroInput, AeroModel};
use std::path::Path;

fn table(text: &str) -> AeroTable {
    AeroTable::from_str_any(Path::new("t.csv"), text).unwrap()
}

fn error(text: &str) -> String {
    AeroTable::from_str_any(Path::new("bad.csv"), text)
        .unwrap_err()
        .to_string()
}

const GRID: &str = "# Mach x alpha grid with values f = 0.3 + 0.1 m + 0.01 a + 0.02 m a
mach,alpha_deg,ca,cn,cp_station_m
0.0,0,0.3,0.0,2.0
0.0,10,0.4,1.0,2.1
0.5,0,0.35,0.0,2.2
0.5,10,0.55,1.5,2.3
2.0,0,0.5,0.0,2.4
2.0,10,1.0,3.0,2.6
";

#[test]
fn interpolation_is_exact_at_nodes_and_linear_between() {
    let t = table(GRID);
    let f = |m: f64, a: f64| 0.3 + 0.1 * m + 0.01 * a + 0.02 * m * a;
    // Nodes.
    for (m, a) in [(0.0, 0.0), (0.5, 10.0), (2.0, 0.0), (2.0, 10.0)] {
        assert!((t.value(Coef::Ca, m, a, 0.0, 0.0).unwrap() - f(m, a)).abs() < 1e-15);
    }
    // Between nodes the data are bilinear, so the interpolant reproduces f.
    for (m, a) in [(0.25, 5.0), (1.2, 3.3), (1.9, 9.9)] {
        assert!(
            (t.value(Coef::Ca, m, a, 0.0, 0.0).unwrap() - f(m, a)).abs() < 1e-14,
            "{m} {a}"
        );
    }
    // cn along Mach at alpha 10 is piecewise linear: halfway between 0.5 and 2.0 -> 2.25.
    assert!((t.value(Coef::Cn, 1.25, 10.0, 0.0, 0.0).unwrap() - 2.25).abs() < 1e-14);
    // Clamped outside and reported.
    let mut v = [0.0; 16];
    assert!(t.eval(&[3.0, 5.0, 0.0, 0.0], &mut v));
    assert!((t.get(&v, Coef::Ca).unwrap() - (0.5 + 1.0) / 2.0).abs() < 1e-14);
    assert!(!t.eval(&[1.0, 5.0, 0.0, 0.0], &mut v));
    assert!(t.eval(&[1.0, 12.0, 0.0, 0.0], &mut v));
}

#[test]
fn a_written_table_reads_back_identically() {
    let t = table(GRID);
    let text = t.to_csv_string(&["round trip".into()]);
    let back = table(&text);
    assert_eq!(back.grid, t.grid);
    let legacy = table("mach,cd_power_off,cd_power_on,cmq\n0,0.5,0.4,-10\n1,0.7,0.6,-12\n");
    let text = legacy.to_csv_string(&[]);
    assert!(text.contains("cd_power_off,cd_power_on,cmq"), "{text}");
    assert_eq!(table(&text).grid, legacy.grid);
}

fn input(mach: f64, alpha_deg: f64, thrust_fraction: f64) -> AeroInput {
    let a = alpha_deg.to_radians();
    AeroInput {
        mach,
        airflow_body: Vector3::new(a.cos(), 0.0, a.sin()),
        airspeed_m_s: 100.0,
        dynamic_pressure_pa: 1000.0,
        density_kg_m3: 1.2,
        viscosity_pa_s: 1.8e-5,
        altitude_m: 0.0,
        omega_body_rad_s: Vector3::zeros(),
        cg_body_m: Vector3::new(-1.5, 0.0, 0.0),
        thrust_fraction,
    }
}

fn model(t: AeroTable) -> TableAero {
    TableAero {
        table: t,
        reference_area_m2: 0.01,
        reference_length_m: Vector3::repeat(0.1),
        cn_alpha_default_per_rad: 0.0,
        cp_station_default_m: None,
        damping_default_per_rad: Vector3::zeros(),
        scale: CoefficientScale::default(),
        damping_reference: None,
    }
}

#[test]
fn mach_only_legacy_file_flies_as_before() {
    // CD taken as axial, CN = CN_alpha alpha_t, at the CP; power off/on blended linearly.
    let m = model(table(
        "mach,cd_power_off,cd_power_on,cn_alpha_per_rad,cp_station_m\n0,0.5,0.3,10,2.0\n1,0.7,0.5,12,2.2\n",
    ));
    let s = m.evaluate(&input(0.5, 4.0, 0.25));
    let q_s = 1000.0 * 0.01;
    let cd = 0.6 + 0.25 * (0.4 - 0.6);
    assert!((s.force_body_n.x + q_s * cd).abs() < 1e-12);
    let cn = 11.0 * 4f64.to_radians();
    assert!((s.force_body_n.z + q_s * cn).abs() < 1e-12);
    assert!((s.cd - cd).abs() < 1e-12);
    // Pitch moment of the normal force at the CP (2.1 m) about the CG (1.5 m): nose down.
    assert!((s.moment_body_n_m.y - (-(2.1 - 1.5) * q_s * cn)).abs() < 1e-12);
    // Thrust fractions above 1 (a curve above its average thrust) clamp without counting as out of table.
    assert!(!m.evaluate(&input(0.5, 4.0, 1.6)).out_of_table);
    assert!(m.evaluate(&input(1.5, 4.0, 0.0)).out_of_table);
}

#[test]
fn axial_normal_and_wind_axis_sets_agree() {
    // The same aerodynamics as (ca, cn) and as (cd, cl) by the documented conversion.
    let a = 8f64.to_radians();
    let (ca, cn) = (0.4, 0.9);
    let (cd, cl) = (ca * a.cos() + cn * a.sin(), cn * a.cos() - ca * a.sin());
    let body = model(table(&format!(
        "mach,alpha_deg,ca,cn\n0,0,{ca},0\n0,8,{ca},{cn}\n1,0,{ca},0\n1,8,{ca},{cn}\n"
    )));
    let wind = model(table(&format!(
        "mach,alpha_deg,cd,cl\n0,0,{ca},0\n0,8,{cd},{cl}\n1,0,{ca},0\n1,8,{cd},{cl}\n"
    )));
    let (b, w) = (
        body.evaluate(&input(0.5, 8.0, 0.0)),
        wind.evaluate(&input(0.5, 8.0, 0.0)),
    );
    assert!(
        (b.force_body_n - w.force_body_n).norm() < 1e-12,
        "{:?} {:?}",
        b.force_body_n,
        w.force_body_n
    );
    assert!((b.cd - cd).abs() < 1e-12 && (b.cl - cl).abs() < 1e-12);
}

#[test]
fn six_component_table_moments_about_the_nose_tip() {
    let t = table(
        "mach,alpha_deg,beta_deg,cd,cl,cy,cm_pitch\n\
         0,-10,-10,0.5,-1,1,0.5\n0,-10,10,0.5,-1,-1,0.5\n0,10,-10,0.5,1,1,-0.5\n0,10,10,0.5,1,-1,-0.5\n\
         1,-10,-10,0.5,-1,1,0.5\n1,-10,10,0.5,-1,-1,0.5\n1,10,-10,0.5,1,1,-0.5\n1,10,10,0.5,1,-1,-0.5\n",
    );
    let m = model(t);
    let s = m.evaluate(&input(0.5, 0.0, 0.0));
    // At zero incidence: pure drag along -x, no moment.
    assert!((s.force_body_n - Vector3::new(-10.0 * 0.5, 0.0, 0.0)).norm() < 1e-12);
    assert!(s.moment_body_n_m.norm() < 1e-12);
    let s = m.evaluate(&input(0.5, 5.0, 0.0));
    // cm_pitch = -0.25 at 5 deg about the tip plus the arm (tip -> CG) of the force.
    let q_s = 10.0;
    let arm = Vector3::new(1.5, 0.0, 0.0);
    let expected = q_s * 0.1 * -0.25 + arm.cross(&s.force_body_n).y;
    assert!((s.moment_body_n_m.y - expected).abs() < 1e-12);
}

#[test]
fn power_on_table_blends_with_power_off() {
    let off = table("0.0,0.5\n0.5,0.45\n1.0,0.7\n");
    let on = table("0.0,0.4\n0.8,0.42\n1.0,0.6\n");
    let merged = merge_power(&off, &on, Path::new("on.csv")).unwrap();
    for m in [0.0, 0.3, 0.5, 0.65, 0.8, 0.95, 1.0] {
        let o = off.value(Coef::Cd, m, 0.0, 0.0, 0.0).unwrap();
        let n = on.value(Coef::Cd, m, 0.0, 0.0, 0.0).unwrap();
        assert!((merged.value(Coef::Cd, m, 0.0, 0.0, 0.0).unwrap() - o).abs() < 1e-15);
        assert!((merged.value(Coef::Cd, m, 0.0, 0.0, 1.0).unwrap() - n).abs() < 1e-15);
        assert!((merged.value(Coef::Cd, m, 0.0, 0.0, 0.3).unwrap() - (o + 0.3 * (n - o))).abs() < 1e-15);
    }
}

/// A RASAero II export written from the documented header: three alphas, CP in inches,
/// the last Mach missing at alpha 4 (as RASAero exports often are).
const RASAERO: &str = "Mach,Alpha,CD,CD Power-Off,CD Power-On,CA Power-Off,CA Power-On,CL,CN,CN Potential,CN Viscous,CNalpha (0 to 4 deg) (per rad),CP,CP (0 to 4 deg),Reynolds Number
0.01,0,0.6,0.6,0.5,0.6,0.5,0,0,0,0,10.5,80.0,80.0,1e5
0.01,2,0.61,0.61,0.51,0.6,0.5,0.36,0.37,0.36,0.01,10.5,80.5,80.0,1e5
0.01,4,0.64,0.64,0.54,0.61,0.51,0.72,0.75,0.72,0.03,10.5,81.0,80.0,1e5
0.02,0,0.59,0.59,0.49,0.59,0.49,0,0,0,0,10.6,80.2,80.2,2e5
0.02,2,0.6,0.6,0.5,0.59,0.49,0.37,0.38,0.37,0.01,10.6,80.7,80.2,2e5
0.02,4,0.63,0.63,0.53,0.6,0.5,0.73,0.76,0.73,0.03,10.6,81.2,80.2,2e5
0.03,0,0.58,0.58,0.48,0.58,0.48,0,0,0,0,10.7,80.4,80.4,3e5
0.03,2,0.59,0.59,0.49,0.58,0.48,0.38,0.39,0.38,0.01,10.7,80.9,80.4,3e5
";

#[test]
fn rasaero_export_is_read_as_the_axial_normal_set() {
    let t = table(RASAERO);
    assert_eq!(t.axis_nodes(0), &[0.01, 0.02]);
    assert_eq!(t.axis_nodes(1), &[0.0, 2.0, 4.0]);
    assert!(t.notes.iter().any(|n| n.contains("1 Mach values")), "{:?}", t.notes);
    // CP inches -> m, CA power-off and power-on by the motor state, CN at the tabulated alpha.
    assert!((t.value(Coef::Cp, 0.02, 2.0, 0.0, 0.0).unwrap() - 80.7 * 0.0254).abs() < 1e-12);
    assert!((t.value(Coef::Ca, 0.01, 4.0, 0.0, 0.0).unwrap() - 0.61).abs() < 1e-12);
    assert!((t.value(Coef::Ca, 0.01, 4.0, 0.0, 1.0).unwrap() - 0.51).abs() < 1e-12);
    assert!(
        (t.value(Coef::Cn, 0.015, 3.0, 0.0, 0.0).unwrap() - 0.5 * (0.5 * (0.37 + 0.75) + 0.5 * (0.38 + 0.76))).abs()
            < 1e-12
    );
    // The CamPyRoS reading of the same file: columns 0, 1, 5 (CA power-off), 8 (CN), 12 (CP, inches).
    for row in RASAERO.lines().skip(1).take(6) {
        let c: Vec<f64> = row.split(',').map(|x| x.parse().unwrap()).collect();
        let (m, a) = (c[0], c[1]);
        assert!((t.value(Coef::Ca, m, a, 0.0, 0.0).unwrap() - c[5]).abs() < 1e-12);
        assert!((t.value(Coef::Cn, m, a, 0.0, 0.0).unwrap() - c[8]).abs() < 1e-12);
        assert!((t.value(Coef::Cp, m, a, 0.0, 0.0).unwrap() - c[12] * 0.0254).abs() < 1e-12);
    }
}

#[test]
fn bad_tables_name_file_row_and_column() {
    let e = error("mach,cn_alpha_per_rad\n0,2\n");
    assert!(e.contains("bad.csv") && e.contains("missing column 'cd'"), "{e}");
    let e = error("cd\n0.5\n");
    assert!(e.contains("missing column 'mach'"), "{e}");
    let e = error("mach,cd\n0,0.5\n0.8,0.5\n0.5,0.6\n");
    assert!(
        e.contains("bad.csv") && e.contains("line 4") && e.contains("'mach'") && e.contains("does not increase"),
        "{e}"
    );
    let e = error("mach,cd\n0,0.5\n0.8,NaN\n");
    assert!(
        e.contains("line 3") && e.contains("column 'cd'") && e.contains("'NaN'"),
        "{e}"
    );
    let e = error("mach,cd\n0,0.5\n0.8,\n");
    assert!(e.contains("line 3") && e.contains("column 'cd'"), "{e}");
    let e = error("mach,alpha_deg,cd,cn_alpha_per_rad\n0,0,0.5,2\n0,4,0.5,2\n1,0,0.5,2\n");
    assert!(
        e.contains("complete grid") && e.contains("mach = 1, alpha_deg = 4"),
        "{e}"
    );
    let e = error("mach,cd,wat\n0,0.5,1\n");
    assert!(e.contains("unknown column 'wat'"), "{e}");
    let e = error("mach,cd_power_off\n0,0.5\n");
    assert!(e.contains("cd_power_on"), "{e}");
    let e = error("mach,ca,cd\n0,0.5,0.5\n");
    assert!(e.contains("not both"), "{e}");
    let e = error("0,0.5\n0.5,0.4\n0.4,0.3\n");
    assert!(e.contains("line 3") && e.contains("does not increase"), "{e}");
    let t = table("mach,cd,cp_station_m\n0,0.5,1.0\n1,0.5,4.5\n");
    let e = t.check_cp_within(Path::new("bad.csv"), 4.0).unwrap_err().to_string();
    assert!(
        e.contains("bad.csv") && e.contains("line 3") && e.contains("cp_station_m") && e.contains("outside the body"),
        "{e}"
    );
    let e = error(&RASAERO.replace("CA Power-On", "CA On"));
    assert!(e.contains("missing column 'CA Power-On'"), "{e}");
}

fn vehicle_case(dir: &Path, table_text: &str) -> Case {
    std::fs::write(dir.join("aero.csv"), table_text).unwrap();
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/validation-vehicle.toml"
    ))
    .unwrap()
    .replace("aero/validation-vehicle.csv", "aero.csv")
    .replace("max_time_s = 3600.0", "max_time_s = 60.0");
    Case::from_toml_str(&text, dir).unwrap()
}

#[test]
fn flights_record_the_time_spent_outside_the_table() {
    let dir = std::env::temp_dir().join(format!("sdps-aero-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Covering table: never outside.
    let wide = "mach,cd,cn_alpha_per_rad,cp_station_m\n0,0.45,11,3.2\n6,0.45,11,3.2\n";
    let f = simulate(&vehicle_case(&dir, wide)).unwrap();
    assert_eq!(f.summary.time_outside_aero_table_s, 0.0);
    // The same coefficients only up to Mach 0.5: the flight exceeds it (max Mach > 1).
    let narrow = "mach,cd,cn_alpha_per_rad,cp_station_m\n0,0.45,11,3.2\n0.5,0.45,11,3.2\n";
    let g = simulate(&vehicle_case(&dir, narrow)).unwrap();
    // Clamping constant coefficients changes nothing but the record.
    assert!((g.summary.max_mach - f.summary.max_mach).abs() < 1e-9);
    let above: f64 = {
        // Time above Mach 0.5 from the recorded history (0.1 s spacing).
        let mach = sdps_core::flight::history::column("mach");
        let rows = &f.history.rows();
        rows.windows(2)
            .filter(|w| w[1][mach] > 0.5)
            .map(|w| w[1][0] - w[0][0])
            .sum()
    };
    let t = g.summary.time_outside_aero_table_s;
    assert!(
        t > 0.0 && (t - above).abs() < 0.3,
        "outside {t} s, history above Mach 0.5 for {above} s"
    );
    std::fs::remove_dir_all(&dir).ok();
}
