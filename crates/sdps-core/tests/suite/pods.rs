//! Pod sets (`[[vehicle.pods]]`): the mass of the pods against a hand
//! composition of their copies (parallel axes), the aerodynamics of a vehicle
//! with pods against the main body's and one pod's own estimates (the sum
//! OpenRocket makes) and the closed-form wetted areas, and the keys' errors.

use std::f64::consts::PI;
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use sdps_core::aero::estimate::skin_friction;
use sdps_core::build::parts::vehicle_parts;
use sdps_core::build::{estimated_aerodynamics, flown_aerodynamics};
use sdps_core::case::Case;
use sdps_core::env::StandardAtmosphere;
use sdps_core::vehicle::MassProperties;

/// A 40 mm rocket (conical nose, tube, three fins) with a motor mass.
const MAIN: &str = r#"
name = "pods"
[launch]
latitude_deg = 45.0
longitude_deg = 0.0
elevation_m = 0.0
[launch.rail]
length_m = 1.0
elevation_deg = 85.0
azimuth_deg = 0.0
[vehicle]
reference_diameter_m = 0.04
[[vehicle.components]]
name = "nose"
shape = "conical"
length_m = 0.10
outer_diameter_m = 0.04
material = "polystyrene"
[[vehicle.components]]
name = "body"
shape = "tube"
position_m = 0.10
length_m = 0.40
outer_diameter_m = 0.04
wall_m = 0.001
material = "cardboard"
[[vehicle.components]]
name = "fins"
shape = "trapezoidal_fins"
position_m = 0.42
count = 3
root_chord_m = 0.08
tip_chord_m = 0.04
span_m = 0.04
sweep_m = 0.03
thickness_m = 0.003
material = "balsa"
[[vehicle.components]]
name = "motor"
shape = "point_mass"
position_m = 0.46
mass_kg = 0.02
[vehicle.materials]
polystyrene = 1050.0
balsa = 170.0
[motor]
kind = "constant_thrust"
thrust_n = 5.0
burn_time_s = 1.0
propellant_mass_kg = 0.005
propellant_cg_station_m = 0.46
"#;

/// Pod geometry: a conical nose at POD_X, a tube, three small fins.
const POD_X: f64 = 0.20;
const POD_NOSE_L: f64 = 0.05;
const POD_TUBE_L: f64 = 0.15;
const POD_D: f64 = 0.02;
const POD_WALL: f64 = 0.001;
const CARDBOARD: f64 = 680.0;
const POD_FIN: (f64, f64, f64, f64, f64) = (0.05, 0.02, 0.02, 0.02, 0.002); // cr, ct, s, sweep, t

/// One pod's components at `x0`, naming the set `pod` (none: on the axis).
fn pod_components(x0: f64, pod: Option<&str>) -> String {
    let pod = pod.map_or(String::new(), |p| format!("pod = \"{p}\"\n"));
    let (cr, ct, s, sweep, t) = POD_FIN;
    format!(
        r#"
[[vehicle.components]]
name = "pod_nose"
shape = "conical"
position_m = {x0}
length_m = {POD_NOSE_L}
outer_diameter_m = {POD_D}
material = "polystyrene"
{pod}
[[vehicle.components]]
name = "pod_tube"
shape = "tube"
position_m = {}
length_m = {POD_TUBE_L}
outer_diameter_m = {POD_D}
wall_m = {POD_WALL}
material = "cardboard"
{pod}
[[vehicle.components]]
name = "pod_fins"
shape = "trapezoidal_fins"
position_m = {}
count = 3
root_chord_m = {cr}
tip_chord_m = {ct}
span_m = {s}
sweep_m = {sweep}
thickness_m = {t}
body_diameter_m = {POD_D}
material = "balsa"
{pod}
"#,
        x0 + POD_NOSE_L,
        x0 + POD_NOSE_L + POD_TUBE_L - cr,
    )
}

fn case(text: &str) -> Case {
    Case::from_toml_str(text, Path::new(".")).unwrap()
}

