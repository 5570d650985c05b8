//! The aerodynamics estimator against closed forms: Barrowman's nose and fin
//! relations (Barrowman & Barrowman 1966, "The theoretical prediction of the
//! center of pressure", NARAM-8; the classic hand-calculation form), the
//! slender-body CP of a cone, and the skin-friction law.

use sdps_core::aero::estimate::{base_drag, mach_points, normal_force, skin_friction};
use sdps_core::aero::{
    estimate_table, AeroGeometry, BodySection, Coef, EstimateGrid, FinProfile, FinSetGeometry, NoseGeometry, NoseShape,
    Reference,
};
use std::f64::consts::PI;

const D: f64 = 0.1;

fn rocket(shape: NoseShape, fins: bool) -> AeroGeometry {
    AeroGeometry {
        nose: NoseGeometry {
            shape,
            shape_parameter: None,
            length_m: 0.5,
            diameter_m: D,
            roughness_m: None,
            cd_override: None,
            name: None,
        },
        body: vec![BodySection {
            length_m: 1.5,
            diameter_m: D,
            aft_diameter_m: None,
            roughness_m: None,
            cd_override: None,
            name: None,
        }],
        fins: if fins {
            vec![FinSetGeometry::trapezoidal(
                4,
                0.2,
                0.1,
                0.1,
                0.08,
                0.004,
                1.8,
                FinProfile::Square,
            )]
        } else {
            vec![]
        },
        tube_fins: vec![],
        launch_lugs: vec![],
        rail_buttons: vec![],
        roughness_m: 60e-6,
        nozzle_exit_diameter_m: 0.05,
    }
}

fn reference() -> Reference {
    Reference {
        area_m2: PI * D * D / 4.0,
        diameter_m: D,
        cg_station_m: 1.2,
    }
}

#[test]
fn nose_alone_matches_barrowman() {
    // Barrowman: CN_alpha = 2 for any nose; CP = 2/3 L for a cone, 0.466 L for an ogive.
    let cone = mach_points(&rocket(NoseShape::Conical, false), &reference(), &[0.1], 0.0).unwrap()[0].clone();
    assert!((cone.cn_alpha_per_rad - 2.0).abs() < 1e-12);
    assert!(
        (cone.cp_station_m - 2.0 / 3.0 * 0.5).abs() < 1e-6,
        "{}",
        cone.cp_station_m
    );
    let ogive = mach_points(&rocket(NoseShape::TangentOgive, false), &reference(), &[0.1], 0.0).unwrap()[0].clone();
    assert!((ogive.cn_alpha_per_rad - 2.0).abs() < 1e-12);
    // 0.466 L is Barrowman's rounded value for the ogive family; the exact (lA - V)/A of this
    // fineness-5 ogive lies within 1 % of it.
    assert!(
        (ogive.cp_station_m / 0.5 - 0.466).abs() < 0.005,
        "{}",
        ogive.cp_station_m / 0.5
    );
}

#[test]
fn fins_match_the_barrowman_closed_form() {
    // CN_alpha_fins = [4 N (s/d)^2 / (1 + sqrt(1 + (2 l_m / (c_r + c_t))^2))] (1 + r/(s + r)),
    // X_f = x_r + x_t (c_r + 2 c_t) / (3 (c_r + c_t)) + (c_r + c_t - c_r c_t / (c_r + c_t)) / 6,
    // at Mach 0 (beta = 1).
    let (n, cr, ct, s, xt, xr, r): (f64, f64, f64, f64, f64, f64, f64) = (4.0, 0.2, 0.1, 0.1, 0.08, 1.8, D / 2.0);
    let lm = (s * s + (xt + ct / 2.0 - cr / 2.0).powi(2)).sqrt();
    let cna_f = 4.0 * n * (s / D).powi(2) / (1.0 + (1.0 + (2.0 * lm / (cr + ct)).powi(2)).sqrt()) * (1.0 + r / (s + r));
    let xf = xr + xt * (cr + 2.0 * ct) / (3.0 * (cr + ct)) + (cr + ct - cr * ct / (cr + ct)) / 6.0;
    let p = mach_points(&rocket(NoseShape::Conical, true), &reference(), &[0.0], 0.0).unwrap()[0].clone();
    assert!(
        (p.cn_alpha_fins_per_rad - cna_f).abs() < 1e-9 * cna_f,
        "{} vs {}",
        p.cn_alpha_fins_per_rad,
        cna_f
    );
    let x_total = (2.0 * (2.0 / 3.0 * 0.5) + cna_f * xf) / (2.0 + cna_f);
    assert!(
        (p.cp_station_m - x_total).abs() < 1e-6,
        "{} vs {}",
        p.cp_station_m,
        x_total
    );
    // Prandtl-Glauert-like growth of the subsonic slope, and the supersonic (Busemann) decay.
    let pts = mach_points(
        &rocket(NoseShape::Conical, true),
        &reference(),
        &[0.0, 0.6, 2.0, 3.0],
        0.0,
    )
    .unwrap();
    assert!(pts[1].cn_alpha_fins_per_rad > pts[0].cn_alpha_fins_per_rad);
    let area = 0.5 * (cr + ct) * s / reference().area_m2;
    let busemann = |m: f64| 2.0 * (1.0 + r / (s + r)) * area * 4.0 / (m * m - 1.0f64).sqrt();
    assert!((pts[3].cn_alpha_fins_per_rad - busemann(3.0)).abs() < 1e-9);
    assert!(pts[2].cn_alpha_fins_per_rad > pts[3].cn_alpha_fins_per_rad);
}

