//! The nose pressure drag of the shapes of N09 App. B.3 (elliptical, power, parabolic and Haack
//! series) against a hand computation of the published method (S. Niskanen, M.Sc. thesis 2009,
//! "N09": eqs. 3.86, 3.87, B.2 and B.9, with Stoney's fineness-3 data, NASA TR R-100), which is
//! the method of OpenRocket's SymmetricComponentCalc. This is the term that was missing for
//! OpenRocket's `base-drag-hack-short-wide.ork` (a blunt ellipsoid nose): sdps held the nose's
//! subsonic pressure drag at 0.8 sin^2 phi = 0 up to Mach 0.8, OpenRocket follows eq. 3.87's rise
//! towards the transonic value.

use sdps_core::aero::estimate::{mach_points, stagnation_drag};
use sdps_core::aero::{estimate_table, AeroGeometry, BodySection, EstimateGrid, NoseGeometry, NoseShape, Reference};
use std::f64::consts::PI;

const D: f64 = 0.1;

/// A nose of `length_m` on a 0.3 m tube, both of diameter D.
fn rocket(shape: NoseShape, parameter: Option<f64>, length_m: f64) -> AeroGeometry {
    AeroGeometry {
        nose: NoseGeometry {
            shape,
            shape_parameter: parameter,
            length_m,
            diameter_m: D,
            roughness_m: None,
            cd_override: None,
            name: None,
        },
        body: vec![BodySection {
            length_m: 0.3,
            diameter_m: D,
            aft_diameter_m: None,
            roughness_m: None,
            cd_override: None,
            name: None,
        }],
        fins: vec![],
        tube_fins: vec![],
        launch_lugs: vec![],
        rail_buttons: vec![],
        roughness_m: 60e-6,
        nozzle_exit_diameter_m: 0.0,
    }
}

fn reference() -> Reference {
    Reference {
        area_m2: PI * D * D / 4.0,
        diameter_m: D,
        cg_station_m: 0.2,
    }
}

fn nose_pressure(g: &AeroGeometry, mach: &[f64]) -> Vec<f64> {
    mach_points(g, &reference(), mach, 0.0)
        .unwrap()
        .iter()
        .map(|p| p.drag.nose_pressure)
        .collect()
}

#[test]
fn a_blunt_ellipsoid_has_the_subsonic_pressure_drag_of_n09_eq_3_87() {
    // Hand computation for an ellipsoid of fineness f_N = L/d = 0.5 (base area = reference area):
    //   exponent e = log_4(f_N + 1) = 0.292481;
    //   stagnation drag (eq. B.2) 0.85 q_stag/q at Mach 1.2: 1.193398, at 1.25: 1.216153;
    //   eq. B.9 at Stoney's first two points (0.110 at Mach 1.2, 0.128 at 1.25):
    //     C(1.2) = 1.193398 (0.110/1.193398)^e = 0.594227, C(1.25) = 0.629516;
    //   slope 0.705772 per Mach; joint angle 0, so C(M=0) = 0 (eq. 3.86);
    //   eq. 3.87 through that value and slope: b = 1.2 * 0.705772 / 0.594227 = 1.425257,
    //   a = 0.594227 / 1.2^b = 0.458246; C = a M^b.
    let (a, b) = (0.458246040, 1.425257446);
    let mach = [0.1, 0.3, 0.6, 0.9];
    let ours = nose_pressure(&rocket(NoseShape::Elliptical, None, 0.05), &mach);
    for (m, c) in mach.iter().zip(&ours) {
        // 1e-6 relative: the hand values above carry 9 digits.
        let hand = a * m.powf(b);
        assert!((c - hand).abs() < 1e-6 * hand, "Mach {m}: {c} against {hand}");
    }
    // The values themselves, as the hand computation gives them: 0.082388 at Mach 0.3.
    assert!((ours[1] - 0.0823876).abs() < 1e-6, "{}", ours[1]);
    // Above the first measured Mach number eq. B.9, linear between Stoney's points:
    // C(1.3) = 0.654170, C(1.4) = 0.679186, so 0.666678 at Mach 1.35.
    let supersonic = nose_pressure(&rocket(NoseShape::Elliptical, None, 0.05), &[1.35])[0];
    assert!((supersonic - 0.666678).abs() < 1e-5, "{supersonic}");
}

#[test]
fn a_smooth_slender_nose_keeps_no_subsonic_pressure_drag() {
    // The von Karman and the full parabola meet the body tangentially (eq. 3.86: zero) and
    // Stoney's curves of them start at zero at Mach 0.9 and 0.95: nothing below. The tangent
    // ogive keeps the cone law (N09 App. B.4), zero below Mach 0.8.
    for (shape, p) in [
        (NoseShape::Haack, Some(0.0)),
        (NoseShape::Parabolic, Some(1.0)),
        (NoseShape::TangentOgive, None),
    ] {
        // 1e-12: the joint angle of a profile's numerical slope at its base is zero to rounding.
        let c = nose_pressure(&rocket(shape, p, 0.3), &[0.3, 0.8]);
        assert!(c.iter().all(|c| c.abs() < 1e-12), "{shape:?}: {c:?}");
    }
    // A flat-faced power series (n -> 0) has the blunt cylinder's stagnation drag (eq. B.2).
    let blunt = nose_pressure(&rocket(NoseShape::PowerSeries, Some(1e-9), 0.3), &[0.3])[0];
    assert!((blunt - stagnation_drag(0.3)).abs() < 1e-6, "{blunt}");
}

#[test]
fn the_estimate_says_when_the_data_are_carried_beyond_their_fineness_ratios() {
    // N09 App. B.3: fineness ratios 2..5 keep the extrapolation from fineness 3 reasonable.
    let notes = |g: &AeroGeometry| {
        estimate_table(g, &reference(), &EstimateGrid::default())
            .unwrap()
            .table
            .notes
            .join("\n")
    };
    assert!(notes(&rocket(NoseShape::Elliptical, None, 0.05)).contains("nose fineness ratio 0.50"));
    assert!(!notes(&rocket(NoseShape::Elliptical, None, 0.3)).contains("fineness ratio"));
    assert!(!notes(&rocket(NoseShape::TangentOgive, None, 0.05)).contains("fineness ratio"));
}
