//! The vehicle as components in the case file: errors that name the component
//! and the key, composition against hand calculations (textbook tube and
//! point-mass formulas with the parallel-axis theorem), draining propellant
//! (direction of the CG shift, burnout equal to the empty vehicle, inertia
//! rates against finite differences), and the validation vehicle's budget
//! against the paper's Table 1.

use std::f64::consts::PI;
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use sdps_core::build;
use sdps_core::build::parts::vehicle_parts;
use sdps_core::case::Case;
use sdps_core::dynamics::models::{MassModel, MassSample};
use sdps_core::flight::FlightSetup;
use sdps_core::reports::vehicle_report::vehicle_report;
use sdps_core::vehicle::{Fill, FinSet, MassModel as _, MassProperties, TrapezoidalFin};

/// Closed forms in floating point agree to a few ulps; 1e-12 relative leaves
/// room for the dozens of roundings in a composite.
const TOL: f64 = 1e-12;

const HEAD: &str = r#"
name = "test"
[launch]
latitude_deg = 0.0
longitude_deg = 0.0
[launch.rail]
length_m = 5.0
elevation_deg = 85.0
[vehicle]
reference_diameter_m = 0.2
[aerodynamics]
cd = 0.5
"#;

/// A body tube, used by most cases below.
const BODY: &str = r#"
[[vehicle.components]]
name = "body"
shape = "tube"
position_m = 0.5
length_m = 2.0
outer_diameter_m = 0.2
wall_m = 0.003
material = "fiberglass"
"#;

fn case(extra: &str) -> sdps_core::SdpsResult<Case> {
    Case::from_toml_str(&format!("{HEAD}{extra}"), Path::new("."))
}

fn err(extra: &str) -> String {
    case(extra).expect_err("expected an error").to_string()
}

fn close(got: f64, want: f64, tol: f64, what: &str) {
    let scale = got.abs().max(want.abs()).max(1e-300);
    assert!((got - want).abs() <= tol * scale, "{what}: got {got:e}, want {want:e}");
}

fn close_m(got: &Matrix3<f64>, want: &Matrix3<f64>, tol: f64, what: &str) {
    let err = (got - want).abs().max();
    assert!(err <= tol * want.abs().max(), "{what}: got {got}, want {want}");
}

/// `BODY` with one key replaced or added.
fn body_with(key: &str, value: &str) -> String {
    let mut lines: Vec<String> = BODY
        .lines()
        .filter(|l| !l.starts_with(&format!("{key} =")))
        .map(String::from)
        .collect();
    lines.push(format!("{key} = {value}"));
    lines.join("\n") + "\n"
}

