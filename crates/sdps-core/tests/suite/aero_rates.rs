//! The rate terms of a coefficient table (docs/models/aero-rates.md): the
//! pitch- and yaw-rate forces `cn_q`, `cy_r`, the damping derivatives moved
//! from `damping_reference_m` to the moving CG, and the roll forcing
//! `cl_forcing`.
//!
//! References: the direct sum over point lifting surfaces of each surface's
//! normal force at the incidence the body rates give it (the quasi-steady
//! model of Etkin & Reid, *Dynamics of Flight*, 1996, §5.9, evaluated here
//! with the body's velocity field v + omega x r, independently of the
//! transfer formulas); the closed-form solution of the roll equation
//! I_x p' = q S d (Cl_forcing + Clp p d / 2V); and the flight's own recorded
//! history, recomputed from its state.

use nalgebra::Vector3;
use sdps_core::aero::model::NormalForceSlope;
use sdps_core::aero::{AeroTable, CoefficientScale, DragOverride, ForceSet, TableAero};
use sdps_core::case::Case;
use sdps_core::dynamics::models::{AeroInput, AeroModel};
use sdps_core::flight::{history, FlightSetup};
use sdps_core::integrate::{FnSystem, Integrator, IntegratorKind, IntegratorSettings};
use std::path::{Path, PathBuf};

/// Reference diameter (all three reference lengths), m, and area, m^2.
const D_M: f64 = 0.2;
const AREA_M2: f64 = std::f64::consts::PI * D_M * D_M / 4.0;

/// Three point lifting surfaces (CN_alpha per rad, station m aft of the tip):
/// a nose, a boat tail (negative slope) and a fin set, roughly the validation
/// vehicle's.
const SURFACES: [(f64, f64); 3] = [(2.0, 0.4), (-0.5, 3.7), (9.0, 3.8)];
/// The arbitrary point the table's rate derivatives are tabulated about, m.
const REFERENCE_M: f64 = 2.0;

fn a0() -> f64 {
    SURFACES.iter().map(|s| s.0).sum()
}

/// CP of the surfaces (N09 eq. 3.29), m.
fn cp_m() -> f64 {
    SURFACES.iter().map(|s| s.0 * s.1).sum::<f64>() / a0()
}

/// (Cm_q, CN_q) of the surfaces about `station_m`: -2 sum CN_i x_i^2 and
/// 2 sum CN_i x_i with x_i in calibres from the station.
fn rate_derivatives_about(station_m: f64) -> (f64, f64) {
    let x = |s: f64| (s - station_m) / D_M;
    (
        -2.0 * SURFACES.iter().map(|(c, s)| c * x(*s) * x(*s)).sum::<f64>(),
        2.0 * SURFACES.iter().map(|(c, s)| c * x(*s)).sum::<f64>(),
    )
}

/// The rate force and moment about the CG by summing each surface's normal
/// force at its local incidence: the surface at r_i (body axes, from the CG)
/// moves through the air at V x + omega x r_i, its crossflow component over V
/// is its incidence (linear, as the tabulated slopes are), and its normal
/// force -q S CN_alpha_i (crossflow / V) opposes the crossflow.
fn direct_sum(input: &AeroInput, cg_station_m: f64) -> (Vector3<f64>, Vector3<f64>) {
    let v = input.airspeed_m_s;
    let q_s = input.dynamic_pressure_pa * AREA_M2;
    let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
    for (cn_alpha, station) in SURFACES {
        let r = Vector3::new(-(station - cg_station_m), 0.0, 0.0);
        let local = input.omega_body_rad_s.cross(&r);
        let crossflow = Vector3::new(0.0, local.y, local.z);
        let f = -q_s * cn_alpha * crossflow / v;
        force += f;
        moment += r.cross(&f);
    }
    (force, moment)
}

fn table(text: &str) -> AeroTable {
    AeroTable::from_str_any(Path::new("rates.csv"), text).unwrap()
}