fn with_pods(count: u32, radius: f64, angle_deg: f64) -> Case {
    case(&format!(
        "{MAIN}{}[[vehicle.pods]]\nname = \"side\"\ncount = {count}\nradial_offset_m = {radius}\nangle_deg = {angle_deg}\n",
        pod_components(POD_X, Some("side"))
    ))
}

fn dry(c: &Case) -> MassProperties {
    vehicle_parts(c).unwrap().unwrap().fixed_mass_properties().unwrap()
}

/// Inertia about the vehicle origin (nose tip) of mass properties given about their CG.
fn about_origin(p: &MassProperties) -> Matrix3<f64> {
    let r = p.cg_m;
    p.inertia_cg_kg_m2 + p.mass_kg * (Matrix3::identity() * r.dot(&r) - r * r.transpose())
}

/// The pods' tubes against the closed form of a thin-walled cylinder placed
/// by hand: m = rho pi (ro^2 - ri^2) L, Ixx = m (ro^2 + ri^2) / 2,
/// Iyy = Izz = m (3 (ro^2 + ri^2) + L^2) / 12 about its centre, each copy
/// at (x_c, r cos phi, r sin phi) with phi = 30 deg + 120 deg i (parallel
/// axes). The difference of the vehicle with and without the tubes is
/// compared about the nose tip (exact algebra; 1e-10 relative: float sums).
#[test]
fn pod_tubes_compose_as_the_closed_form_at_their_places() {
    let (count, radius, angle) = (3u32, 0.035, 30.0f64);
    let tube_only = |pod: bool| {
        let pods = if pod {
            format!(
                "[[vehicle.components]]\nname = \"pod_tube\"\nshape = \"tube\"\nposition_m = 0.25\nlength_m = {POD_TUBE_L}\n\
                 outer_diameter_m = {POD_D}\nwall_m = {POD_WALL}\nmaterial = \"cardboard\"\npod = \"side\"\n\
                 [[vehicle.pods]]\nname = \"side\"\ncount = {count}\nradial_offset_m = {radius}\nangle_deg = {angle}\n"
            )
        } else {
            String::new()
        };
        dry(&case(&format!("{MAIN}{pods}")))
    };
    let (with, without) = (tube_only(true), tube_only(false));
    let (ro, ri, l) = (POD_D / 2.0, POD_D / 2.0 - POD_WALL, POD_TUBE_L);
    let m = CARDBOARD * PI * (ro * ro - ri * ri) * l;
    let own = Matrix3::from_diagonal(&Vector3::new(
        m * (ro * ro + ri * ri) / 2.0,
        m * (3.0 * (ro * ro + ri * ri) + l * l) / 12.0,
        m * (3.0 * (ro * ro + ri * ri) + l * l) / 12.0,
    ));
    let mut hand = Matrix3::zeros();
    let mut first_moment = Vector3::zeros();
    for i in 0..count {
        let phi = (angle + 360.0 * i as f64 / count as f64).to_radians();
        // Body frame: x forward from the tip, so a station s is x = -s.
        let r = Vector3::new(-(0.25 + l / 2.0), radius * phi.cos(), radius * phi.sin());
        hand += own + m * (Matrix3::identity() * r.dot(&r) - r * r.transpose());
        first_moment += m * r;
    }
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(rel(with.mass_kg - without.mass_kg, count as f64 * m) < 1e-10);
    let moment = with.mass_kg * with.cg_m - without.mass_kg * without.cg_m;
    assert!((moment - first_moment).norm() < 1e-10 * first_moment.norm());
    let di = about_origin(&with) - about_origin(&without);
    assert!((di - hand).abs().max() < 1e-10 * hand.abs().max(), "{di} vs {hand}");
    // Three pods on a ring leave the CG on the axis (to rounding).
    assert!(
        with.cg_m.y.abs() < 1e-12 && with.cg_m.z.abs() < 1e-12,
        "{:?}",
        with.cg_m
    );
}

