//! Launch lugs and rail buttons in the estimate: their drag against
//! OpenRocket's formulas by hand (TubeCalc with the Swamee-Jain friction
//! factor; RailButtonCalc with its boundary layer and the Gowen-Perkins
//! cylinder drag), and against OpenRocket's stored pressure drag of "A simple
//! model rocket", whose launch lug is most of it.

use sdps_core::aero::estimate::{base_drag, mach_points, stagnation_drag};
use sdps_core::aero::{
    AeroGeometry, BodySection, FinProfile, FinSetGeometry, LaunchLugGeometry, MachPoint, NoseGeometry, NoseShape,
    RailButtonGeometry, Reference,
};
use sdps_core::env::StandardAtmosphere;
use std::f64::consts::PI;

const R: f64 = 0.0125;

/// OpenRocket's "A simple model rocket" (examples of OpenRocket 24.12): a
/// 0.1 m tangent ogive, a 0.3 m tube of 25 mm, three rounded fins (root and
/// tip 50.8 mm, sweep 25.4 mm, span 30 mm, 2 mm thick) at the aft end, and a
/// launch lug of 7 mm outer, 5 mm inner diameter and 35 mm.
fn simple_rocket(lug: bool) -> AeroGeometry {
    AeroGeometry {
        nose: NoseGeometry {
            shape: NoseShape::TangentOgive,
            shape_parameter: None,
            length_m: 0.1,
            diameter_m: 2.0 * R,
            roughness_m: None,
            cd_override: None,
            name: None,
        },
        body: vec![BodySection {
            length_m: 0.3,
            diameter_m: 2.0 * R,
            aft_diameter_m: None,
            roughness_m: None,
            cd_override: None,
            name: None,
        }],
        fins: vec![FinSetGeometry::trapezoidal(
            3,
            0.0508,
            0.0508,
            0.03,
            0.0254,
            0.002,
            0.4 - 0.0508,
            FinProfile::Rounded,
        )],
        tube_fins: vec![],
        launch_lugs: if lug {
            vec![LaunchLugGeometry {
                length_m: 0.035,
                outer_diameter_m: 0.007,
                inner_diameter_m: 0.005,
                position_m: 0.2325,
                roughness_m: None,
                cd_override: None,
                name: Some("lug".into()),
            }]
        } else {
            vec![]
        },
        rail_buttons: vec![],
        roughness_m: 60e-6,
        nozzle_exit_diameter_m: 0.0,
    }
}

fn reference() -> Reference {
    Reference {
        area_m2: PI * R * R,
        diameter_m: 2.0 * R,
        cg_station_m: 0.25,
    }
}

fn points(g: &AeroGeometry, mach: &[f64]) -> Vec<MachPoint> {
    mach_points(g, &reference(), mach, 0.0).unwrap()
}

/// The lug by hand (OpenRocket's TubeCalc): bore Reynolds number V D / nu,
/// Swamee-Jain f = 0.25 / log10(eps/(3.7 D) + 5.74/Re^0.9)^2, CD = [f L/D
/// A_bore + 0.7 (CD_stag + CD_base) A_annulus] / A_ref. At Mach 0.2 at sea
/// level: Re = 23,296, f = 0.04315, CD = 0.03852. 1e-12 against the same
/// formula; the number to its printed digits.
#[test]
fn launch_lug_drag_is_openrockets_tube_drag() {
    let air = StandardAtmosphere::standard().at_unchecked(0.0);
    let nu = air.viscosity_pa_s / air.density_kg_m3;
    for mach in [0.1, 0.2, 0.6] {
        let with = points(&simple_rocket(true), &[mach]).remove(0);
        let without = points(&simple_rocket(false), &[mach]).remove(0);
        let (ro, ri, l) = (0.0035, 0.0025, 0.035);
        let d = 2.0 * ri;
        let re = mach * air.speed_of_sound_m_s * d / nu;
        let f = 0.25 / (60e-6 / (3.7 * d) + 5.74 / re.powf(0.9)).log10().powi(2);
        let want = (f * l / d * PI * ri * ri
            + 0.7 * (stagnation_drag(mach) + base_drag(mach)) * PI * (ro * ro - ri * ri))
            / reference().area_m2;
        assert!(
            (with.drag.protuberance - want).abs() < 1e-12 * want,
            "{} vs {want}",
            with.drag.protuberance
        );
        if mach == 0.2 {
            assert!((want - 0.03852).abs() < 5e-6, "{want}");
        }
        // The lug adds exactly its term: no normal force, no friction (as OpenRocket).
        assert!((with.drag.power_off() - without.drag.power_off() - want).abs() < 1e-12);
        assert_eq!(with.cn_alpha_per_rad, without.cn_alpha_per_rad);
        let share = with.components.iter().find(|c| c.name == "lug").unwrap();
        assert!((share.cd_power_off - want).abs() < 1e-15 && share.cn_alpha_per_rad == 0.0);
    }
}

