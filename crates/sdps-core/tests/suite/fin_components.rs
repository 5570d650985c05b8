//! The fin, fillet and launch-guide components: their mass properties
//! against closed forms (the half ellipse's moments, the tube and cylinder
//! formulas with the parallel-axis theorem, OpenRocket's fillet volume), the
//! free-form polygon against the trapezoid it describes and the ellipse it
//! approaches, and the case keys' one-line errors.

use std::f64::consts::PI;
use std::path::Path;

use nalgebra::Vector3;
use sdps_core::build::parts::vehicle_parts;
use sdps_core::case::Case;
use sdps_core::vehicle::{
    Fill, FilletSection, FinPlanform, FinSet, LaunchLug, MassModel, MassProperties, PlanarFinSet, RailButton,
    TrapezoidalFin, TubeFinSet,
};

const RHO: f64 = 1200.0;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn planar(planform: FinPlanform, count: u32, rb: f64) -> PlanarFinSet {
    PlanarFinSet {
        planform,
        count,
        thickness_m: 0.003,
        body_radius_m: rb,
        roll_offset_rad: 0.0,
        fillet_radius_m: 0.0,
        relative_volume: 1.0,
        fill: Fill::density(RHO),
    }
}

fn mp(m: &impl MassModel) -> MassProperties {
    m.mass_properties("vehicle.components.fins").unwrap()
}

/// A free-form set given the trapezoid's four points weighs and balances as
/// the trapezoidal FinSet: both integrate the same plate exactly (1e-12).
#[test]
fn free_form_of_a_trapezoid_has_the_trapezoids_mass_properties() {
    let (cr, ct, s, xt, t, rb) = (0.30, 0.12, 0.15, 0.20, 0.003, 0.08);
    let old = mp(&FinSet::new(
        TrapezoidalFin::new(cr, ct, s, xt, t, rb, Fill::density(RHO)),
        3,
        0.0,
    ));
    let points = vec![[0.0, 0.0], [xt, s], [xt + ct, s], [cr, 0.0]];
    let new = mp(&planar(FinPlanform::FreeForm { points_m: points }, 3, rb));
    assert!(rel(new.mass_kg, old.mass_kg) < 1e-12);
    assert!((new.cg_m - old.cg_m).norm() < 1e-12);
    assert!((new.inertia_cg_kg_m2 - old.inertia_cg_kg_m2).abs().max() < 1e-12 * old.inertia_cg_kg_m2.abs().max());
    // And the trapezoidal planform of a PlanarFinSet is the old FinSet, bit for bit.
    let same = mp(&planar(
        FinPlanform::Trapezoidal {
            root_chord_m: cr,
            tip_chord_m: ct,
            span_m: s,
            sweep_m: xt,
        },
        3,
        rb,
    ));
    assert_eq!(same, old);
}

/// One elliptical fin (a half ellipse of semi-axes c_r/2 and s on the root):
/// mass rho t pi c_r s / 4, CG c_r/2 aft of the root leading edge and
/// 4 s / (3 pi) above the root (the half ellipse's centroid). Its inertia is
/// checked against a free-form polygon of 4000 points on the ellipse: the
/// inscribed polygon's moments approach the ellipse's as (pi/n)^2, ~1e-7 at
/// this n, so 1e-6 is asserted.
#[test]
fn elliptical_fin_mass_properties() {
    let (cr, s, rb, t) = (0.2, 0.1, 0.05, 0.003);
    let e = mp(&planar(
        FinPlanform::Elliptical {
            root_chord_m: cr,
            span_m: s,
        },
        1,
        rb,
    ));
    assert!(rel(e.mass_kg, RHO * t * PI * cr * s / 4.0) < 1e-12);
    assert!(rel(-e.cg_m.x, cr / 2.0) < 1e-12);
    assert!(rel(e.cg_m.y, rb + 4.0 * s / (3.0 * PI)) < 1e-12);
    let n = 4000;
    let points: Vec<[f64; 2]> = (0..=n)
        .map(|i| {
            let a = PI * i as f64 / n as f64;
            let p = [cr * (1.0 - a.cos()) / 2.0, s * a.sin()];
            if i == n {
                [cr, 0.0]
            } else {
                p
            }
        })
        .collect();
    let poly = mp(&planar(FinPlanform::FreeForm { points_m: points }, 1, rb));
    assert!(rel(poly.mass_kg, e.mass_kg) < 1e-6);
    assert!((poly.cg_m - e.cg_m).norm() < 1e-6 * cr);
    let (a, b) = (poly.inertia_cg_kg_m2, e.inertia_cg_kg_m2);
    assert!((a - b).abs().max() < 1e-6 * b.abs().max(), "{a} vs {b}");
}