/// A pod set of nose, tube and fins (each with its own roll) is the same
/// vehicle as its copies written by hand as components with offsets
/// r (cos phi, sin phi) and roll phi: equal mass properties to 1e-12.
#[test]
fn a_pod_set_is_its_copies_written_by_hand() {
    let (count, radius, angle) = (2u32, 0.04, 90.0f64);
    let pods = dry(&with_pods(count, radius, angle));
    let mut text = MAIN.to_string();
    for i in 0..count {
        let phi = (angle + 360.0 * i as f64 / count as f64).to_radians();
        let (y, z) = (radius * phi.cos(), radius * phi.sin());
        let copy = pod_components(POD_X, None)
            .replace("name = \"pod_", &format!("name = \"copy{i}_"))
            .replace(
                "material =",
                &format!(
                    "offset_y_m = {y}\noffset_z_m = {z}\nroll_deg = {}\nmaterial =",
                    phi.to_degrees()
                ),
            );
        text.push_str(&copy);
    }
    let hand = dry(&case(&text));
    let rel = (pods.mass_kg - hand.mass_kg).abs() / hand.mass_kg;
    assert!(rel < 1e-12);
    assert!((pods.cg_m - hand.cg_m).norm() < 1e-12);
    assert!((pods.inertia_cg_kg_m2 - hand.inertia_cg_kg_m2).abs().max() < 1e-12 * hand.inertia_cg_kg_m2.abs().max());
}

/// The estimate of the vehicle with pods is the main body's plus each pod's,
/// computed separately (one pod alone on the axis, nose at its tip), as
/// OpenRocket sums the pods' components with no interference: the normal
/// force slope and its moment, the pressure and base drag and the roll
/// damping add exactly (1e-9: the same formulas, summed in another order);
/// the friction grows by the pods' closed-form wetted areas (cone lateral
/// area pi r sqrt(r^2 + L^2), cylinder 2 pi r L, fins 2 N S (1 + 2 t / MAC))
/// times the skin friction on the whole vehicle's Reynolds number and body
/// fineness (the pods lie inside the body's extent and are thinner, so both
/// are the main body's): 1e-6, the nose area's Simpson integral.
#[test]
fn pods_add_their_own_coefficients_to_the_main_bodys() {
    let n = 3.0;
    let est = estimated_aerodynamics(&with_pods(3, 0.035, 0.0)).unwrap();
    let main = estimated_aerodynamics(&case(MAIN)).unwrap();
    let alone = format!(
        "{}{}",
        MAIN.split("[[vehicle.components]]").next().unwrap(),
        pod_components(0.0, None)
    ) + "[vehicle.materials]\npolystyrene = 1050.0\nbalsa = 170.0\n[motor]\nkind = \"none\"\n";
    let pod = estimated_aerodynamics(&case(&alone)).unwrap();
    let air = StandardAtmosphere::standard().at(0.0).unwrap();
    let nu = air.viscosity_pa_s / air.density_kg_m3;
    let a_ref = PI * 0.02 * 0.02;
    for (i, mach) in [(3usize, 0.3), (8, 0.8), (18, 1.5)] {
        let (w, m, p) = (&est.points[i], &main.points[i], &pod.points[i]);
        assert_eq!((w.mach, m.mach, p.mach), (mach, mach, mach));
        let close = |a: f64, b: f64, what: &str| {
            assert!((a - b).abs() <= 1e-9 * b.abs().max(1e-6), "M {mach} {what}: {a} vs {b}")
        };
        let cna = m.cn_alpha_per_rad + n * p.cn_alpha_per_rad;
        close(w.cn_alpha_per_rad, cna, "CN_alpha");
        let cp = (m.cn_alpha_per_rad * m.cp_station_m + n * p.cn_alpha_per_rad * (p.cp_station_m + POD_X)) / cna;
        close(w.cp_station_m, cp, "CP");
        close(
            w.cn_alpha_fins_per_rad,
            m.cn_alpha_fins_per_rad + n * p.cn_alpha_fins_per_rad,
            "fins",
        );
        close(
            w.drag.nose_pressure,
            m.drag.nose_pressure + n * p.drag.nose_pressure,
            "nose pressure",
        );
        close(
            w.drag.fin_pressure,
            m.drag.fin_pressure + n * p.drag.fin_pressure,
            "fin pressure",
        );
        close(
            w.drag.base_power_off,
            m.drag.base_power_off + n * p.drag.base_power_off,
            "base off",
        );
        close(
            w.drag.base_power_on,
            m.drag.base_power_on + n * p.drag.base_power_off,
            "base on",
        );
        close(w.clp, m.clp + n * p.clp, "clp");
        // Friction: the pods' wetted areas on the main body's Cf and fineness.
        let r = POD_D / 2.0;
        let body_wet = PI * r * (r * r + POD_NOSE_L * POD_NOSE_L).sqrt() + 2.0 * PI * r * POD_TUBE_L;
        let (cr, ct, s, _, t) = POD_FIN;
        let mac = 2.0 / 3.0 * (cr + ct - cr * ct / (cr + ct));
        let fin_wet = (1.0 + 2.0 * t / mac) * 2.0 * 3.0 * (cr + ct) / 2.0 * s;
        let cf = skin_friction(mach * air.speed_of_sound_m_s * 0.5 / nu, mach, 60e-6, 0.5);
        let factor = 1.0 + 1.0 / (2.0 * 0.5 / 0.04);
        let expected = m.drag.friction + n * cf * (factor * body_wet + fin_wet) / a_ref;
        assert!(
            (w.drag.friction - expected).abs() < 1e-6 * expected,
            "M {mach} friction {} vs {expected}",
            w.drag.friction
        );
        // The shares still sum to the totals, the pods' components among them.
        let shares: f64 = w.components.iter().map(|c| c.cd_power_off).sum();
        close(shares, w.drag.power_off(), "shares");
        assert!(w.components.iter().any(|c| c.name == "pod_fins"));
    }
}