fn model(t: AeroTable) -> TableAero {
    TableAero {
        table: t,
        reference_area_m2: AREA_M2,
        reference_length_m: Vector3::repeat(D_M),
        cn_alpha_default_per_rad: 0.0,
        cp_station_default_m: None,
        damping_default_per_rad: Vector3::zeros(),
        scale: CoefficientScale::default(),
        damping_reference: None,
    }
}

/// The surfaces as a Mach-only table: the normal force as `cn_alpha_per_rad`,
/// the rate pair about REFERENCE_M.
fn slope_column_table() -> String {
    slope_column_table_about(REFERENCE_M)
}

fn slope_column_table_about(station_m: f64) -> String {
    let (cmq, cn_q) = rate_derivatives_about(station_m);
    let (a0, cp) = (a0(), cp_m());
    format!(
        "mach,cd,cn_alpha_per_rad,cp_station_m,cmq,cn_q\n0,0.4,{a0},{cp},{cmq},{cn_q}\n2,0.5,{a0},{cp},{cmq},{cn_q}\n"
    )
}

/// The same surfaces with the normal force as a `cn` column over alpha (the
/// slope of the transfer then comes from CN at the first nonzero alpha node).
fn cn_column_table() -> String {
    let (cmq, cn_q) = rate_derivatives_about(REFERENCE_M);
    let (a0, cp) = (a0(), cp_m());
    let mut text = String::from("mach,alpha_deg,ca,cn,cp_station_m,cmq,cn_q\n");
    for mach in [0.0, 2.0] {
        for alpha_deg in [0.0f64, 4.0, 10.0] {
            let cn = a0 * alpha_deg.to_radians();
            text.push_str(&format!("{mach},{alpha_deg},0.4,{cn},{cp},{cmq},{cn_q}\n"));
        }
    }
    text
}

/// The same surfaces as a six-component table (lift and side force slopes),
/// with the yaw pair given explicitly and `cn_alpha_per_rad` as the slope.
fn six_component_table() -> String {
    let (cmq, cn_q) = rate_derivatives_about(REFERENCE_M);
    let a0 = a0();
    let mut text = String::from("mach,alpha_deg,beta_deg,cd,cl,cy,cn_alpha_per_rad,cmq,cn_q,cnr,cy_r\n");
    for mach in [0.0, 2.0] {
        for alpha_deg in [-5.0f64, 0.0, 5.0] {
            for beta_deg in [-5.0f64, 0.0, 5.0] {
                let (cl, cy) = (a0 * alpha_deg.to_radians(), -a0 * beta_deg.to_radians());
                text.push_str(&format!(
                    "{mach},{alpha_deg},{beta_deg},0.4,{cl},{cy},{a0},{cmq},{cn_q},{cmq},{cn_q}\n"
                ));
            }
        }
    }
    text
}

/// Straight flight at zero incidence with pitch and yaw rates, CG at `cg_m`.
fn input(cg_m: f64, omega: Vector3<f64>) -> AeroInput {
    let v: f64 = 150.0;
    AeroInput {
        mach: 0.44,
        airflow_body: Vector3::x(),
        airspeed_m_s: v,
        dynamic_pressure_pa: 0.5 * 1.1 * v * v,
        density_kg_m3: 1.1,
        viscosity_pa_s: 1.8e-5,
        altitude_m: 500.0,
        omega_body_rad_s: omega,
        cg_body_m: Vector3::new(-cg_m, 0.0, 0.0),
        thrust_fraction: 0.0,
    }
}

fn relative_error(got: &Vector3<f64>, want: &Vector3<f64>) -> f64 {
    (got - want).norm() / want.norm()
}

