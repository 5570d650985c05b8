//! Every fin type of the estimator against closed forms: Diederich's slope
//! and the MAC-based CP (Barrowman 1967; Niskanen 2009, "N09", eqs.
//! 3.30-3.40), the half ellipse's closed forms, a polygon's strip integrals
//! by hand, Ribner's ring airfoil for tube fins (as OpenRocket's
//! TubeFinSetCalc), and the roll forcing and damping of N09 eqs. 3.66-3.70
//! with the steady roll rate they imply.

use sdps_core::aero::estimate::{mach_points, normal_force};
use sdps_core::aero::{
    estimate_table, AeroGeometry, BodySection, Coef, EstimateGrid, FinProfile, FinSetGeometry, MachPoint, NoseGeometry,
    NoseShape, PlanformKind, Reference, TubeFinSetGeometry,
};
use std::f64::consts::PI;

/// A small model rocket: OpenRocket's "A simple model rocket" body (25 mm
/// diameter, 0.1 m ogive nose, 0.3 m tube).
const D: f64 = 0.025;
const R: f64 = D / 2.0;
const LENGTH: f64 = 0.4;

fn rocket(fins: Vec<FinSetGeometry>, tube_fins: Vec<TubeFinSetGeometry>) -> AeroGeometry {
    AeroGeometry {
        nose: NoseGeometry {
            shape: NoseShape::TangentOgive,
            shape_parameter: None,
            length_m: 0.1,
            diameter_m: D,
            roughness_m: None,
            cd_override: None,
            name: None,
        },
        body: vec![BodySection {
            length_m: LENGTH - 0.1,
            diameter_m: D,
            aft_diameter_m: None,
            roughness_m: None,
            cd_override: None,
            name: None,
        }],
        fins,
        tube_fins,
        launch_lugs: vec![],
        rail_buttons: vec![],
        roughness_m: 60e-6,
        nozzle_exit_diameter_m: 0.0,
    }
}

fn reference() -> Reference {
    Reference {
        area_m2: PI * R * R,
        diameter_m: D,
        cg_station_m: 0.22,
    }
}

