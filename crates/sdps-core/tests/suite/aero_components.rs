//! The estimate by component: each component's share of CD and CN_alpha
//! sums to the totals (a conservation check over every kind of piece), a
//! `cd_override` replaces exactly that component's estimated friction,
//! pressure and base drag (OpenRocket's "override drag coefficient", on the
//! reference area), and a case's components reach the estimate under their
//! own names.

use std::path::Path;

use sdps_core::aero::estimate::{base_drag, mach_points, stagnation_drag};
use sdps_core::aero::{
    AeroGeometry, BodySection, FinProfile, FinSetGeometry, LaunchLugGeometry, MachPoint, NoseGeometry, NoseShape,
    PlanformKind, RailButtonGeometry, Reference, TubeFinSetGeometry,
};
use sdps_core::build::estimated_aerodynamics;
use sdps_core::case::Case;
use std::f64::consts::PI;

const R: f64 = 0.05;

fn section(length_m: f64, d0: f64, d1: Option<f64>) -> BodySection {
    BodySection {
        length_m,
        diameter_m: d0,
        aft_diameter_m: d1,
        roughness_m: None,
        cd_override: None,
        name: None,
    }
}

/// Every kind of piece: a nose, a tube with a step down to a narrower tube
/// and a boattail, trapezoidal and elliptical fins, tube fins, a lug, a button.
fn everything() -> AeroGeometry {
    let mut ellipse = FinSetGeometry::trapezoidal(3, 0.12, 0.0, 0.06, 0.0, 0.003, 1.0, FinProfile::Airfoil);
    ellipse.planform = PlanformKind::Elliptical;
    (ellipse.tip_chord_m, ellipse.sweep_m, ellipse.cant_deg) = (None, None, Some(2.0));
    AeroGeometry {
        nose: NoseGeometry {
            shape: NoseShape::Haack,
            shape_parameter: None,
            length_m: 0.4,
            diameter_m: 2.0 * R,
            roughness_m: Some(20e-6),
            cd_override: None,
            name: None,
        },
        body: vec![
            section(0.8, 2.0 * R, None),
            section(0.5, 1.6 * R, None),
            section(0.1, 1.6 * R, Some(1.2 * R)),
        ],
        fins: vec![
            FinSetGeometry::trapezoidal(4, 0.15, 0.08, 0.08, 0.06, 0.004, 1.55, FinProfile::Rounded),
            ellipse,
        ],
        tube_fins: vec![TubeFinSetGeometry {
            count: 6,
            length_m: 0.1,
            outer_diameter_m: 0.03,
            inner_diameter_m: 0.028,
            position_m: 1.5,
            roughness_m: None,
            cant_deg: None,
            cd_override: None,
            name: None,
        }],
        launch_lugs: vec![LaunchLugGeometry {
            length_m: 0.05,
            outer_diameter_m: 0.01,
            inner_diameter_m: 0.008,
            position_m: 0.6,
            roughness_m: None,
            cd_override: None,
            name: None,
        }],
        rail_buttons: vec![RailButtonGeometry {
            outer_diameter_m: 0.0097,
            inner_diameter_m: 0.008,
            height_m: 0.0097,
            base_height_m: 0.002,
            flange_height_m: 0.002,
            position_m: 1.1,
            cd_override: None,
            name: None,
        }],
        roughness_m: 60e-6,
        nozzle_exit_diameter_m: 0.03,
    }
}

fn reference() -> Reference {
    Reference {
        area_m2: PI * R * R,
        diameter_m: 2.0 * R,
        cg_station_m: 0.9,
    }
}

const MACH: [f64; 6] = [0.0, 0.3, 0.95, 1.2, 2.0, 4.0];

fn points(g: &AeroGeometry) -> Vec<MachPoint> {
    mach_points(g, &reference(), &MACH, 0.0).unwrap()
}

/// The shares of every component add up to the total CD (power off) and
/// CN_alpha at every Mach number: each estimated term is booked once, to
/// one component. 1e-12 relative: the same terms summed in another order.
#[test]
fn component_shares_sum_to_the_totals() {
    for p in points(&everything()) {
        let names: Vec<&str> = p.components.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "nose",
                "body[0]",
                "body[1]",
                "body[2]",
                "fins[0]",
                "fins[1]",
                "tube_fins[0]",
                "launch_lugs[0]",
                "rail_buttons[0]"
            ]
        );
        let cd: f64 = p.components.iter().map(|c| c.cd_power_off).sum();
        let cna: f64 = p.components.iter().map(|c| c.cn_alpha_per_rad).sum();
        assert!(
            (cd - p.drag.power_off()).abs() < 1e-12 * p.drag.power_off(),
            "Mach {}: {cd} vs {}",
            p.mach,
            p.drag.power_off()
        );
        assert!((cna - p.cn_alpha_per_rad).abs() < 1e-12 * p.cn_alpha_per_rad);
        // Cylinders, lugs and buttons carry no normal force at small angles.
        for name in ["body[0]", "body[1]", "launch_lugs[0]", "rail_buttons[0]"] {
            assert_eq!(
                p.components.iter().find(|c| c.name == name).unwrap().cn_alpha_per_rad,
                0.0
            );
        }
        assert!(p.cl_forcing > 0.0, "the canted elliptical fins roll the vehicle");
    }
}