#[test]
fn rate_terms_moved_from_the_reference_equal_the_sum_over_the_surfaces() {
    let omega = Vector3::new(0.0, 0.7, -0.4);
    let tables = [
        ("cn_alpha_per_rad column", slope_column_table()),
        ("cn column", cn_column_table()),
        ("six-component", six_component_table()),
    ];
    for (what, text) in tables {
        let flown = model(table(&text)).with_damping_reference(REFERENCE_M, false).unwrap();
        let expect_slope = match what {
            "cn column" => "tabulated",
            _ => "column",
        };
        let slope = &flown.damping_reference.as_ref().unwrap().slope;
        assert_eq!(
            matches!(slope, NormalForceSlope::Tabulated(_)),
            expect_slope == "tabulated",
            "{what}: {slope:?}"
        );
        // CG stations ahead of, at and aft of the reference, and aft of the CP.
        for cg in [1.2, REFERENCE_M, 2.6, 3.1, 3.5] {
            let inp = input(cg, omega);
            let s = flown.evaluate(&inp);
            let (f, m) = direct_sum(&inp, cg);
            // At zero incidence the static normal force is zero, so the force
            // across the axis and the pitch/yaw moments are the rate terms alone.
            let got_f = Vector3::new(0.0, s.force_body_n.y, s.force_body_n.z);
            let got_m = Vector3::new(0.0, s.moment_body_n_m.y, s.moment_body_n_m.z);
            // Both are sums of a few terms of similar size: 1e-12 is a few
            // hundred ulps, room for the transfer's different order of sums.
            let (ef, em) = (relative_error(&got_f, &f), relative_error(&got_m, &m));
            assert!(
                ef < 1e-12,
                "{what}, CG {cg} m: force {got_f:?} vs direct {f:?} ({ef:e})"
            );
            assert!(
                em < 1e-12,
                "{what}, CG {cg} m: moment {got_m:?} vs direct {m:?} ({em:e})"
            );
            // Without the reference the derivatives are taken about the CG as
            // tabulated: right only at the reference itself.
            let mut unmoved = flown.clone();
            unmoved.damping_reference = None;
            let u = unmoved.evaluate(&inp);
            let um = Vector3::new(0.0, u.moment_body_n_m.y, u.moment_body_n_m.z);
            // (Pitch only: unmoved, a table without cnr has no yaw damping.)
            let pitch_error = (um.y - m.y).abs() / m.y.abs();
            if cg == REFERENCE_M {
                assert!(pitch_error < 1e-12, "{what}: {pitch_error:e}");
            } else {
                assert!(pitch_error > 1e-2, "{what}, CG {cg}: the transfer changes nothing");
            }
        }
    }
}

#[test]
fn the_rate_force_pushes_an_aft_surface_against_its_motion() {
    // One fin set aft of the CG: a nose-up pitch rate moves the tail down (+z),
    // the air pushes it up (-z); a nose-right yaw rate swings it to port (-y),
    // the air pushes it to starboard (+y). CN_q and CY_r > 0, Cm_q < 0.
    let (cmq, cn_q) = rate_derivatives_about(REFERENCE_M);
    assert!(cn_q > 0.0 && cmq < 0.0);
    let flown = model(table(&slope_column_table()))
        .with_damping_reference(REFERENCE_M, false)
        .unwrap();
    let s = flown.evaluate(&input(REFERENCE_M, Vector3::new(0.0, 0.5, 0.5)));
    let f = s.force_body_n;
    assert!(f.z < 0.0 && f.y > 0.0, "force x {} y {} z {}", f.x, f.y, f.z);
    assert!(
        s.moment_body_n_m.y < 0.0 && s.moment_body_n_m.z < 0.0,
        "{:?}",
        s.moment_body_n_m
    );
}