#[test]
fn bad_input_names_the_component_and_the_key() {
    // Each class of mistake, with the key the user wrote (diameters, not radii).
    let cases: &[(&str, &str)] = &[
        (
            &body_with("length_m", "-1.0"),
            "vehicle.components.body.length_m = -1: expected a finite number > 0",
        ),
        (
            &body_with("outer_diameter_m", "0.0"),
            "vehicle.components.body.outer_diameter_m = 0: expected a finite number > 0",
        ),
        (
            &body_with("wall_m", "0.15"),
            "vehicle.components.body.wall_m = 0.15: expected a wall thinner than half of outer_diameter_m (0.1 m)",
        ),
        (
            &body_with("material", "\"unobtanium\""),
            "vehicle.components.body.material = \"unobtanium\": expected a known material (",
        ),
        (
            &(body_with("wall_m", "0.003").replace("material = \"fiberglass\"\n", "") + "density_kg_m3 = 0.0\n"),
            "vehicle.components.body.density_kg_m3 = 0: expected a finite number > 0",
        ),
        (
            &(body_with("material", "\"fiberglass\"").replace("wall_m = 0.003\n", "") + "inner_diameter_m = 0.3\n"),
            "vehicle.components.body.inner_diameter_m = 0.3: expected a diameter > 0 and < outer_diameter_m (0.2 m)",
        ),
        (
            &body_with("span_m", "0.1"),
            "vehicle.components.body.span_m: not used by shape = \"tube\" (it takes length_m,",
        ),
        (
            &body_with("mass_kg", "2.0"),
            "vehicle.components.body: give only one of material, density_kg_m3 or mass_kg",
        ),
        (
            &body_with("roll_deg", "nan"),
            "vehicle.components.body.roll_deg = NaN: expected a finite number",
        ),
    ];
    for (text, want) in cases {
        let got = err(text);
        assert!(got.starts_with(want), "\n got: {got}\nwant: {want}");
    }
    // Shapes other than the tube.
    let fuel = r#"
[[vehicle.components]]
name = "grain"
shape = "fuel_grain"
position_m = 2.0
length_m = 0.4
outer_diameter_m = 0.15
port_diameter_m = 0.16
material = "paraffin"
[motor]
kind = "constant_thrust"
thrust_n = 1000.0
burn_time_s = 5.0
"#;
    let got = err(&format!("{BODY}{fuel}"));
    assert!(
        got.starts_with(
            "vehicle.components.grain.port_diameter_m = 0.16: expected a diameter > 0 and < outer_diameter_m (0.15 m)"
        ),
        "{got}"
    );
    let fins = r#"
[[vehicle.components]]
name = "fins"
shape = "trapezoidal_fins"
position_m = 2.0
count = 3
root_chord_m = 0.3
tip_chord_m = 0.1
sweep_m = 0.1
thickness_m = 0.004
material = "plywood"
"#;
    assert_eq!(
        err(&format!("{BODY}{fins}")),
        "vehicle.components.fins.span_m: missing: shape = \"trapezoidal_fins\" needs span_m"
    );
    let nose = "[[vehicle.components]]\nname = \"nose\"\nshape = \"tangent_ogive\"\nlength_m = 0.05\n\
                outer_diameter_m = 0.2\nwall_m = 0.003\nmaterial = \"pla\"\n";
    assert_eq!(
        err(nose),
        "vehicle.components.nose.length_m = 0.05: expected a length >= half of outer_diameter_m (0.1 m) for a tangent ogive"
    );
    // Names are key paths: unique.
    let got = err(&format!("{BODY}{BODY}"));
    assert!(got.starts_with("vehicle.components[1].name = \"body\""), "{got}");
    // An unknown shape is caught by the schema, with the line.
    let got = err(&BODY.replace("\"tube\"", "\"cube\""));
    assert!(
        got.starts_with("vehicle.components[0].shape: unknown variant `cube`"),
        "{got}"
    );
    // The user's own material table.
    let ok = case(&format!(
        "{}[vehicle.materials]\nunobtanium = 1234.0\n",
        body_with("material", "\"unobtanium\"")
    ))
    .unwrap();
    let parts = vehicle_parts(&ok).unwrap().unwrap();
    let m = parts.fixed_mass_properties().unwrap().mass_kg;
    close(
        m,
        1234.0 * PI / 4.0 * (0.2f64.powi(2) - 0.194f64.powi(2)) * 2.0,
        TOL,
        "custom material",
    );
    let got = err(&format!("{BODY}[vehicle.materials]\nlead = -1.0\n"));
    assert!(got.starts_with("vehicle.materials.lead = -1"), "{got}");
}