/// The step from the 100 mm to the 80 mm tube is a base of area
/// pi (R^2 - (0.8 R)^2) booked to the fore tube, motor on or off
/// (OpenRocket's base drag of a radius decrease), 1e-12.
#[test]
fn a_step_down_is_base_drag_of_the_fore_section() {
    let with = points(&everything());
    let mut smooth = everything();
    smooth.body[1] = section(0.5, 2.0 * R, Some(1.6 * R)); // a gentle taper instead of the step
    for p in &with {
        let step = base_drag(p.mach) * PI * (R * R - (0.8 * R).powi(2)) / reference().area_m2;
        let tube = p.components.iter().find(|c| c.name == "body[0]").unwrap();
        let friction_only = mach_points(&smooth, &reference(), &[p.mach], 0.0).unwrap().remove(0);
        let tube0 = friction_only.components.iter().find(|c| c.name == "body[0]").unwrap();
        // The first tube is the same in both; only the step's base drag differs.
        assert!(
            (tube.cd_power_off - tube0.cd_power_off - step).abs() < 1e-12,
            "Mach {}",
            p.mach
        );
        assert!(
            (p.drag.power_on() - p.drag.power_off() - (friction_only.drag.power_on() - friction_only.drag.power_off()))
                .abs()
                < 1e-12
        );
    }
    // And a step up is a blunt face: stagnation drag on the area increase.
    let mut up = everything();
    up.body[1] = section(0.5, 2.4 * R, None);
    let p = mach_points(&up, &reference(), &[0.5], 0.0).unwrap().remove(0);
    let mut flush = up.clone();
    flush.body[0].diameter_m = 2.4 * R;
    let q = mach_points(&flush, &reference(), &[0.5], 0.0).unwrap().remove(0);
    let face = stagnation_drag(0.5) * PI * ((1.2 * R).powi(2) - R * R) / reference().area_m2;
    let share = |p: &MachPoint| p.components.iter().find(|c| c.name == "body[1]").unwrap().cd_power_off;
    assert!((share(&p) - share(&q) - face).abs() < 1e-12);
}

/// A `cd_override` on a component replaces its share and nothing else: the
/// total becomes total - share + override, the other shares and every
/// normal-force term are unchanged (1e-12), and `drag.overridden` holds it.
/// Overriding the last section also removes its base drag, powered or not.
#[test]
fn an_override_replaces_exactly_its_components_drag() {
    let base = points(&everything());
    type Setter = fn(&mut AeroGeometry, f64);
    let cases: [(&str, Setter); 5] = [
        ("nose", |g, cd| g.nose.cd_override = Some(cd)),
        ("body[2]", |g, cd| g.body[2].cd_override = Some(cd)),
        ("fins[0]", |g, cd| g.fins[0].cd_override = Some(cd)),
        ("tube_fins[0]", |g, cd| g.tube_fins[0].cd_override = Some(cd)),
        ("launch_lugs[0]", |g, cd| g.launch_lugs[0].cd_override = Some(cd)),
    ];
    for (name, set) in cases {
        let mut g = everything();
        set(&mut g, 0.123);
        for (p, q) in base.iter().zip(points(&g)) {
            let share = |p: &MachPoint, n: &str| p.components.iter().find(|c| c.name == n).unwrap().cd_power_off;
            // Overriding a body piece (the nose, a section) also leaves it out of the fineness
            // ratio of the body-friction factor 1 + 1/(2 f_B), as OpenRocket's BarrowmanCalculator
            // does: the other body pieces' friction then moves; fins, tubes and lugs never do.
            let body_piece = |n: &str| n == "nose" || n.starts_with("body");
            if !body_piece(name) {
                let want = p.drag.power_off() - share(p, name) + 0.123;
                assert!((q.drag.power_off() - want).abs() < 1e-12, "{name} at Mach {}", p.mach);
            }
            let sum: f64 = q.components.iter().map(|c| c.cd_power_off).sum();
            assert!((q.drag.power_off() - sum).abs() < 1e-12);
            assert_eq!(share(&q, name), 0.123);
            assert_eq!(q.drag.overridden, 0.123);
            for c in &p.components {
                if c.name != name && !(body_piece(name) && body_piece(&c.name)) {
                    assert!((share(&q, &c.name) - c.cd_power_off).abs() < 1e-15, "{} moved", c.name);
                }
            }
            assert_eq!(
                (q.cn_alpha_per_rad, q.cp_station_m, q.clp),
                (p.cn_alpha_per_rad, p.cp_station_m, p.clp)
            );
            if name == "body[2]" {
                // Only the step's base drag (the fore tube's) is left, powered or not.
                let step = base_drag(p.mach) * (1.0 - 0.8f64.powi(2));
                assert!((q.drag.base_power_off - step).abs() < 1e-15 && (q.drag.base_power_on - step).abs() < 1e-15);
            }
        }
    }
}