#[test]
fn the_yaw_pair_is_the_pitch_pair_in_an_axisymmetric_table() {
    // Without cnr/cy_r columns the reference model flies Cn_r = Cm_q, CY_r = CN_q;
    // the same table with the columns spelled out flies the same numbers.
    let (cmq, cn_q) = rate_derivatives_about(REFERENCE_M);
    let explicit = slope_column_table()
        .replacen("cn_q\n", "cn_q,cnr,cy_r\n", 1)
        .replace(&format!("{cn_q}\n"), &format!("{cn_q},{cmq},{cn_q}\n"));
    let implicit = model(table(&slope_column_table()))
        .with_damping_reference(REFERENCE_M, false)
        .unwrap();
    let explicit = model(table(&explicit))
        .with_damping_reference(REFERENCE_M, false)
        .unwrap();
    assert!(implicit.damping_reference.as_ref().unwrap().yaw_from_pitch);
    assert!(!explicit.damping_reference.as_ref().unwrap().yaw_from_pitch);
    let inp = input(2.7, Vector3::new(0.1, -0.3, 0.8));
    let (a, b) = (implicit.evaluate(&inp), explicit.evaluate(&inp));
    assert_eq!(a.force_body_n, b.force_body_n);
    assert_eq!(a.moment_body_n_m, b.moment_body_n_m);
}

#[test]
fn a_drag_override_flies_the_rate_forces_of_its_rest() {
    let rest = model(table(&cn_column_table()))
        .with_damping_reference(REFERENCE_M, false)
        .unwrap();
    let drag = model(table("mach,cd\n0,0.3\n2,0.6\n"));
    let both = DragOverride {
        drag: drag.clone(),
        rest: rest.clone(),
    };
    let inp = input(2.9, Vector3::new(0.2, 0.6, -0.5));
    let (b, r, d) = (both.evaluate(&inp), rest.evaluate(&inp), drag.evaluate(&inp));
    let (f, _) = direct_sum(&inp, 2.9);
    assert_eq!(
        (b.force_body_n.y, b.force_body_n.z),
        (r.force_body_n.y, r.force_body_n.z)
    );
    assert_eq!(b.force_body_n.x, d.force_body_n.x);
    assert_eq!(b.moment_body_n_m, r.moment_body_n_m);
    // ... and they are the surfaces' rate forces (1e-12 as above).
    assert!((b.force_body_n.z - f.z).abs() < 1e-12 * f.norm());
    assert!((b.force_body_n.y - f.y).abs() < 1e-12 * f.norm());
}

/// Steady roll: I_x p' = q S d (Cl_f + Clp p d / 2V) has the fixed point
/// p = -2 V Cl_f / (Clp d) and the time constant tau = -2 V I_x / (q S d^2 Clp).
/// The roll axis alone is integrated at constant speed with the model's roll
/// moment; the exact solution from rest is p(t) = p_ss (1 - exp(-t / tau)).
fn check_steady_roll(text: &str, cl_forcing_total: f64) {
    let flown = model(table(text));
    let (clp, i_x) = (-3.2, 0.08);
    let inp = input(2.5, Vector3::zeros());
    let (v, q_s) = (inp.airspeed_m_s, inp.dynamic_pressure_pa * AREA_M2);
    let p_ss = -2.0 * v * cl_forcing_total / (clp * D_M);
    let tau = -2.0 * v * i_x / (q_s * D_M * D_M * clp);
    let mut system = FnSystem::new(|_t: f64, y: &[f64], dy: &mut [f64]| {
        let s = flown.evaluate(&AeroInput {
            omega_body_rad_s: Vector3::new(y[0], 0.0, 0.0),
            ..inp
        });
        dy[0] = s.moment_body_n_m.x / i_x;
        Ok(())
    });
    // RK4 at tau/2000: its global error ~(h/tau)^4 ~ 1e-14 of p_ss, far below
    // the 1e-9 asked of the rate at one and at ten time constants.
    let settings = IntegratorSettings {
        step_s: tau / 2000.0,
        ..IntegratorSettings::default()
    };
    let mut integ = Integrator::new(IntegratorKind::Rk4, 1, settings).unwrap();
    let (mut t, mut y) = (0.0, [0.0]);
    for (t_end, want) in [
        (tau, p_ss * (1.0 - (-1.0f64).exp())),
        (10.0 * tau, p_ss * (1.0 - (-10.0f64).exp())),
    ] {
        while t < t_end - 1e-12 * tau {
            integ.step(&mut system, &mut t, &mut y, t_end).unwrap();
        }
        assert!(
            (y[0] - want).abs() < 1e-9 * p_ss.abs(),
            "p({:.2} tau) = {} rad/s, closed form {want}",
            t / tau,
            y[0]
        );
    }
    println!("steady roll {p_ss:.4} rad/s, tau {tau:.4} s: p(10 tau) = {:.6}", y[0]);
}