/// OpenRocket's fillet volume (FinSet.getFilletVolume): for each fin,
/// 2 L (tan(theta_o) r^2/2 - theta_o r^2/2 - theta_i R^2/2), theta_i =
/// asin(r/(r + R)), theta_o = acos(r/(r + R)), to 1e-12; its centroid
/// against a 4000 x 4000 midpoint count of the region (outside the body
/// circle and the fillet circle, inside the triangle): the boundary cells
/// limit that to ~1e-3 relative, asserted at 2e-3.
#[test]
fn fillet_volume_and_centroid() {
    let (rf, rb, cr) = (0.01, 0.05, 0.2);
    let f = planar(
        FinPlanform::Trapezoidal {
            root_chord_m: cr,
            tip_chord_m: 0.1,
            span_m: 0.1,
            sweep_m: 0.05,
        },
        4,
        rb,
    );
    let f = PlanarFinSet {
        fillet_radius_m: rf,
        ..f
    };
    let total = rf + rb;
    let (ti, to) = ((rf / total).asin(), (rf / total).acos());
    let or = 2.0 * cr * (to.tan() * rf * rf / 2.0 - to * rf * rf / 2.0 - ti * rb * rb / 2.0);
    assert!(
        rel(f.fillet_volume_m3(), or) < 1e-12,
        "{} vs {or}",
        f.fillet_volume_m3()
    );
    let sec = FilletSection::new(rf, rb);
    let yc = (total * total - rf * rf).sqrt();
    let n = 4000;
    let (mut a, mut my, mut mz) = (0.0, 0.0, 0.0);
    // The region reaches down to y = R cos(theta_i) at the tangent point of the circles.
    let y0 = rb * ti.cos();
    let (hy, hz) = ((yc - y0) / n as f64, rf / n as f64);
    for i in 0..n {
        let y = y0 + (i as f64 + 0.5) * hy;
        for j in 0..n {
            let z = (j as f64 + 0.5) * hz;
            let outside_body = y * y + z * z >= rb * rb;
            let outside_fillet = (y - yc).powi(2) + (z - rf).powi(2) >= rf * rf;
            let below_axis_line = z <= y * rf / yc; // inside the triangle (axis, P, C)
            if outside_body && outside_fillet && below_axis_line {
                a += hy * hz;
                my += y * hy * hz;
                mz += z * hy * hz;
            }
        }
    }
    assert!(rel(sec.area_m2, a) < 2e-3, "{} vs {a}", sec.area_m2);
    assert!(rel(sec.radial_m, my / a) < 2e-3);
    assert!(rel(sec.lateral_m, mz / a) < 2e-3, "{} vs {}", sec.lateral_m, mz / a);
    // The set's mass: the plates and the fillets of the fins' density.
    let plate = 0.1 * (cr + 0.1) / 2.0 * 0.003;
    assert!(rel(mp(&f).mass_kg, 4.0 * RHO * (plate + or)) < 1e-12);
}

/// Tube fins: N tubes at radius R = r_b + r_o: mass N rho pi (r_o^2 - r_i^2) L,
/// CG on the axis at L/2, Ixx = N m ((r_o^2 + r_i^2)/2 + R^2) (own axis plus
/// parallel axis); for N >= 3 Iyy = Izz (1e-12).
#[test]
fn tube_fin_set_mass_properties() {
    let (l, ro, ri, rb, n) = (0.08, 0.0125, 0.0121, 0.0125, 6u32);
    let set = TubeFinSet {
        length_m: l,
        outer_radius_m: ro,
        inner_radius_m: ri,
        body_radius_m: rb,
        count: n,
        roll_offset_rad: 0.3,
        fill: Fill::density(RHO),
    };
    let p = mp(&set);
    let m1 = RHO * PI * (ro * ro - ri * ri) * l;
    let r = rb + ro;
    assert!(rel(p.mass_kg, n as f64 * m1) < 1e-12);
    assert!((p.cg_m - Vector3::new(-l / 2.0, 0.0, 0.0)).norm() < 1e-12);
    let i = p.inertia_cg_kg_m2;
    assert!(rel(i[(0, 0)], n as f64 * m1 * ((ro * ro + ri * ri) / 2.0 + r * r)) < 1e-12);
    assert!(rel(i[(1, 1)], i[(2, 2)]) < 1e-12);
}