fn error(text: &str) -> String {
    let e = match Case::from_toml_str(text, Path::new(".")) {
        Ok(c) => vehicle_parts(&c).map(|_| ()).expect_err("expected an error"),
        Err(e) => e,
    };
    let text = e.to_string();
    assert!(!text.contains('\n'), "one line: {text}");
    text
}

/// Bad pod keys name the key, the value and what was expected.
#[test]
fn bad_pod_keys_are_named() {
    let pods = pod_components(POD_X, Some("side"));
    let e = error(&format!("{MAIN}{pods}"));
    assert!(e.contains("vehicle.components.pod_nose.pod = \"side\""), "{e}");
    let e = error(&format!(
        "{MAIN}{pods}[[vehicle.pods]]\nname = \"side\"\ncount = 0\nradial_offset_m = 0.03\n"
    ));
    assert!(e.contains("vehicle.pods.side.count = 0"), "{e}");
    let e = error(&format!(
        "{MAIN}{pods}[[vehicle.pods]]\nname = \"side\"\ncount = 2\nradial_offset_m = -0.03\n"
    ));
    assert!(e.contains("vehicle.pods.side.radial_offset_m"), "{e}");
    let twice = "[[vehicle.pods]]\nname = \"side\"\ncount = 2\nradial_offset_m = 0.03\n";
    let e = error(&format!("{MAIN}{pods}{twice}{twice}"));
    assert!(e.contains("vehicle.pods[1].name"), "{e}");
}

/// A single pod off the axis is flown with its forces on the axis (as
/// OpenRocket), and the flight's summary says so; a ring of three is not named.
#[test]
fn a_single_off_axis_pod_is_named_in_the_assumptions() {
    let named = |count: u32| {
        flown_aerodynamics(&with_pods(count, 0.035, 0.0))
            .unwrap()
            .assumptions
            .iter()
            .any(|a| a.starts_with("vehicle.pods.side: one pod"))
    };
    assert!(named(1));
    assert!(!named(3));
}