#[test]
fn mass_or_components_and_propellant_against_the_motor() {
    let mass = "[vehicle.mass]\nmass_kg = 10.0\ninertia_kg_m2 = [0.1, 5.0, 5.0]\n";
    assert_eq!(
        err(&format!("{BODY}{mass}")),
        "vehicle: give [[vehicle.components]] or [vehicle.mass], not both"
    );
    assert!(err("").starts_with("vehicle.components: missing"));
    let tank = r#"
[[vehicle.components]]
name = "ox"
shape = "oxidizer_tank"
position_m = 1.0
length_m = 1.0
inner_diameter_m = 0.15
temperature_k = 288.15
"#;
    let grain = r#"
[[vehicle.components]]
name = "grain"
shape = "fuel_grain"
position_m = 2.0
length_m = 0.4
outer_diameter_m = 0.15
port_diameter_m = 0.05
material = "paraffin"
"#;
    let motor = |ox: &str, fuel: &str| {
        format!("[motor]\nkind = \"constant_thrust\"\nthrust_n = 1000.0\nburn_time_s = 5.0\n{ox}{fuel}")
    };
    let base = format!("{BODY}{tank}{grain}");
    // The grain's mass is the fuel: 924 * pi/4 (0.15^2 - 0.05^2) 0.4.
    let fuel = 924.0 * PI / 4.0 * (0.15f64.powi(2) - 0.05f64.powi(2)) * 0.4;
    let ok = case(&format!("{base}{}", motor("oxidizer_mass_kg = 10.0\n", ""))).unwrap();
    let parts = vehicle_parts(&ok).unwrap().unwrap();
    close(parts.fuel_mass_kg, fuel, TOL, "fuel from the grain");
    assert_eq!(parts.oxidizer_mass_kg, 10.0);
    // The motor flies that propellant.
    close(
        build::motor(&ok).unwrap().unwrap().initial_propellant_mass_kg(),
        10.0 + fuel,
        TOL,
        "motor propellant",
    );
    let got = err(&format!(
        "{base}{}",
        motor("oxidizer_mass_kg = 10.0\n", "fuel_mass_kg = 6.0\n")
    ));
    assert!(
        got.starts_with("motor.fuel_mass_kg = 6: expected the mass of the fuel_grain vehicle.components.grain"),
        "{got}"
    );
    let got = err(&format!("{base}{}", motor("", "")));
    assert!(
        got.starts_with("motor.oxidizer_mass_kg: missing: the oxidizer_tank vehicle.components.ox"),
        "{got}"
    );
    // 0.0177 m3 holds 14.5 kg of liquid N2O at 288.15 K (822 kg/m3): 20 kg does not fit.
    let got = err(&format!("{base}{}", motor("oxidizer_mass_kg = 20.0\n", "")));
    assert!(
        got.starts_with("motor.oxidizer_mass_kg = 20: expected at most 14.5"),
        "{got}"
    );
    let got = err(&format!("{base}{}", motor("propellant_mass_kg = 20.0\n", "")));
    assert!(got.starts_with("motor.propellant_mass_kg: not used"), "{got}");
    let hot = base.replace("temperature_k = 288.15", "temperature_k = 320.0");
    let got = err(&format!("{hot}{}", motor("oxidizer_mass_kg = 10.0\n", "")));
    assert!(
        got.starts_with("vehicle.components.ox.temperature_k = 320: expected a temperature"),
        "{got}"
    );
    let got = err(&base);
    assert!(
        got.starts_with("vehicle.components.grain: a propellant part needs a [motor]"),
        "{got}"
    );
}