/// A launch lug is a tube at R = r_b + r_o in its radial direction; a rail
/// button three stacked cylinders (base, waist, flange) standing on the body.
/// Masses and CGs by hand, 1e-12.
#[test]
fn lug_and_button_mass_properties() {
    let lug = LaunchLug {
        length_m: 0.035,
        outer_radius_m: 0.0035,
        inner_radius_m: 0.0025,
        body_radius_m: 0.0125,
        direction_rad: 19f64.to_radians(),
        fill: Fill::density(680.0),
    };
    let p = mp(&lug);
    let r = 0.0125 + 0.0035;
    assert!(rel(p.mass_kg, 680.0 * PI * (0.0035f64.powi(2) - 0.0025f64.powi(2)) * 0.035) < 1e-12);
    let want = Vector3::new(-0.0175, r * 19f64.to_radians().cos(), r * 19f64.to_radians().sin());
    assert!((p.cg_m - want).norm() < 1e-12);
    let b = RailButton {
        outer_diameter_m: 0.0097,
        inner_diameter_m: 0.008,
        height_m: 0.0097,
        base_height_m: 0.002,
        flange_height_m: 0.002,
        body_radius_m: 0.05,
        direction_rad: PI / 2.0,
        fill: Fill::density(1420.0),
    };
    let q = mp(&b);
    let (ro, ri, hb, hi, hf) = (0.00485, 0.004, 0.002, 0.0057, 0.002);
    let (m0, m1, m2) = (PI * ro * ro * hb, PI * ri * ri * hi, PI * ro * ro * hf);
    let mass = 1420.0 * (m0 + m1 + m2);
    let h = (m0 * hb / 2.0 + m1 * (hb + hi / 2.0) + m2 * (hb + hi + hf / 2.0)) / (m0 + m1 + m2);
    assert!(rel(q.mass_kg, mass) < 1e-12);
    // Direction +z (pi/2): the button stands on the body's +z side.
    assert!((q.cg_m - Vector3::new(0.0, 0.0, 0.05 + h)).norm() < 1e-12);
}

const HEAD: &str = r#"
name = "fins"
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
shape = "tangent_ogive"
length_m = 0.4
outer_diameter_m = 0.1
wall_m = 0.002
material = "fiberglass"
[[vehicle.components]]
name = "body"
shape = "tube"
position_m = 0.4
length_m = 1.2
outer_diameter_m = 0.1
wall_m = 0.002
material = "fiberglass"
"#;

fn case(extra: &str) -> sdps_core::SdpsResult<Case> {
    Case::from_toml_str(&format!("{HEAD}{extra}"), Path::new("."))
}

fn err(extra: &str) -> String {
    let e = match case(extra) {
        Ok(c) => vehicle_parts(&c).map(|_| ()).expect_err("expected an error"),
        Err(e) => e,
    };
    let text = e.to_string();
    assert!(!text.contains('\n'), "one line: {text}");
    text
}