#[test]
fn roll_forcing_and_damping_give_the_closed_form_steady_roll() {
    // Axisymmetric table with cl_forcing: it stays axisymmetric.
    let text =
        "mach,cd,cn_alpha_per_rad,cp_station_m,clp,cl_forcing\n0,0.4,10,3.1,-3.2,0.012\n2,0.5,10,3.1,-3.2,0.012\n";
    assert_eq!(table(text).force_set, ForceSet::AxialNormal);
    check_steady_roll(text, 0.012);
    // A six-component table: the forcing adds to its cl_roll column.
    let mut six = String::from("mach,beta_deg,cd,cy,cl_roll,clp,cl_forcing\n");
    for mach in [0.0, 2.0] {
        for beta in [-5.0f64, 0.0, 5.0] {
            six.push_str(&format!(
                "{mach},{beta},0.4,{},0.003,-3.2,0.009\n",
                -10.0 * beta.to_radians()
            ));
        }
    }
    assert_eq!(table(&six).force_set, ForceSet::WindAxes);
    check_steady_roll(&six, 0.012);
}

// ---- flights ----

fn examples() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sdps-aero-rates-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// The validation vehicle (its components move the CG through the burn) in
/// a 12 m/s crosswind, flying `aerodynamics`.
fn vehicle_with(aerodynamics: toml::Table) -> toml::Table {
    let mut t: toml::Table = std::fs::read_to_string(examples().join("validation-vehicle.toml"))
        .unwrap()
        .parse()
        .unwrap();
    t.insert("aerodynamics".into(), toml::Value::Table(aerodynamics));
    let env = t["environment"].as_table_mut().unwrap();
    env.insert(
        "wind".into(),
        toml::Value::Table(toml::toml! { speed_m_s = 12.0
        from_deg = 270.0 }),
    );
    t
}

fn case_of(t: &toml::Table) -> Result<Case, String> {
    Case::from_toml_str(&toml::to_string(t).unwrap(), &examples()).map_err(|e| e.to_string())
}

fn setup(t: &toml::Table) -> Result<FlightSetup, String> {
    FlightSetup::from_case(&case_of(t)?).map_err(|e| e.to_string())
}