#[test]
fn composite_from_config_matches_hand_calculation() {
    // A tube, three fins and an off-axis point mass: the asymmetric layout of
    // the issue, whose products of inertia do not vanish.
    let text = format!(
        "{BODY}{}",
        r#"
[[vehicle.components]]
name = "fins"
shape = "trapezoidal_fins"
position_m = 2.1
count = 3
roll_deg = 30.0
root_chord_m = 0.3
tip_chord_m = 0.1
span_m = 0.15
sweep_m = 0.12
thickness_m = 0.004
mass_kg = 0.9
[[vehicle.components]]
name = "camera"
shape = "point_mass"
position_m = 1.0
offset_y_m = 0.06
offset_z_m = -0.04
mass_kg = 0.5
"#
    );
    let c = case(&text).unwrap();
    let got = vehicle_parts(&c).unwrap().unwrap().fixed_mass_properties().unwrap();

    // Tube: m = rho pi (R^2 - r^2) L, Ixx = m (R^2 + r^2)/2, Iyy = m (3 (R^2 + r^2) + L^2)/12.
    let (big_r, r, l) = (0.1, 0.097, 2.0);
    let m_tube = 1850.0 * PI * (big_r * big_r - r * r) * l;
    let s = big_r * big_r + r * r;
    let tube = MassProperties::new(
        m_tube,
        Vector3::new(-(0.5 + l / 2.0), 0.0, 0.0),
        Matrix3::from_diagonal(&Vector3::new(
            m_tube * s / 2.0,
            m_tube * (3.0 * s + l * l) / 12.0,
            m_tube * (3.0 * s + l * l) / 12.0,
        )),
    );
    // Fins: the primitive (checked against Monte Carlo in vehicle_mass.rs) with
    // the body radius from reference_diameter_m, one third of the mass each,
    // rolled by 30 deg and placed at 2.1 m.
    let fin = TrapezoidalFin::new(0.3, 0.1, 0.15, 0.12, 0.004, 0.1, Fill::mass(0.3));
    let fins = FinSet::new(fin, 3, 0.0)
        .mass_properties("fins")
        .unwrap()
        .rolled(30f64.to_radians())
        .translated(&Vector3::new(-2.1, 0.0, 0.0));
    let point = Vector3::new(-1.0, 0.06, -0.04);
    let parts = [
        (tube.mass_kg, tube.cg_m, tube.inertia_cg_kg_m2),
        (fins.mass_kg, fins.cg_m, fins.inertia_cg_kg_m2),
        (0.5, point, Matrix3::zeros()),
    ];
    let m: f64 = parts.iter().map(|p| p.0).sum();
    let cg: Vector3<f64> = parts.iter().map(|p| p.1 * p.0).sum::<Vector3<f64>>() / m;
    // Parallel-axis theorem about the composite CG: I = sum I_i + m_i (|d|^2 E - d d^T).
    let inertia: Matrix3<f64> = parts
        .iter()
        .map(|p| {
            let d = p.1 - cg;
            p.2 + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * p.0
        })
        .sum();
    close(got.mass_kg, m, TOL, "mass");
    close(m, m_tube + 0.9 + 0.5, TOL, "fin set mass is the given total");
    for i in 0..3 {
        assert!(
            (got.cg_m[i] - cg[i]).abs() <= TOL * 2.0,
            "cg[{i}]: {} vs {}",
            got.cg_m[i],
            cg[i]
        );
    }
    close_m(&got.inertia_cg_kg_m2, &inertia, TOL, "inertia");
    // The products are those of the offset mass: Ixy = sum m x y about the CG.
    let p = got.components();
    assert!(
        p.ixy_kg_m2.abs() > 1e-4 && p.ixz_kg_m2.abs() > 1e-4 && p.iyz_kg_m2.abs() > 1e-5,
        "{p:?}"
    );
    // The flight gets the same tensor.
    let model = build::mass(&c).unwrap();
    let s = model.mass_at(0.0, &[], &Default::default());
    close_m(&s.inertia_kg_m2, &inertia, TOL, "flight inertia");
}

/// Samples of a case's mass model through the burn, driven by its motor.
fn burn(c: &Case, times: &[f64]) -> Vec<MassSample> {
    let mass = build::mass(c).unwrap();
    let motor = build::motor(c).unwrap().unwrap();
    times
        .iter()
        .map(|&t| {
            let p = motor.as_propulsion().evaluate(t, &[], 101_325.0, &mut []);
            mass.mass_at(t, &[], &p)
        })
        .collect()
}