const CASE: &str = r#"
name = "components"
[launch]
latitude_deg = 0.0
longitude_deg = 0.0
[launch.rail]
length_m = 5.0
elevation_deg = 85.0
[vehicle]
reference_diameter_m = 0.1
[[vehicle.components]]
name = "nose"
shape = "von_karman"
length_m = 0.4
outer_diameter_m = 0.1
wall_m = 0.002
material = "fiberglass"
[[vehicle.components]]
name = "airframe"
shape = "tube"
position_m = 0.4
length_m = 1.2
outer_diameter_m = 0.1
wall_m = 0.002
material = "fiberglass"
[[vehicle.components]]
name = "base hack"
shape = "transition"
position_m = 1.6
length_m = 0.3
fore_diameter_m = 0.0001
aft_diameter_m = 0.1
wall_m = 0.00004
mass_kg = 0.001
cd_override = 0.0
[[vehicle.components]]
name = "fins"
shape = "freeform_fins"
position_m = 1.4
count = 3
points_m = [[0, 0], [0.08, 0.1], [0.16, 0.1], [0.2, 0]]
thickness_m = 0.004
cant_deg = 1.0
fillet_radius_m = 0.006
material = "plywood"
[[vehicle.components]]
name = "lug"
shape = "launch_lug"
position_m = 0.9
length_m = 0.05
outer_diameter_m = 0.01
inner_diameter_m = 0.008
material = "cardboard"
"#;

/// A case's components reach the estimate under their names; the flared
/// "base hack" transition with cd_override = 0 (OpenRocket's "Base drag hack"
/// example) adds nothing itself, and the airframe ends in a step down to the
/// transition's 0.1 mm fore end: the airframe's share gains the base drag of
/// pi (R^2 - r^2), 1e-12.
#[test]
fn case_components_reach_the_estimate_by_name() {
    let case = Case::from_toml_str(CASE, Path::new(".")).unwrap();
    let est = estimated_aerodynamics(&case).unwrap();
    for p in &est.points {
        let names: Vec<&str> = p.components.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["nose", "airframe", "base hack", "fins", "lug"]);
        let share = |n: &str| p.components.iter().find(|c| c.name == n).unwrap().cd_power_off;
        assert_eq!(share("base hack"), 0.0);
        let r = 0.05;
        let step = base_drag(p.mach) * PI * (r * r - 0.00005f64.powi(2)) / (PI * r * r);
        assert!(
            share("airframe") > step && share("airframe") < step + 0.5,
            "Mach {}",
            p.mach
        );
        assert!(share("lug") > 0.0 && p.cl_forcing > 0.0);
        let cd: f64 = p.components.iter().map(|c| c.cd_power_off).sum();
        assert!((cd - p.drag.power_off()).abs() < 1e-12 * p.drag.power_off());
    }
}

/// Parts inside the body leave its outer shape alone, also where they stand
/// out of its aft end (a motor tube with overhang, as in OpenRocket's designs):
/// the estimate equals the one without them to 1e-12. Without this rule the
/// tube's 15 mm radius would become a last body section of 10 mm and its base,
/// cutting the base drag of the 50 mm airframe by 90 % (as it did for imported
/// designs).
#[test]
fn inner_parts_standing_out_of_the_aft_end_are_not_the_outer_body() {
    // The case above without its flared base transition: the airframe ends at 1.6 m.
    let (head, rest) = CASE.split_once("[[vehicle.components]]\nname = \"base hack\"").unwrap();
    let no_hack = format!("{head}{}", &rest[rest.find("[[vehicle.components]]").unwrap()..]);
    let motor_tube = "\n[[vehicle.components]]\nname = \"motor tube\"\nshape = \"tube\"\nposition_m = 1.3\n\
                      length_m = 0.31\nouter_diameter_m = 0.03\nwall_m = 0.001\nmaterial = \"cardboard\"\n";
    let plain = estimated_aerodynamics(&Case::from_toml_str(&no_hack, Path::new(".")).unwrap()).unwrap();
    let with_tube =
        estimated_aerodynamics(&Case::from_toml_str(&format!("{no_hack}{motor_tube}"), Path::new(".")).unwrap())
            .unwrap();
    // And with the flared base transition: a motor tube reaching into its narrow fore end
    // (OpenRocket's "base drag hack" design) is still inside the body.
    let hack_tube = motor_tube.replace("position_m = 1.3", "position_m = 1.5");
    let hack = estimated_aerodynamics(&Case::from_toml_str(CASE, Path::new(".")).unwrap()).unwrap();
    let hack_with_tube =
        estimated_aerodynamics(&Case::from_toml_str(&format!("{CASE}{hack_tube}"), Path::new(".")).unwrap()).unwrap();
    for (a, b) in plain
        .points
        .iter()
        .zip(&with_tube.points)
        .chain(hack.points.iter().zip(&hack_with_tube.points))
    {
        assert!((a.drag.power_off() - b.drag.power_off()).abs() <= 1e-12 * a.drag.power_off());
        assert!((a.cp_station_m - b.cp_station_m).abs() <= 1e-12 * a.cp_station_m);
    }
}