#[test]
fn in_flight_the_damping_follows_the_moving_cg() {
    let path = temp_file("surfaces.csv", &slope_column_table());
    let mut aero = toml::Table::new();
    aero.insert("table".into(), path.to_string_lossy().into_owned().into());
    aero.insert("damping_reference_m".into(), REFERENCE_M.into());
    let flight = setup(&vehicle_with(aero)).unwrap().run(true);
    assert!(!flight
        .summary
        .assumed_defaults
        .iter()
        .any(|d| d.contains("about the current CG")));
    // The static part, recomputed by the same table without rates (omega = 0:
    // no rate term); the rate part by the sum over the surfaces at the CG of
    // the row.
    let static_model = model(table(&slope_column_table()));
    let c = |name: &str| history::column(name);
    let rail_exit = flight.summary.rail_exit_time_s.unwrap();
    let (mut cg_min, mut cg_max, mut checked, mut discriminating) = (f64::MAX, f64::MIN, 0, 0);
    for row in &flight.history.rows() {
        if row[c("phase")] != 1.0 || row[c("time_s")] < rail_exit + 0.5 {
            continue;
        }
        let (a, b) = (row[c("alpha_deg")].to_radians(), row[c("beta_deg")].to_radians());
        let cg = row[c("cg_station_m")];
        let omega = Vector3::new(row[c("p_deg_s")], row[c("q_deg_s")], row[c("r_deg_s")]).map(f64::to_radians);
        let inp = AeroInput {
            mach: row[c("mach")],
            airflow_body: Vector3::new(a.cos() * b.cos(), b.sin(), a.sin() * b.cos()),
            airspeed_m_s: row[c("airspeed_m_s")],
            dynamic_pressure_pa: row[c("dynamic_pressure_pa")],
            density_kg_m3: row[c("density_kg_m3")],
            viscosity_pa_s: 1.8e-5,
            altitude_m: row[c("altitude_msl_m")],
            omega_body_rad_s: Vector3::zeros(),
            cg_body_m: Vector3::new(-cg, 0.0, 0.0),
            thrust_fraction: 1.0,
        };
        let s = static_model.evaluate(&inp);
        let (rate_f, rate_m) = direct_sum(
            &AeroInput {
                omega_body_rad_s: omega,
                ..inp
            },
            cg,
        );
        let want_f = Vector3::new(0.0, s.force_body_n.y + rate_f.y, s.force_body_n.z + rate_f.z);
        let want_m = Vector3::new(0.0, s.moment_body_n_m.y + rate_m.y, s.moment_body_n_m.z + rate_m.z);
        let got_f = Vector3::new(0.0, row[c("aero_force_y_n")], row[c("aero_force_z_n")]);
        let got_m = Vector3::new(0.0, row[c("aero_moment_m_n_m")], row[c("aero_moment_n_n_m")]);
        // The recorded angles and rates are the flown ones through a degree
        // round trip (~1e-16): 1e-9 of the static plus rate magnitudes.
        let tol_f = 1e-9 * (s.force_body_n.norm() + rate_f.norm());
        let tol_m = 1e-9 * (s.moment_body_n_m.norm() + rate_m.norm());
        assert!(
            (got_f - want_f).norm() <= tol_f,
            "t {}: force {got_f:?} vs {want_f:?}",
            row[c("time_s")]
        );
        assert!(
            (got_m - want_m).norm() <= tol_m,
            "t {}: moment {got_m:?} vs {want_m:?}",
            row[c("time_s")]
        );
        // The damping the table gives about its reference, taken about this CG
        // unmoved, would be measurably wrong here.
        let (cmq_ref, _) = rate_derivatives_about(REFERENCE_M);
        let k = 0.25 * inp.density_kg_m3 * inp.airspeed_m_s * AREA_M2 * D_M * D_M;
        let unmoved_pitch = s.moment_body_n_m.y + k * cmq_ref * omega.y;
        if (unmoved_pitch - want_m.y).abs() > 1e3 * tol_m {
            discriminating += 1;
        }
        cg_min = cg_min.min(cg);
        cg_max = cg_max.max(cg);
        checked += 1;
    }
    println!("{checked} powered rows, CG {cg_min:.3}..{cg_max:.3} m, {discriminating} tell the moved damping apart");
    assert!(checked > 100, "{checked} rows");
    assert!(cg_max - cg_min > 0.1, "the CG moved only {cg_min}..{cg_max} m");
    assert!(discriminating > checked / 2, "{discriminating} of {checked}");
}