fn drain_case(extra: &str, tank_at: f64, grain: bool) -> Case {
    let grain = if grain {
        r#"
[[vehicle.components]]
name = "grain"
shape = "fuel_grain"
position_m = 2.6
length_m = 0.4
outer_diameter_m = 0.18
port_diameter_m = 0.06
material = "paraffin"
"#
    } else {
        ""
    };
    let text = format!(
        r#"{BODY}{extra}{grain}
[[vehicle.components]]
name = "ox"
shape = "oxidizer_tank"
position_m = {tank_at}
length_m = 1.0
inner_diameter_m = 0.18
temperature_k = 283.15
[motor]
kind = "constant_thrust"
thrust_n = 2000.0
burn_time_s = 10.0
oxidizer_mass_kg = 15.0
"#
    );
    case(&text).unwrap()
}

const TIMES: [f64; 11] = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0];

#[test]
fn draining_moves_the_cg_the_documented_way_and_ends_empty() {
    // Tank and grain aft of a nose-heavy vehicle's CG: the liquid surface stays
    // aft of the CG and the grain is aft, so the CG moves forward (its station
    // decreases) throughout the burn.
    let ballast =
        "[[vehicle.components]]\nname = \"ballast\"\nshape = \"point_mass\"\nposition_m = 0.6\nmass_kg = 30.0\n";
    let aft = drain_case(ballast, 1.6, true);
    let s = burn(&aft, &TIMES);
    for w in s.windows(2) {
        assert!(
            w[1].cg_station_m() < w[0].cg_station_m() - 1e-4,
            "{} -> {}",
            w[0].cg_station_m(),
            w[1].cg_station_m()
        );
    }
    // Tank forward of a tail-heavy vehicle's CG, no grain: the liquid surface is
    // forward of the CG, so draining from it moves the CG aft.
    let tail = "[[vehicle.components]]\nname = \"tail\"\nshape = \"point_mass\"\nposition_m = 2.5\nmass_kg = 40.0\n";
    let fwd = drain_case(tail, 0.5, false);
    let s = burn(&fwd, &TIMES);
    let parts = vehicle_parts(&fwd).unwrap().unwrap();
    let (_, tank, rho_l, _) = parts.tank().unwrap();
    for (w, t) in s.windows(2).zip(TIMES) {
        // Where the liquid surface is, at the start of the interval.
        let ox = 15.0 * (1.0 - t / 10.0);
        let surface = tank.position_m + tank.length_m - tank.liquid_length_m(ox.max(0.0), rho_l);
        if surface < w[0].cg_station_m() {
            assert!(
                w[1].cg_station_m() > w[0].cg_station_m(),
                "t = {t}: {} -> {}",
                w[0].cg_station_m(),
                w[1].cg_station_m()
            );
        }
    }
    // At burnout (and after) the mass properties are the empty vehicle's.
    for c in [&aft, &fwd] {
        let empty = vehicle_parts(c).unwrap().unwrap().fixed_mass_properties().unwrap();
        for (t, sample) in [10.0, 30.0].into_iter().zip(burn(c, &[10.0, 30.0])) {
            close(sample.mass_kg, empty.mass_kg, TOL, "burnout mass");
            assert!(
                (sample.cg_body_m - empty.cg_m).norm() <= TOL * empty.cg_m.norm(),
                "burnout cg"
            );
            close_m(&sample.inertia_kg_m2, &empty.inertia_cg_kg_m2, 1e-11, "burnout inertia");
            // At the burnout instant the motor is still on the burning side of the
            // discontinuity (its last mass flow); after it nothing changes.
            if t > 10.0 {
                assert_eq!(sample.inertia_rate_kg_m2_s, Matrix3::zeros());
            }
        }
        // At ignition: empty + oxidizer + fuel, exactly.
        let ign = burn(c, &[0.0])[0];
        let p = vehicle_parts(c).unwrap().unwrap();
        close(ign.mass_kg, empty.mass_kg + 15.0 + p.fuel_mass_kg, TOL, "ignition mass");
    }
}