#[test]
fn normal_force_stays_physical_to_high_alpha() {
    let g = rocket(NoseShape::TangentOgive, true);
    let r = reference();
    // Small angles: the linear slope (the crossflow terms are second order in alpha).
    let p = mach_points(&g, &r, &[0.3], 0.0).unwrap()[0].clone();
    let a = 0.01f64.to_radians();
    let (cn1, _) = normal_force(&g, &r, 0.3, a).unwrap();
    assert!((cn1 / a / p.cn_alpha_per_rad - 1.0).abs() < 1e-3);
    // Broadside: only crossflow, CN = 1.1 A_plan/A_ref + 1.2 (N/2) A_fin/A_ref, centroid-weighted CP.
    let (cn90, cp90) = normal_force(&g, &r, 0.3, PI / 2.0).unwrap();
    assert!(cn90 > 0.0 && cp90 > 0.5 && cp90 < 2.0, "{cn90} {cp90}");
    for a_deg in [0.0f64, 5.0, 15.0, 30.0, 60.0, 90.0, 120.0, 170.0] {
        let (cn, cp) = normal_force(&g, &r, 0.8, a_deg.to_radians()).unwrap();
        assert!(
            cn >= 0.0 && cn.is_finite() && (0.0..=2.0).contains(&cp),
            "{a_deg}: {cn} {cp}"
        );
    }
}

#[test]
fn drag_build_up_terms() {
    let g = rocket(NoseShape::TangentOgive, true);
    let p = mach_points(&g, &reference(), &[0.3, 2.0], 0.0).unwrap();
    // Base drag on the full base area, less the nozzle exit when the motor runs.
    assert!((p[0].drag.base_power_off - base_drag(0.3)).abs() < 1e-12);
    assert!((p[0].drag.base_power_on - base_drag(0.3) * (1.0 - 0.25)).abs() < 1e-12);
    // A tangent ogive joins the body smoothly: no subsonic pressure drag, wave drag supersonic.
    assert_eq!(p[0].drag.nose_pressure, 0.0);
    assert!(p[1].drag.nose_pressure > 0.0);
    assert!(
        p[0].drag.power_off() > 0.3 && p[0].drag.power_off() < 0.8,
        "{}",
        p[0].drag.power_off()
    );
    // Skin friction: Schlichting-type turbulent law at Re = 1e7, smooth.
    let cf = skin_friction(1e7, 0.0, 0.0, 1.0);
    assert!((cf - 1.0 / (1.5 * 1e7f64.ln() - 5.6).powi(2)).abs() < 1e-15);
    // Roughness-limited above the critical Reynolds number 51 (Rs/L)^-1.039.
    let rough = skin_friction(1e9, 0.0, 1e-4, 1.0);
    assert!((rough - 0.032 * 1e-4f64.powf(0.2)).abs() < 1e-12);
}

#[test]
fn estimated_table_round_trips_and_is_consistent() {
    let g = rocket(NoseShape::TangentOgive, true);
    let est = estimate_table(&g, &reference(), &EstimateGrid::default()).unwrap();
    let t = &est.table;
    for p in &est.points {
        let ca = t.value(Coef::Ca, p.mach, 0.0, 0.0, 0.0).unwrap();
        assert!((ca - p.drag.power_off()).abs() < 1e-12);
        assert!((t.value(Coef::Ca, p.mach, 0.0, 0.0, 1.0).unwrap() - p.drag.power_on()).abs() < 1e-12);
        assert!((t.value(Coef::Cp, p.mach, 0.0, 0.0, 0.0).unwrap() - p.cp_station_m).abs() < 1e-12);
        // Reversed flow: the axial force changes sign.
        assert!((t.value(Coef::Ca, p.mach, 180.0, 0.0, 0.0).unwrap() + ca).abs() < 1e-12);
    }
    let text = t.to_csv_string(&[]);
    assert!(text
        .lines()
        .next()
        .unwrap()
        .starts_with("mach,alpha_deg,ca_power_off,ca_power_on,cn,cn_alpha_per_rad,cp_station_m"));
    let back = sdps_core::aero::AeroTable::from_csv_str(std::path::Path::new("e.csv"), &text).unwrap();
    assert_eq!(back.grid, t.grid);
    t.check_cp_within(std::path::Path::new("e.csv"), g.length_m()).unwrap();
}