#[test]
fn the_flight_does_not_depend_on_the_point_the_table_is_written_about() {
    // The same surfaces tabulated about 2.0 m and about 3.0 m, each with its
    // reference: the physics is the same, only the bookkeeping point differs.
    let apogee = |station_m: f64| {
        let path = temp_file(
            &format!("surfaces-{station_m}.csv"),
            &slope_column_table_about(station_m),
        );
        let mut aero = toml::Table::new();
        aero.insert("table".into(), path.to_string_lossy().into_owned().into());
        aero.insert("damping_reference_m".into(), station_m.into());
        setup(&vehicle_with(aero))
            .unwrap()
            .run(false)
            .summary
            .apogee_agl_m
            .unwrap()
    };
    let (a, b) = (apogee(2.0), apogee(3.0));
    println!("apogee {a:.6} m (table about 2.0 m) vs {b:.6} m (about 3.0 m)");
    // The two tables differ only by rounding, which can change the adaptive
    // step sequence; its effect is bounded by the local tolerance (rtol 1e-8),
    // so 1e-7 (measured: ~1e-12 in this 12 m/s crosswind).
    assert!((a - b).abs() < 1e-7 * a, "{a} vs {b}");
}

#[test]
fn without_a_reference_the_summary_says_the_damping_is_about_the_current_cg() {
    let path = temp_file("surfaces-unmoved.csv", &slope_column_table());
    let mut aero = toml::Table::new();
    aero.insert("table".into(), path.to_string_lossy().into_owned().into());
    let s = setup(&vehicle_with(aero)).unwrap();
    let line = s
        .assumptions
        .iter()
        .find(|d| d.contains("about the current CG"))
        .expect("an assumed default about the damping's reference");
    assert!(
        line.starts_with("aerodynamics.damping_reference_m") && line.contains("cmq, cn_q"),
        "{line}"
    );
}

fn error_of(aero: toml::Table) -> String {
    setup(&vehicle_with(aero)).err().expect("an error")
}

#[test]
fn a_bad_damping_reference_is_a_one_line_error_naming_the_key() {
    let table = temp_file("surfaces-err.csv", &slope_column_table())
        .to_string_lossy()
        .into_owned();
    let no_cn_q = temp_file(
        "no-cn-q.csv",
        "mach,cd,cn_alpha_per_rad,cp_station_m,cmq\n0,0.4,10,3.1,-900\n2,0.5,10,3.1,-900\n",
    )
    .to_string_lossy()
    .into_owned();
    let drag_only = temp_file("drag-only.csv", "mach,cd\n0,0.4\n2,0.5\n")
        .to_string_lossy()
        .into_owned();
    let with = |file: Option<&str>, station: f64| {
        let mut a = toml::Table::new();
        if let Some(f) = file {
            a.insert("table".into(), f.into());
        }
        a.insert("damping_reference_m".into(), station.into());
        a
    };
    for (aero, value, expected) in [
        (with(Some(&table), 5.0), "5", "from 0 to 4 m"),
        (with(Some(&table), -0.1), "-0.1", "from 0 to 4 m"),
        (with(Some(&table), f64::NAN), "NaN", "from 0 to 4 m"),
        (with(None, 2.0), "2", "only with aerodynamics.table"),
        (with(Some(&no_cn_q), 2.0), "2", "'cn_q' column"),
        (with(Some(&drag_only), 2.0), "2", "drag-only"),
    ] {
        let e = error_of(aero);
        assert!(!e.contains('\n'), "{e}");
        assert!(
            e.contains(&format!("aerodynamics.damping_reference_m = {value}")) && e.contains(expected),
            "{e}"
        );
    }
    // A good one builds.
    assert!(setup(&vehicle_with(with(Some(&table), 2.0))).is_ok());
}

fn undamped_warning(aero: toml::Table) -> Option<String> {
    setup(&vehicle_with(aero))
        .unwrap()
        .warnings
        .into_iter()
        .find(|w| w.code == "undamped")
        .map(|w| w.message)
}