#[test]
fn inertia_rate_matches_finite_differences_through_the_burn() {
    // With the thrust constant the drain is linear in time; the analytic rate
    // must match a central difference (error O(h^2) ~ 1e-7 relative for h = 1 ms).
    // The split into liquid and vapour has a kink where only vapour is left
    // (15 kg (1 - t/10 s) = rho_v V, near t = 8.1 s): sample away from it.
    let c = drain_case("", 1.4, true);
    let h = 1e-3;
    for t in [0.5, 2.0, 4.5, 7.0, 9.5] {
        let s = burn(&c, &[t - h, t, t + h]);
        let fd = (s[2].inertia_kg_m2 - s[0].inertia_kg_m2) / (2.0 * h);
        let scale = fd.abs().max();
        assert!(scale > 1e-3, "t = {t}: the inertia changes");
        let err = (s[1].inertia_rate_kg_m2_s - fd).abs().max();
        assert!(
            err <= 1e-6 * scale,
            "t = {t}: rate {} vs finite difference {fd}",
            s[1].inertia_rate_kg_m2_s
        );
        // Mass rate: the motor's flow.
        close(
            (s[0].mass_kg - s[2].mass_kg) / (2.0 * h),
            (15.0 + vehicle_parts(&c).unwrap().unwrap().fuel_mass_kg) / 10.0,
            1e-9,
            "mass flow",
        );
    }
}

#[test]
fn validation_vehicle_reproduces_table_1_masses() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    for file in ["validation-vehicle.toml", "validation-vehicle-parachute.toml"] {
        let c = Case::from_path(&root.join(file)).unwrap();
        let r = vehicle_report(&c).unwrap();
        // Table 1: 36 kg empty, 30 kg of oxidizer, 6 kg of fuel (to the 11 digits
        // of the closing mass in the file).
        let empty: f64 = r.components.iter().map(|i| i.burnout_mass_kg).sum();
        let ox = r.components.iter().find(|i| i.shape == "oxidizer_tank").unwrap();
        let fuel = r.components.iter().find(|i| i.shape == "fuel_grain").unwrap();
        close(empty, 36.0, 1e-11, "empty mass");
        close(ox.mass_kg, 30.0, TOL, "oxidizer");
        close(fuel.mass_kg, 6.0, TOL, "fuel");
        let all: f64 = r.components.iter().map(|i| i.mass_kg).sum();
        close(r.ignition.mass_kg, all, TOL, "ignition total = sum of the lines");
        close(r.ignition.mass_kg, 72.0, 1e-11, "ignition mass");
        close(r.burnout.mass_kg, 36.0, 1e-11, "burnout mass");
        // The CG moves forward over the burn and the vehicle stays stable.
        assert!(r.burnout.cg_station_m < r.ignition.cg_station_m);
        assert!(r.ignition.static_margin_cal.unwrap() > 2.0, "{:?}", r.ignition);
        // An axisymmetric layout: no products of inertia.
        for p in r.ignition.products_of_inertia_kg_m2 {
            assert!(p.abs() < 1e-12, "{p}");
        }
    }
    // The flight uses it.
    let c = Case::from_path(&root.join("validation-vehicle.toml")).unwrap();
    let f = FlightSetup::from_case(&c).unwrap().run(false);
    let apogee = f.summary.apogee_agl_m.unwrap();
    assert!((14_000.0..16_000.0).contains(&apogee), "{apogee}");
}