#[test]
fn geometry_from_a_component_list() {
    use sdps_core::vehicle::{Component, Cylinder, Fill, FinSet, NoseCone, NoseProfile, TrapezoidalFin, Vehicle};
    let glass = Fill::density(1850.0);
    let v = Vehicle::new()
        .with(Component::new(
            "nose",
            0.0,
            NoseCone::shell(NoseProfile::TangentOgive, 0.5, 0.05, 0.003, glass),
        ))
        .with(Component::new("body", 0.5, Cylinder::tube(1.5, 0.05, 0.047, glass)))
        // Inner parts lie inside the outer profile and do not change it.
        .with(Component::new(
            "motor tube",
            1.4,
            Cylinder::tube(0.6, 0.03, 0.028, glass),
        ))
        .with(Component::new(
            "fins",
            1.8,
            FinSet::new(TrapezoidalFin::new(0.2, 0.1, 0.1, 0.08, 0.004, 0.05, glass), 4, 0.0),
        ));
    let g = AeroGeometry::from_vehicle(&v, 60e-6, 0.05, &|_| Default::default()).unwrap();
    assert_eq!(g.body.len(), 1);
    assert!((g.body[0].length_m - 1.5).abs() < 1e-12 && (g.body[0].diameter_m - 0.1).abs() < 1e-12);
    assert!(g.body[0].aft_diameter_m.is_none());
    let want = rocket(NoseShape::TangentOgive, true);
    assert_eq!(g.fins[0].position_m, want.fins[0].position_m);
    let (a, b) = (
        mach_points(&g, &reference(), &[0.3], 0.0).unwrap()[0].clone(),
        mach_points(&want, &reference(), &[0.3], 0.0).unwrap()[0].clone(),
    );
    assert!((a.cp_station_m - b.cp_station_m).abs() < 1e-12 && (a.cn_alpha_per_rad - b.cn_alpha_per_rad).abs() < 1e-12);
}

/// Per-surface roughness (a component's finish): the friction term is the sum
/// over the surfaces of Cf(own roughness) times the wetted area (Niskanen 2009,
/// eq. 3.85, the Reynolds number on the body length), so finishing only the
/// fins changes the friction by exactly the fins' share, and giving every
/// surface the geometry's own roughness changes nothing.
#[test]
fn each_surface_takes_the_friction_of_its_own_finish() {
    use sdps_core::aero::estimate::skin_friction;
    let base = rocket(NoseShape::TangentOgive, true);
    let mut same = base.clone();
    same.nose.roughness_m = Some(60e-6);
    same.body[0].roughness_m = Some(60e-6);
    same.fins[0].roughness_m = Some(60e-6);
    let mut polished_fins = base.clone();
    polished_fins.fins[0].roughness_m = Some(2e-6);
    let mach = 0.3;
    let at = |g: &AeroGeometry| mach_points(g, &reference(), &[mach], 0.0).unwrap()[0].drag.friction;
    let (f0, f_same, f_pol) = (at(&base), at(&same), at(&polished_fins));
    assert!((f_same - f0).abs() < 1e-15, "{f_same} vs {f0}");
    // The fins' wetted area with its thickness correction, 2 n S (1 + 2 t / MAC).
    let f = &base.fins[0];
    let (cr, ct, span) = (f.root_chord_m.unwrap(), f.tip_chord_m.unwrap(), f.span_m.unwrap());
    let area = span * (cr + ct) / 2.0;
    let mac = 2.0 / 3.0 * (cr + ct - cr * ct / (cr + ct));
    let fin_wet = (1.0 + 2.0 * f.thickness_m / mac) * 2.0 * f.count as f64 * area;
    // Sea-level air at Mach 0.3, Reynolds number on the body length (2.0 m).
    let air = sdps_core::env::StandardAtmosphere::standard().at_unchecked(0.0);
    let re = mach * air.speed_of_sound_m_s * base.length_m() * air.density_kg_m3 / air.viscosity_pa_s;
    let expected = (skin_friction(re, mach, 2e-6, base.length_m()) - skin_friction(re, mach, 60e-6, base.length_m()))
        * fin_wet
        / reference().area_m2;
    assert!(expected < 0.0, "polishing lowers the friction");
    assert!(
        ((f_pol - f0) - expected).abs() < 1e-6 * f0,
        "change {} vs {expected}",
        f_pol - f0
    );
}