#[test]
fn a_flight_without_pitch_or_yaw_damping_is_warned_about() {
    let constants = |extra: &[(&str, f64)]| {
        let mut a = toml::Table::new();
        for (k, v) in [("cd", 0.45), ("cn_alpha_per_rad", 10.0), ("cp_station_m", 3.1)]
            .iter()
            .chain(extra)
        {
            a.insert(k.to_string(), (*v).into());
        }
        a
    };
    // Constant coefficients with a static moment and no damping.
    let w = undamped_warning(constants(&[])).expect("a warning");
    assert!(w.contains("pitch (no cmq)") && w.contains("yaw (no cnr)"), "{w}");
    // ... with damping: none; with it scaled to zero: again.
    assert_eq!(undamped_warning(constants(&[("cmq", -900.0), ("cnr", -900.0)])), None);
    let mut scaled = constants(&[("cmq", -900.0), ("cnr", -900.0)]);
    scaled.insert("scale".into(), toml::Value::Table(toml::toml! { damping = 0.0 }));
    assert!(undamped_warning(scaled)
        .expect("a warning")
        .contains("scale.damping = 0"));
    // A drag-only body (no normal force, nothing to damp): none.
    let mut drag = toml::Table::new();
    drag.insert("cd".into(), 0.45.into());
    assert_eq!(undamped_warning(drag), None);
    // A table whose damping columns are zero everywhere.
    let zero = temp_file(
        "zero-damping.csv",
        "mach,cd,cn_alpha_per_rad,cp_station_m,clp,cmq,cnr\n0,0.4,10,3.1,-1,0,0\n2,0.5,10,3.1,-1,0,0\n",
    );
    let mut a = toml::Table::new();
    a.insert("table".into(), zero.to_string_lossy().into_owned().into());
    let w = undamped_warning(a).expect("a warning");
    assert!(
        w.contains("pitch (cmq is zero everywhere)") && w.contains("yaw (cnr is zero everywhere)"),
        "{w}"
    );
    // A table without any damping column (as before this warning existed).
    let none = temp_file(
        "no-damping.csv",
        "mach,cd,cn_alpha_per_rad,cp_station_m\n0,0.4,10,3.1\n2,0.5,10,3.1\n",
    );
    let mut a = toml::Table::new();
    a.insert("table".into(), none.to_string_lossy().into_owned().into());
    assert!(undamped_warning(a).is_some());
}

#[test]
fn next_to_cn_the_slope_column_sets_only_the_rate_terms_and_round_trips() {
    // CN at 10 deg is 1.5 while cn_alpha_per_rad says 20 per rad (3.49 at
    // 10 deg): the static normal force is the cn column's.
    let text = "mach,alpha_deg,ca,cn,cn_alpha_per_rad,cp_station_m,cmq,cn_q,cy_r,cl_forcing\n\
                0,0,0.4,0,20,3.0,-800,30,31,0.01\n0,10,0.45,1.5,20,3.0,-800,30,31,0.01\n\
                2,0,0.5,0,20,3.0,-800,30,31,0.01\n2,10,0.55,1.5,20,3.0,-800,30,31,0.01\n";
    let t = table(text);
    assert_eq!(t.force_set, ForceSet::AxialNormal);
    let flown = model(t.clone());
    let a = 10f64.to_radians();
    let s = flown.evaluate(&AeroInput {
        airflow_body: Vector3::new(a.cos(), 0.0, a.sin()),
        ..input(2.5, Vector3::zeros())
    });
    let q_s = 0.5 * 1.1 * 150.0 * 150.0 * AREA_M2;
    assert!(
        (s.force_body_n.z + q_s * 1.5).abs() < 1e-12 * q_s,
        "{}",
        s.force_body_n.z
    );
    // ... and it is the slope the transfer uses.
    let moved = model(t.clone()).with_damping_reference(2.0, false).unwrap();
    assert!(matches!(
        moved.damping_reference.unwrap().slope,
        NormalForceSlope::Column
    ));
    // The new columns are written back as they were read.
    let back = table(&t.to_csv_string(&[]));
    assert_eq!(back.grid, t.grid);
    // cn with cl is still two normal forces.
    let e = AeroTable::from_str_any(Path::new("bad.csv"), "mach,cd,cl,cn\n0,0.4,0,0\n1,0.4,0,0\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("give the normal force one way"), "{e}");
}