/// OpenRocket's stored pressure drag of "A simple model rocket" (simulation 3
/// of its example file, columns "Mach number" and "Pressure drag
/// coefficient", printed to 3 decimals) is the fins' leading and trailing
/// edges (its FinSetCalc puts the rounded trailing edge's half base drag
/// there) plus the lug. Ours is 0.0011 to 0.0015 lower at all four points
/// (about 2 % of the pressure drag: a constant offset this test does not
/// explain, three times the printed rounding of 0.0005); 0.002 is asserted.
/// Without the lug it misses by ~0.039, the lug's whole share.
#[test]
fn pressure_drag_matches_openrockets_with_the_lug() {
    let mach = [0.131, 0.195, 0.259, 0.28];
    let openrocket = [0.064, 0.066, 0.070, 0.071];
    let with = points(&simple_rocket(true), &mach);
    let without = points(&simple_rocket(false), &mach);
    for i in 0..mach.len() {
        let ours = |p: &MachPoint| p.drag.nose_pressure + p.drag.fin_pressure + p.drag.protuberance;
        assert!(
            (ours(&with[i]) - openrocket[i]).abs() < 2e-3,
            "Mach {}: {} vs {}",
            mach[i],
            ours(&with[i]),
            openrocket[i]
        );
        assert!(openrocket[i] - ours(&without[i]) > 0.035);
    }
}

/// A rail button by hand (OpenRocket's RailButtonCalc): at its station x the
/// turbulent boundary layer is delta = 0.37 x / Re_x^0.2; the button (9.7 mm
/// high, standing out of a 6.0 mm layer at x = 0.3 m, Mach 0.3) sees the mean
/// Mach number (h - delta/2)/h M; the Gowen-Perkins cylinder CD there
/// (linear in the table), times (M_mean/M)^2 and the stagnation drag, on its
/// frontal area h D - (D - d) h_waist. 1e-12 against the same formula.
#[test]
fn rail_button_drag_is_openrockets() {
    let mut g = simple_rocket(false);
    let (d_o, d_i, h, hb, hf, x) = (0.0097, 0.008, 0.0097, 0.002, 0.002, 0.3);
    g.rail_buttons.push(RailButtonGeometry {
        outer_diameter_m: d_o,
        inner_diameter_m: d_i,
        height_m: h,
        base_height_m: hb,
        flange_height_m: hf,
        position_m: x,
        cd_override: None,
        name: None,
    });
    let mach = 0.3;
    let p = points(&g, &[mach]).remove(0);
    let air = StandardAtmosphere::standard().at_unchecked(0.0);
    let nu = air.viscosity_pa_s / air.density_kg_m3;
    let re_x = mach * air.speed_of_sound_m_s * x / nu;
    let delta = 0.37 * x / re_x.powf(0.2);
    assert!(delta < h && (delta - 0.0060).abs() < 1e-4, "{delta}");
    let m_mean = (h - 0.5 * delta) / h * mach;
    // Gowen-Perkins: 1.25 at Mach 0.3, 1.22 at 0.2.
    let cd_cyl = 1.22 + (1.25 - 1.22) * (m_mean - 0.2) / 0.1;
    let frontal = h * d_o - (d_o - d_i) * (h - hb - hf);
    let want = cd_cyl * (m_mean / mach).powi(2) * stagnation_drag(mach) * frontal / reference().area_m2;
    assert!(
        (p.drag.protuberance - want).abs() < 1e-12 * want,
        "{} vs {want}",
        p.drag.protuberance
    );
}