#[test]
fn case_without_propellant_parts_keeps_a_point_mass_propellant() {
    // Components for the structure, the propellant as a point at a station.
    let motor = "[motor]\nkind = \"constant_thrust\"\nthrust_n = 1000.0\nburn_time_s = 5.0\npropellant_mass_kg = 4.0\n";
    let c = case(&format!("{BODY}{motor}")).unwrap();
    let got = build::mass(&c).err().expect("an error").to_string();
    assert!(got.starts_with("motor.propellant_cg_station_m: missing"), "{got}");
    let c = case(&format!("{BODY}{motor}propellant_cg_station_m = 1.0\n")).unwrap();
    let s = burn(&c, &[0.0, 5.0]);
    let empty = vehicle_parts(&c).unwrap().unwrap().fixed_mass_properties().unwrap();
    close(s[0].mass_kg, empty.mass_kg + 4.0, TOL, "ignition");
    close(
        s[0].cg_station_m(),
        (empty.mass_kg * 1.5 + 4.0 * 1.0) / (empty.mass_kg + 4.0),
        TOL,
        "ignition cg",
    );
    close(s[1].mass_kg, empty.mass_kg, TOL, "burnout");
}

#[test]
fn the_schema_describes_components() {
    let schema = Case::json_schema();
    for key in [
        "ComponentConfig",
        "trapezoidal_fins",
        "oxidizer_tank",
        "port_diameter_m",
        "materials",
    ] {
        assert!(schema.contains(key), "{key}");
    }
}

/// A component of `mass_kg = 0` weighs nothing (OpenRocket's mass override of 0,
/// or a mass counted in another component) but stays a shape: the vehicle's
/// mass properties equal those without it, exactly; a negative mass is refused.
#[test]
fn a_massless_component_adds_no_mass() {
    let hack = "\n[[vehicle.components]]\nname = \"flare\"\nshape = \"transition\"\nposition_m = 2.5\n\
                length_m = 0.3\nfore_diameter_m = 0.2\naft_diameter_m = 0.3\nwall_m = 0.002\nmass_kg = 0.0\n";
    let without = vehicle_parts(&case(BODY).unwrap())
        .unwrap()
        .unwrap()
        .fixed_mass_properties()
        .unwrap();
    let with = vehicle_parts(&case(&format!("{BODY}{hack}")).unwrap())
        .unwrap()
        .unwrap()
        .fixed_mass_properties()
        .unwrap();
    assert_eq!(with.mass_kg, without.mass_kg);
    assert_eq!(with.cg_m, without.cg_m);
    assert_eq!(with.inertia_cg_kg_m2, without.inertia_cg_kg_m2);
    let e = err(&format!("{BODY}{}", hack.replace("mass_kg = 0.0", "mass_kg = -1.0")));
    assert!(e.starts_with("vehicle.components.flare.mass_kg = -1"), "{e}");
}

/// OpenRocket's Haack series with its parameter C: C = 0 is the von Karman
/// nose and C = 1/3 the LV-Haack, bit for bit (the same profile); C outside
/// 0..1/3 is a one-line error naming the key.
#[test]
fn haack_nose_spans_von_karman_to_lv_haack() {
    let nose = |shape: &str, c: &str| {
        format!(
            "\n[[vehicle.components]]\nname = \"nose\"\nshape = \"{shape}\"\nlength_m = 0.6\nouter_diameter_m = 0.2\n\
             wall_m = 0.003\nmaterial = \"fiberglass\"\n{c}"
        )
    };
    let mass = |text: String| {
        vehicle_parts(&case(&text).unwrap())
            .unwrap()
            .unwrap()
            .fixed_mass_properties()
            .unwrap()
    };
    let vk = mass(format!("{}{BODY}", nose("von_karman", "")));
    let lv = mass(format!("{}{BODY}", nose("lv_haack", "")));
    assert_eq!(mass(format!("{}{BODY}", nose("haack", ""))), vk);
    assert_eq!(mass(format!("{}{BODY}", nose("haack", "shape_parameter = 0.0\n"))), vk);
    assert_eq!(
        mass(format!(
            "{}{BODY}",
            nose("haack", &format!("shape_parameter = {}\n", 1.0 / 3.0))
        )),
        lv
    );
    let e = err(&format!("{}{BODY}", nose("haack", "shape_parameter = 0.5\n")));
    assert!(e.starts_with("vehicle.components.nose.shape_parameter = 0.5"), "{e}");
}