fn point(g: &AeroGeometry, mach: f64) -> MachPoint {
    mach_points(g, &reference(), &[mach], 0.0).unwrap().remove(0)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Diederich's one-fin slope on the reference area (N09 eq. 3.40).
fn diederich(mach: f64, span: f64, area: f64, cos_mid_sweep: f64) -> f64 {
    let beta = (1.0 - mach * mach).sqrt();
    let k = beta * span * span / (area * cos_mid_sweep);
    2.0 * PI * span * span / reference().area_m2 / (1.0 + (1.0 + k * k).sqrt())
}

/// The nose's CN_alpha (2) and CP, from the bare body.
fn nose_cp() -> f64 {
    point(&rocket(vec![], vec![]), 0.3).cp_station_m
}

/// The fins' CP from the total CP: X = (2 X_nose + CN_f X_f)/(2 + CN_f) (N09 eq. 3.29).
fn fin_cp(p: &MachPoint) -> f64 {
    ((2.0 + p.cn_alpha_fins_per_rad) * p.cp_station_m - 2.0 * nose_cp()) / p.cn_alpha_fins_per_rad
}

fn elliptical(count: u32, cr: f64, s: f64, position: f64) -> FinSetGeometry {
    let mut f = FinSetGeometry::trapezoidal(count, cr, 0.0, s, 0.0, 0.002, position, FinProfile::Square);
    f.planform = PlanformKind::Elliptical;
    (f.tip_chord_m, f.sweep_m) = (None, None);
    f
}

fn free_form(count: u32, points: Vec<[f64; 2]>, position: f64) -> FinSetGeometry {
    let mut f = FinSetGeometry::trapezoidal(count, 0.0, 0.0, 0.0, 0.0, 0.002, position, FinProfile::Square);
    f.planform = PlanformKind::FreeForm;
    (f.root_chord_m, f.tip_chord_m, f.span_m, f.sweep_m) = (None, None, None, None);
    f.points_m = Some(points);
    f
}

/// Elliptical fins: area pi c_r s / 4 and an unswept mid-chord give
/// Diederich's slope; the MAC is 8 c_r / (3 pi), its leading edge c_r/2 -
/// 4 c_r/(3 pi), so the subsonic CP (quarter MAC) is c_r/2 - 2 c_r/(3 pi) aft
/// of the root leading edge; supersonic, the slope is 4/beta on the fin area.
/// Tolerance 1e-12: the same closed forms, evaluated in another order (the
/// fin CP is recovered from the total CP, which costs a few roundings).
#[test]
fn elliptical_fins_match_their_closed_forms() {
    let (n, cr, s, x0) = (4u32, 0.06, 0.04, LENGTH - 0.06);
    let g = rocket(vec![elliptical(n, cr, s, x0)], vec![]);
    let area = PI * cr * s / 4.0;
    let ktb = 1.0 + R / (s + R);
    let p = point(&g, 0.3);
    let want = n as f64 / 2.0 * ktb * diederich(0.3, s, area, 1.0);
    assert!(
        rel(p.cn_alpha_fins_per_rad, want) < 1e-12,
        "{} vs {want}",
        p.cn_alpha_fins_per_rad
    );
    let want_cp = x0 + cr / 2.0 - 2.0 * cr / (3.0 * PI);
    assert!((fin_cp(&p) - want_cp).abs() < 1e-12, "{} vs {want_cp}", fin_cp(&p));
    let sup = point(&g, 3.0);
    let busemann = n as f64 / 2.0 * ktb * area / reference().area_m2 * 4.0 / (9.0f64 - 1.0).sqrt();
    assert!(rel(sup.cn_alpha_fins_per_rad, busemann) < 1e-12);
    // Its share in the per-component breakdown is the whole fin slope.
    let share = p.components.iter().find(|c| c.name == "fins[0]").unwrap();
    assert!(rel(share.cn_alpha_per_rad, want) < 1e-12);
}

/// The ellipse against trapezoids of the same area and span whose mid-chord
/// line is unswept and coincides with the ellipse's: Diederich's slope
/// depends only on (s, A, Gamma_c), so CN_alpha is the same (1e-12); the
/// CP differs by the MAC geometry alone. Expected fin-CP differences (fin
/// CP of the ellipse minus that of the trapezoid), per unit c_r:
/// - the rectangle of chord pi c_r / 4: CP c_r/2 - pi c_r/16, so
///   pi/16 - 2/(3 pi) = -0.01586: the ellipse's CP lies 1.6 % of c_r forward;
/// - the trapezoid of root c_r and tip (pi/2 - 1) c_r: MAC 0.80495 c_r, its
///   leading edge 0.09753 c_r aft of the root's, CP 0.29877 c_r; the
///   ellipse's 0.28779 c_r: -0.01098, 1.1 % of c_r forward.
///
/// The total CP moves by CN_f/(2 + CN_f) of that (N09 eq. 3.29).
#[test]
fn elliptical_fin_against_its_trapezoids() {
    let (n, cr, s) = (4u32, 0.06, 0.04);
    let mid = LENGTH - 0.03; // the mid-chord station of every fin below
    let e = point(&rocket(vec![elliptical(n, cr, s, mid - cr / 2.0)], vec![]), 0.3);
    let c_rect = PI * cr / 4.0;
    let rect = FinSetGeometry::trapezoidal(n, c_rect, c_rect, s, 0.0, 0.002, mid - c_rect / 2.0, FinProfile::Square);
    let ct = (PI / 2.0 - 1.0) * cr;
    let trap = FinSetGeometry::trapezoidal(n, cr, ct, s, (cr - ct) / 2.0, 0.002, mid - cr / 2.0, FinProfile::Square);
    // The trapezoid's fin CP by N09 eqs. 3.30-3.34, against the ellipse's closed form.
    let xt = (cr - ct) / 2.0;
    let mac = 2.0 / 3.0 * (cr + ct - cr * ct / (cr + ct));
    let cp_trap = xt * (cr + 2.0 * ct) / (3.0 * (cr + ct)) + mac / 4.0;
    let cp_ellipse = cr / 2.0 - 2.0 * cr / (3.0 * PI);
    assert!(((cp_ellipse - cp_trap) / cr + 0.01098).abs() < 1e-5);
    for (g, expected) in [
        (rect, (PI / 16.0 - 2.0 / (3.0 * PI)) * cr),
        (trap, cp_ellipse - cp_trap),
    ] {
        let t = point(&rocket(vec![g], vec![]), 0.3);
        assert!(rel(e.cn_alpha_fins_per_rad, t.cn_alpha_fins_per_rad) < 1e-12);
        let c = e.cn_alpha_fins_per_rad;
        let moved = e.cp_station_m - t.cp_station_m;
        assert!(
            (moved - c / (2.0 + c) * expected).abs() < 1e-12,
            "{moved} vs {}",
            c / (2.0 + c) * expected
        );
    }
}

/// A free-form polygon against hand integration: the outline
/// (0,0) (0.02,0.02) (0.035,0.04) (0.055,0.04) (0.06,0.02) (0.07,0) is two
/// stacked trapezoids (y in 0..0.02 and 0.02..0.04). On each, c and x_LE are
/// linear in y, so int f g dy = h (2 f_a g_a + f_a g_b + f_b g_a + 2 f_b g_b)/6
/// exactly; N09's free-form mid-chord angle is the span average of each
/// strip's. Then Diederich (eq. 3.40) and the quarter-MAC CP. 1e-12: exact
/// against exact.
#[test]
fn free_form_fins_match_hand_integration() {
    let pts = vec![
        [0.0, 0.0],
        [0.02, 0.02],
        [0.035, 0.04],
        [0.055, 0.04],
        [0.06, 0.02],
        [0.07, 0.0],
    ];
    let x0 = LENGTH - 0.07;
    let p = point(&rocket(vec![free_form(3, pts, x0)], vec![]), 0.3);
    // (y_a, y_b, x_LE a, x_LE b, x_TE a, x_TE b) of the two strips.
    let strips = [
        (0.0, 0.02, 0.0, 0.02, 0.07, 0.06),
        (0.02, 0.04, 0.02, 0.035, 0.06, 0.055),
    ];
    let int =
        |h: f64, fa: f64, fb: f64, ga: f64, gb: f64| h * (2.0 * fa * ga + fa * gb + fb * ga + 2.0 * fb * gb) / 6.0;
    let (mut area, mut c2, mut lec, mut cos_mid) = (0.0, 0.0, 0.0, 0.0);
    for (ya, yb, la, lb, ta, tb) in strips {
        let h: f64 = yb - ya;
        let (ca, cb) = (ta - la, tb - lb);
        area += h * (ca + cb) / 2.0;
        c2 += int(h, ca, cb, ca, cb);
        lec += int(h, la, lb, ca, cb);
        let dmid: f64 = (lb + tb) / 2.0 - (la + ta) / 2.0;
        cos_mid += h * (h / (h * h + dmid * dmid).sqrt());
    }
    let (s, mac, x_le) = (0.04, c2 / area, lec / area);
    cos_mid /= s;
    let want = 1.5 * (1.0 + R / (s + R)) * diederich(0.3, s, area, cos_mid);
    assert!(
        rel(p.cn_alpha_fins_per_rad, want) < 1e-12,
        "{} vs {want}",
        p.cn_alpha_fins_per_rad
    );
    assert!((fin_cp(&p) - (x0 + x_le + mac / 4.0)).abs() < 1e-12);
}

/// A free-form set given a trapezoid's four points is the trapezoidal set:
/// every MachPoint field at every Mach number of the default grid, and every
/// table value, to 1e-12 relative (floor 1e-12 of the field's scale for
/// values near zero). Both are exact integrations of the same outline; the
/// polygon's strips reproduce the trapezoid's closed forms to rounding.
#[test]
fn free_form_of_a_trapezoid_equals_the_trapezoid() {
    let (cr, ct, s, xt) = (0.0508, 0.0254, 0.03, 0.02);
    let mut trap = FinSetGeometry::trapezoidal(3, cr, ct, s, xt, 0.002, LENGTH - cr, FinProfile::Rounded);
    trap.cant_deg = Some(2.0);
    trap.roughness_m = Some(20e-6);
    let mut poly = free_form(3, vec![[0.0, 0.0], [xt, s], [xt + ct, s], [cr, 0.0]], LENGTH - cr);
    (poly.profile, poly.cant_deg, poly.roughness_m) = (trap.profile, trap.cant_deg, trap.roughness_m);
    let (a, b) = (rocket(vec![trap], vec![]), rocket(vec![poly], vec![]));
    let grid = EstimateGrid::default();
    let (ea, eb) = (
        estimate_table(&a, &reference(), &grid).unwrap(),
        estimate_table(&b, &reference(), &grid).unwrap(),
    );
    let close = |x: f64, y: f64, scale: f64, what: &str| {
        assert!((x - y).abs() <= 1e-12 * x.abs().max(scale), "{what}: {x} vs {y}");
    };
    for (p, q) in ea.points.iter().zip(&eb.points) {
        let m = p.mach;
        let d = (&p.drag, &q.drag);
        for (what, x, y) in [
            ("friction", d.0.friction, d.1.friction),
            ("nose", d.0.nose_pressure, d.1.nose_pressure),
            ("transition", d.0.transition_pressure, d.1.transition_pressure),
            ("fin pressure", d.0.fin_pressure, d.1.fin_pressure),
            ("protuberance", d.0.protuberance, d.1.protuberance),
            ("overridden", d.0.overridden, d.1.overridden),
            ("base off", d.0.base_power_off, d.1.base_power_off),
            ("base on", d.0.base_power_on, d.1.base_power_on),
            ("cn_alpha", p.cn_alpha_per_rad, q.cn_alpha_per_rad),
            ("cp", p.cp_station_m, q.cp_station_m),
            ("cn_alpha fins", p.cn_alpha_fins_per_rad, q.cn_alpha_fins_per_rad),
            ("clp", p.clp, q.clp),
            ("cmq", p.cmq, q.cmq),
            ("cl_forcing", p.cl_forcing, q.cl_forcing),
        ] {
            close(x, y, 1e-3, &format!("Mach {m} {what}"));
        }
        assert_eq!(p.components.len(), q.components.len());
        for (c, e) in p.components.iter().zip(&q.components) {
            assert_eq!(c.name, e.name);
            close(c.cd_power_off, e.cd_power_off, 1e-3, &format!("Mach {m} {} cd", c.name));
            close(
                c.cn_alpha_per_rad,
                e.cn_alpha_per_rad,
                1e-3,
                &format!("Mach {m} {} cn_alpha", c.name),
            );
        }
    }
    for &m in &grid.mach {
        for &alpha in &grid.alpha_deg {
            for thrust in [0.0, 1.0] {
                for c in [Coef::Ca, Coef::Cn, Coef::Cp, Coef::Clp, Coef::Cmq, Coef::Cnr] {
                    let (x, y) = (
                        ea.table.value(c, m, alpha, 0.0, thrust).unwrap(),
                        eb.table.value(c, m, alpha, 0.0, thrust).unwrap(),
                    );
                    close(x, y, 1e-3, &format!("table {c:?} at Mach {m}, {alpha} deg"));
                }
            }
        }
    }
}

/// Roll of a canted trapezoidal set (the fins of OpenRocket's "A simple
/// model rocket": 3 fins, c_r = c_t = 50.8 mm, s = 30 mm, tip 25.4 mm aft,
/// on a 25 mm body) at 1 deg cant and 50 m/s at sea level (Mach 0.14693),
/// against N09 by hand:
/// - CN_alpha,1 (Diederich, eq. 3.40, A = 1.524e-3 m^2, Gamma_c = 0) = 5.09894;
/// - Y_MAC = s/3 (c_r + 2 c_t)/(c_r + c_t) = 15 mm; C_lf = N (Y_MAC + r_t)
///   CN_alpha,1 delta / d (eq. 3.66) = 0.293678;
/// - int c (r_t + y)^2 dy = (c_r + c_t)/2 r^2 s + (c_r + 2 c_t)/3 r s^2 +
///   (c_r + 3 c_t)/12 s^3 (eq. 3.70) = 1.266825e-6 m^5; Clp = -2 N a int /
///   (A_ref d^2) with N09's strip slope a = 2 pi / beta (eq. 3.69), per unit
///   p d / 2V = -157.375.
///
/// The steady roll rate where forcing and damping balance,
/// C_lf + Clp p d / (2V) = 0, is p = -2 V C_lf / (Clp d) = V delta (Y_MAC + r_t)
/// CN_alpha,1 A_ref / (a int c (r_t + y)^2 dy) (N09 eq. 3.71, with the r_t of
/// eq. 3.66) = 50 * 0.0174533 * 0.0275 * 5.09894 * 4.90874e-4 / (6.35213 *
/// 1.266825e-6) = 7.4644 rad/s (1.188 rev/s). Tolerances: 1e-12 against the same
/// formulas by hand, 1e-5 against the printed numbers (their last digit).
#[test]
fn canted_trapezoid_roll_forcing_damping_and_steady_rate() {
    let (n, cr, ct, s, xt) = (3.0, 0.0508, 0.0508, 0.03, 0.0254);
    let delta = 1.0f64.to_radians();
    let mut fins = FinSetGeometry::trapezoidal(3, cr, ct, s, xt, 0.002, LENGTH - cr, FinProfile::Rounded);
    fins.cant_deg = Some(1.0);
    let air = sdps_core::env::StandardAtmosphere::standard().at_unchecked(0.0);
    let v = 50.0;
    let mach = v / air.speed_of_sound_m_s;
    let p = point(&rocket(vec![fins], vec![]), mach);
    let area = s * (cr + ct) / 2.0;
    let cna1 = diederich(mach, s, area, (xt + ct / 2.0 - cr / 2.0).atan2(s).cos());
    let y_mac = s / 3.0 * (cr + 2.0 * ct) / (cr + ct);
    let clf = n * (y_mac + R) * cna1 * delta / D;
    let roll = (cr + ct) / 2.0 * R * R * s + (cr + 2.0 * ct) / 3.0 * R * s * s + (cr + 3.0 * ct) / 12.0 * s.powi(3);
    let a_ref = reference().area_m2;
    let strip = 2.0 * std::f64::consts::PI / (1.0 - mach * mach).sqrt();
    let clp = -2.0 * n * strip * roll / (a_ref * D * D);
    assert!(rel(p.cl_forcing, clf) < 1e-12, "{} vs {clf}", p.cl_forcing);
    assert!(rel(p.clp, clp) < 1e-12, "{} vs {clp}", p.clp);
    assert!(rel(cna1, 5.09894) < 1e-5 && rel(clf, 0.293678) < 1e-5 && rel(clp, -157.375) < 1e-5);
    let rate = -2.0 * v * p.cl_forcing / (p.clp * D);
    let closed = v * delta * (y_mac + R) * cna1 * a_ref / (strip * roll);
    assert!(rel(rate, closed) < 1e-12, "{rate} vs {closed}");
    assert!(rel(rate, 7.4644) < 2e-5, "{rate}");
    // The sign: positive cant, positive moment about +x; the opposite cant reverses it.
    assert!(p.cl_forcing > 0.0 && p.clp < 0.0);
    let mut opposite = FinSetGeometry::trapezoidal(3, cr, ct, s, xt, 0.002, LENGTH - cr, FinProfile::Rounded);
    opposite.cant_deg = Some(-1.0);
    let q = point(&rocket(vec![opposite], vec![]), mach);
    assert_eq!(q.cl_forcing, -p.cl_forcing);
    assert_eq!(q.clp, p.clp);
}

/// Tube fins against Ribner's ring airfoil as OpenRocket's TubeFinSetCalc
/// applies it: per tube CN_alpha A_ref = 2 pi^2 r_i L A'/(1 + A'), A = 2 r_i /
/// L, A' = 2 A / pi, N tubes; CP at a quarter of the length below Mach 0.5;
/// roll damping -2 N CN_alpha,1 (R/d)^2 and forcing N R CN_alpha,1 delta / d
/// with R = r_b + r_o the tubes' axis radius. 1e-12: the same closed forms.
#[test]
fn tube_fins_match_the_ring_airfoil() {
    let (n, l, d_o, d_i, x0) = (6u32, 0.0762, 0.025, 0.0243, LENGTH - 0.0762);
    let tubes = TubeFinSetGeometry {
        count: n,
        length_m: l,
        outer_diameter_m: d_o,
        inner_diameter_m: d_i,
        position_m: x0,
        roughness_m: None,
        cant_deg: Some(1.5),
        cd_override: None,
        name: None,
    };
    let p = point(&rocket(vec![], vec![tubes]), 0.3);
    let ri = d_i / 2.0;
    let a = 2.0 * ri / l;
    let ap = 2.0 * a / PI;
    let a_ref = reference().area_m2;
    let one = 2.0 * (ap / (1.0 + ap)) * PI * PI * ri * l / a_ref;
    assert!(rel(p.cn_alpha_fins_per_rad, n as f64 * one) < 1e-12);
    assert!((fin_cp(&p) - (x0 + l / 4.0)).abs() < 1e-12);
    let axis = R + d_o / 2.0;
    assert!(rel(p.clp, -2.0 * n as f64 * one * (axis / D).powi(2)) < 1e-12);
    assert!(rel(p.cl_forcing, n as f64 * axis * one * 1.5f64.to_radians() / D) < 1e-12);
}

/// Every fin type keeps the high-angle model continuous from 0 to 180 deg:
/// sampled every 0.01 deg, CN never jumps by more than what its largest
/// slope allows over a step (sum of |CN_alpha| of the components plus twice
/// the broadside crossflow, times the step, with a factor 2 of margin), stays
/// at least 0 (to 1e-12), and the CP stays on the body. A discontinuity would show as a
/// jump of the order of CN itself, thousands of times the bound.
#[test]
fn high_alpha_is_continuous_for_every_fin_type() {
    let tubes = TubeFinSetGeometry {
        count: 6,
        length_m: 0.0762,
        outer_diameter_m: 0.025,
        inner_diameter_m: 0.0243,
        position_m: LENGTH - 0.0762,
        roughness_m: None,
        cant_deg: None,
        cd_override: None,
        name: None,
    };
    let pts = vec![
        [0.0, 0.0],
        [0.02, 0.02],
        [0.035, 0.04],
        [0.055, 0.04],
        [0.06, 0.02],
        [0.07, 0.0],
    ];
    for (what, g) in [
        (
            "elliptical",
            rocket(vec![elliptical(4, 0.06, 0.04, LENGTH - 0.06)], vec![]),
        ),
        ("free-form", rocket(vec![free_form(3, pts, LENGTH - 0.07)], vec![])),
        ("tube", rocket(vec![], vec![tubes])),
    ] {
        for mach in [0.3, 1.2, 2.5] {
            let (cn90, _) = normal_force(&g, &reference(), mach, PI / 2.0).unwrap();
            let slope = point(&g, mach).cn_alpha_per_rad;
            let h = 0.01f64.to_radians();
            let bound = 2.0 * (slope + 2.0 * cn90) * h;
            let mut prev = normal_force(&g, &reference(), mach, 0.0).unwrap().0;
            for i in 1..=18000 {
                let (cn, cp) = normal_force(&g, &reference(), mach, i as f64 * h).unwrap();
                // >= 0 up to the rounding of sin(pi) ~ 1e-16 at 180 deg.
                assert!(
                    cn >= -1e-12 && cn.is_finite(),
                    "{what} Mach {mach}, {} deg: {cn}",
                    i as f64 / 100.0
                );
                assert!((0.0..=LENGTH).contains(&cp), "{what}: cp {cp}");
                assert!(
                    (cn - prev).abs() <= bound,
                    "{what} Mach {mach}: jump {} at {} deg",
                    cn - prev,
                    i as f64 / 100.0
                );
                prev = cn;
            }
        }
    }
}

/// The fin-fin interference of N09 eq. 3.54 counts the fins around the body
/// at one station: two 3-fin sets at the same station are a 6-fin set (factor
/// 0.913 on each), while a 2-fin canard set far forward leaves a 3-fin tail at
/// factor 1 (it counted all five fins, 0.948, before). 1e-12: the same
/// Diederich slope scaled by the eq. 3.54 factors.
#[test]
fn fin_interference_counts_the_fins_at_one_station() {
    let tail =
        |count| FinSetGeometry::trapezoidal(count, 0.05, 0.03, 0.03, 0.02, 0.002, LENGTH - 0.05, FinProfile::Square);
    let canards = FinSetGeometry::trapezoidal(2, 0.02, 0.01, 0.01, 0.005, 0.001, 0.12, FinProfile::Square);
    let m = 0.3;
    let alone = point(&rocket(vec![tail(3)], vec![]), m).cn_alpha_fins_per_rad;
    let six = point(&rocket(vec![tail(6)], vec![]), m).cn_alpha_fins_per_rad;
    let two_threes = point(&rocket(vec![tail(3), tail(3)], vec![]), m).cn_alpha_fins_per_rad;
    assert!(
        rel(six, 2.0 * alone * 0.913) < 1e-12,
        "{six} vs {}",
        2.0 * alone * 0.913
    );
    assert!(rel(two_threes, six) < 1e-12);
    let with_canards = point(&rocket(vec![tail(3), canards.clone()], vec![]), m);
    let canards_alone = point(&rocket(vec![canards], vec![]), m).cn_alpha_fins_per_rad;
    assert!(rel(with_canards.cn_alpha_fins_per_rad, alone + canards_alone) < 1e-12);
}