/// Every new key is checked under its own name, in one line.
#[test]
fn bad_fin_and_guide_keys_are_named() {
    let fins = |body: &str| {
        format!("[[vehicle.components]]\nname = \"fins\"\nposition_m = 1.4\nmaterial = \"plywood\"\n{body}\n")
    };
    let e = err(&fins(
        "shape = \"freeform_fins\"\ncount = 3\nthickness_m = 0.003\npoints_m = [[0, 0], [0.1, -0.1], [0.2, 0]]",
    ));
    assert!(e.contains("vehicle.components.fins.points_m[1] = [0.1, -0.1]"), "{e}");
    let e = err(&fins(
        "shape = \"elliptical_fins\"\ncount = 3\nthickness_m = 0.003\nroot_chord_m = 0.2\nspan_m = 0.1\ncant_deg = 20",
    ));
    assert!(e.contains("vehicle.components.fins.cant_deg = 20"), "{e}");
    let e = err(&fins(
        "shape = \"elliptical_fins\"\ncount = 3\nthickness_m = 0.003\nroot_chord_m = 0.2\nspan_m = 0.1\ntip_chord_m = 0.1",
    ));
    assert!(
        e.contains("vehicle.components.fins.tip_chord_m: not used by shape = \"elliptical_fins\""),
        "{e}"
    );
    let e = err(&fins(
        "shape = \"tube_fins\"\ncount = 6\nlength_m = 0.1\nouter_diameter_m = 0.03\nfillet_radius_m = 0.003",
    ));
    assert!(
        e.contains("vehicle.components.fins.fillet_radius_m: not used by shape = \"tube_fins\""),
        "{e}"
    );
    let e = err(&fins(
        "shape = \"tube_fins\"\ncount = 6\nlength_m = 0.1\nouter_diameter_m = 0.03",
    ));
    assert!(
        e.contains("vehicle.components.fins: missing: a tube fin needs wall_m or inner_diameter_m"),
        "{e}"
    );
    let e = err(&fins(
        "shape = \"trapezoidal_fins\"\ncount = 3\nroot_chord_m = 0.2\ntip_chord_m = 0.1\nspan_m = 0.1\nsweep_m = 0.05\nthickness_m = 0.003\ncd_override = -0.1",
    ));
    assert!(e.contains("vehicle.components.fins.cd_override = -0.1"), "{e}");
    let button = |body: &str| {
        format!("[[vehicle.components]]\nname = \"button\"\nshape = \"rail_button\"\nposition_m = 1.0\nmaterial = \"delrin\"\n{body}\n")
    };
    let e = err(&button(
        "outer_diameter_m = 0.0097\ninner_diameter_m = 0.008\nheight_m = 0.004\nbase_height_m = 0.002\nflange_height_m = 0.002",
    ));
    assert!(e.contains("vehicle.components.button.height_m = 0.004"), "{e}");
    let e = err(&button(
        "outer_diameter_m = 0.0097\ninner_diameter_m = 0.01\nheight_m = 0.0097\nflange_height_m = 0.002",
    ));
    assert!(e.contains("vehicle.components.button.inner_diameter_m = 0.01"), "{e}");
}

/// The new shapes convert and weigh what their parts weigh; the guides'
/// stations come out fore to aft; an airfoil cross-section weighs 0.85 of
/// a square one (OpenRocket's relative volumes).
#[test]
fn components_convert_and_give_the_rail_guides() {
    let extra = r#"
[[vehicle.components]]
name = "fins"
shape = "elliptical_fins"
position_m = 1.4
count = 4
root_chord_m = 0.2
span_m = 0.1
thickness_m = 0.003
fillet_radius_m = 0.005
cant_deg = 1.5
cross_section = "airfoil"
density_kg_m3 = 600.0
[[vehicle.components]]
name = "aft button"
shape = "rail_button"
position_m = 1.5
outer_diameter_m = 0.0097
inner_diameter_m = 0.008
height_m = 0.0097
base_height_m = 0.002
flange_height_m = 0.002
radial_direction_deg = 90.0
density_kg_m3 = 1420.0
[[vehicle.components]]
name = "lug"
shape = "launch_lug"
position_m = 0.8
length_m = 0.05
outer_diameter_m = 0.008
wall_m = 0.0005
radial_direction_deg = 90.0
density_kg_m3 = 680.0
"#;
    let c = case(extra).unwrap();
    let parts = vehicle_parts(&c).unwrap().unwrap();
    let guides = parts.rail_guides();
    assert_eq!(
        guides.iter().map(|g| g.name.as_str()).collect::<Vec<_>>(),
        ["lug", "aft button"]
    );
    assert!((guides[0].fore_station_m - 0.8).abs() < 1e-15 && (guides[0].aft_station_m - 0.85).abs() < 1e-15);
    assert!((guides[1].fore_station_m - (1.5 - 0.004)).abs() < 1e-15);
    assert!((guides[1].direction_rad - PI / 2.0).abs() < 1e-15);
    let budget = parts.fixed_vehicle().budget().unwrap();
    let fins = budget.lines.iter().find(|l| l.name == "fins").unwrap();
    let plate = PI * 0.2 * 0.1 / 4.0 * 0.003;
    let fillet = 2.0 * FilletSection::new(0.005, 0.05).area_m2 * 0.2;
    assert!(rel(fins.mass_kg, 4.0 * 600.0 * (0.85 * plate + fillet)) < 1e-12);
}
