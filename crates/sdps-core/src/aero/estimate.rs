//! Empirical aerodynamics from the geometry: the component build-up of
//! Barrowman (1967) as extended in the OpenRocket technical documentation
//! (S. Niskanen, *Development of an Open Source model rocket simulation
//! software*, M.Sc. thesis, Helsinki University of Technology, 2009; "N09"
//! below, equation numbers of its ch. 3), with a stated model for high
//! angles of attack. Every formula names its source; docs/models/aerodynamics.md
//! collects them.
//!
//! Output: a table on (Mach, total alpha 0..180 deg, motor state) with
//! `ca` (power off / on), `cn`, `cp_station_m`, and the damping derivatives
//! `clp`, `cmq`, `cnr`, in the sdps format.

use super::geometry::{AeroGeometry, FinProfile, Segment};
use super::grid::{ALPHA, MACH, THRUST};
use super::table::{AeroTable, Coef, Rows};
use crate::env::StandardAtmosphere;
use crate::error::{SdpsError, SdpsResult};
use std::f64::consts::PI;
use std::path::Path;

/// Galejs' body-lift constant K (N09 eq. 3.26; Hoerner, *Fluid-Dynamic Lift*, p. 3-11).
const BODY_LIFT_K: f64 = 1.1;
/// Normal-force coefficient of a low-aspect-ratio flat plate broadside to the
/// flow, on its planform (Hoerner, *Fluid-Dynamic Drag*, 1965, p. 3-16: 1.17 to 1.2).
const PLATE_CN_90: f64 = 1.2;
/// Lowest Mach number at which the skin friction is evaluated: below it the
/// Reynolds number of a few m/s would give the laminar-limit friction of a
/// vehicle standing still (N09 eq. 3.81), which no flight sees.
const MIN_FRICTION_MACH: f64 = 0.05;

/// Where the estimate is tabulated.
#[derive(Debug, Clone, PartialEq)]
pub struct EstimateGrid {
    pub mach: Vec<f64>,
    /// Total angle of attack nodes, deg (0..180).
    pub alpha_deg: Vec<f64>,
    /// Altitude whose air sets the Reynolds number (via the speed of sound and viscosity), m.
    pub altitude_m: f64,
}

impl Default for EstimateGrid {
    fn default() -> Self {
        EstimateGrid {
            mach: vec![
                0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.3, 1.4, 1.5, 1.75,
                2.0, 2.5, 3.0, 3.5, 4.0, 5.0,
            ],
            alpha_deg: vec![
                0.0, 1.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0, 60.0, 75.0, 90.0, 105.0,
                120.0, 135.0, 150.0, 165.0, 180.0,
            ],
            altitude_m: 0.0,
        }
    }
}

/// The references of the coefficients and the CG the damping is taken about.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    pub area_m2: f64,
    pub diameter_m: f64,
    /// Station of the CG for Cmq and Cnr, m aft of the tip.
    pub cg_station_m: f64,
}

/// Zero-alpha drag by source, on the reference area.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DragBreakdown {
    pub friction: f64,
    pub nose_pressure: f64,
    pub transition_pressure: f64,
    pub fin_pressure: f64,
    pub base_power_off: f64,
    pub base_power_on: f64,
}

impl DragBreakdown {
    pub fn power_off(&self) -> f64 {
        self.friction + self.nose_pressure + self.transition_pressure + self.fin_pressure + self.base_power_off
    }
    pub fn power_on(&self) -> f64 {
        self.power_off() - self.base_power_off + self.base_power_on
    }
}

/// The estimate at one Mach number (zero incidence).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MachPoint {
    pub mach: f64,
    pub drag: DragBreakdown,
    pub cn_alpha_per_rad: f64,
    pub cp_station_m: f64,
    pub cn_alpha_fins_per_rad: f64,
    pub clp: f64,
    pub cmq: f64,
}

/// A table and its per-Mach summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    pub table: AeroTable,
    pub points: Vec<MachPoint>,
}

/// A body component with a potential-flow normal force (nose, transition).
#[derive(Debug, Clone, Copy)]
struct BodyLift {
    cn_alpha: f64,
    x_cp: f64,
}

/// Fin-set quantities that do not depend on the flow.
#[derive(Debug, Clone, Copy)]
struct Fins {
    n: f64,
    area: f64,
    span: f64,
    cos_mid_sweep: f64,
    cos_le_sweep: f64,
    mac: f64,
    x_mac_le: f64,
    /// Planform centroid station (crossflow term).
    x_centroid: f64,
    aspect: f64,
    /// Body interference K_T(B) times the fin-count factor.
    factor: f64,
    /// Sum c xi^2 dxi over one fin (N09 eq. 3.70).
    roll_integral: f64,
    thickness: f64,
    profile: FinProfile,
    /// Surface roughness height, m.
    roughness: f64,
}

/// The geometry prepared once for all flow conditions.
struct Prepared {
    segments: Vec<Segment>,
    length: f64,
    d_max: f64,
    lifts: Vec<BodyLift>,
    /// Body planform area and its centroid (body-lift term).
    plan_area: f64,
    plan_x: f64,
    fins: Vec<Fins>,
    wet_body: f64,
    /// The body's wetted area by surface roughness: (roughness, area), nose first.
    wet_body_by_roughness: Vec<(f64, f64)>,
    nose_base_area: f64,
    nose_joint_angle: f64,
    nose_half_angle: f64,
    base_area: f64,
    exit_area: f64,
    roughness: f64,
}

/// Simpson's rule on n (even) panels.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// Cubic Hermite blend between (x0, y0, slope d0) and (x1, y1, slope d1).
fn hermite(x: f64, x0: f64, y0: f64, d0: f64, x1: f64, y1: f64, d1: f64) -> f64 {
    let h = x1 - x0;
    let t = ((x - x0) / h).clamp(0.0, 1.0);
    let (t2, t3) = (t * t, t * t * t);
    (2.0 * t3 - 3.0 * t2 + 1.0) * y0 + (t3 - 2.0 * t2 + t) * h * d0 + (-2.0 * t3 + 3.0 * t2) * y1 + (t3 - t2) * h * d1
}

/// Blends a subsonic law below `lo` with a supersonic law above `hi` by a
/// cubic Hermite in Mach matching values and slopes (N09 §3.1.2 treats the
/// transonic region "by some suitable interpolation function").
fn transonic(m: f64, lo: f64, hi: f64, sub: impl Fn(f64) -> f64, sup: impl Fn(f64) -> f64) -> f64 {
    if m <= lo {
        return sub(m);
    }
    if m >= hi {
        return sup(m);
    }
    let e = 1e-4;
    let d0 = (sub(lo) - sub(lo - e)) / e;
    let d1 = (sup(hi + e) - sup(hi)) / e;
    hermite(m, lo, sub(lo), d0, hi, sup(hi), d1)
}

/// Base drag coefficient on the base area (N09 eq. 3.94, from Fleeman/"[18] p. 23").
pub fn base_drag(m: f64) -> f64 {
    if m < 1.0 {
        0.12 + 0.13 * m * m
    } else {
        0.25 / m
    }
}

/// Stagnation-pressure drag of a blunt face on its frontal area (N09 eqs. B.1-B.2).
fn stagnation_drag(m: f64) -> f64 {
    let q_ratio = if m < 1.0 {
        1.0 + m * m / 4.0 + m.powi(4) / 40.0
    } else {
        1.84 - 0.76 / (m * m) + 0.166 / m.powi(4) + 0.035 / m.powi(6)
    };
    0.85 * q_ratio
}

/// Rounded leading-edge drag on the leading-edge frontal area (N09 eq. 3.89, Barrowman 1967).
fn rounded_le_drag(m: f64) -> f64 {
    if m < 0.9 {
        (1.0 - m * m).powf(-0.417) - 1.0
    } else if m < 1.0 {
        1.0 - 1.785 * (m - 0.9)
    } else {
        1.214 - 0.502 / (m * m) + 0.1095 / m.powi(4)
    }
}

/// Pressure drag of a conical forebody of half-angle eps on its base area:
/// 0.8 sin^2(phi) subsonic for a joint angle phi (N09 eq. 3.86, Hoerner p. 3-12);
/// 2.1 sin^2 eps + 0.5 sin eps / sqrt(M^2 - 1) from Mach 1.3 (the cone
/// relation of N09 App. B, after Hoerner p. 16-18); a Hermite blend between.
fn forebody_pressure_drag(m: f64, joint_angle: f64, half_angle: f64) -> f64 {
    let sub = 0.8 * joint_angle.sin().powi(2);
    let sup = |mm: f64| 2.1 * half_angle.sin().powi(2) + 0.5 * half_angle.sin() / (mm * mm - 1.0).sqrt();
    if m <= 0.8 {
        sub
    } else if m >= 1.3 {
        sup(m)
    } else {
        let t = (m - 0.8) / 0.5;
        sub + (sup(1.3) - sub) * t * t * (3.0 - 2.0 * t)
    }
}

/// Skin-friction coefficient with compressibility and roughness (N09 eqs. 3.78-3.84).
pub fn skin_friction(reynolds: f64, m: f64, roughness_m: f64, length_m: f64) -> f64 {
    if reynolds < 1e4 {
        return 1.48e-2;
    }
    let turb = 1.0 / (1.50 * reynolds.ln() - 5.6).powi(2);
    let sub_c = 1.0 - 0.1 * m * m;
    let sup_turb = 1.0 / (1.0 + 0.15 * m * m).powf(0.58);
    let sup_rough = 1.0 / (1.0 + 0.18 * m * m);
    // Subsonic below Mach 0.9, supersonic above 1.1, linear between (no jump at Mach 1).
    let blend = |a: f64, b: f64| {
        let t = ((m - 0.9) / 0.2).clamp(0.0, 1.0);
        a + t * (b - a)
    };
    let turb_c = turb * blend(sub_c, sup_turb);
    if roughness_m <= 0.0 {
        return turb_c;
    }
    let ratio = roughness_m / length_m;
    let re_crit = 51.0 * ratio.powf(-1.039);
    if reynolds > re_crit {
        let rough_c = 0.032 * ratio.powf(0.2) * blend(sub_c, sup_rough);
        rough_c.max(turb_c)
    } else {
        turb_c
    }
}

impl Prepared {
    fn new(g: &AeroGeometry, r: &Reference) -> Self {
        let segments = g.segments();
        let length = g.length_m();
        let cone = g.nose.cone();
        let ln = g.nose.length_m;
        let rn = g.nose.diameter_m / 2.0;
        let area = |r: f64| PI * r * r;
        let mut lifts = Vec::new();
        // Nose: CN_alpha = 2 A(l) / A_ref (N09 eq. 3.19); X = (l A(l) - V) / (A(l) - A(0)) (eq. 3.28).
        let nose_volume = simpson(|x| area(cone.radius_m(x)), 0.0, ln, 400);
        lifts.push(BodyLift {
            cn_alpha: 2.0 * area(rn) / r.area_m2,
            x_cp: (ln * area(rn) - nose_volume) / area(rn),
        });
        let mut wet_body = simpson(
            |x| {
                let h = 1e-6 * ln;
                let slope = (cone.radius_m((x + h).min(ln)) - cone.radius_m((x - h).max(0.0))) / (2.0 * h);
                2.0 * PI * cone.radius_m(x) * (1.0 + slope * slope).sqrt()
            },
            1e-6 * ln,
            ln,
            400,
        );
        let mut wet_body_by_roughness = vec![(segments[0].roughness_m, wet_body)];
        let mut plan_area = simpson(|x| 2.0 * cone.radius_m(x), 0.0, ln, 400);
        let mut plan_moment = simpson(|x| x * 2.0 * cone.radius_m(x), 0.0, ln, 400);
        for s in segments.iter().skip(1) {
            let l = s.x1 - s.x0;
            if (s.r1 - s.r0).abs() > 1e-12 {
                // Conical transition: same relations, volume of a frustum.
                let v = PI * l * (s.r0 * s.r0 + s.r0 * s.r1 + s.r1 * s.r1) / 3.0;
                let da = area(s.r1) - area(s.r0);
                lifts.push(BodyLift {
                    cn_alpha: 2.0 * da / r.area_m2,
                    x_cp: s.x0 + (l * area(s.r1) - v) / da,
                });
            }
            let wet = PI * (s.r0 + s.r1) * (l * l + (s.r1 - s.r0).powi(2)).sqrt();
            wet_body += wet;
            match wet_body_by_roughness.last_mut() {
                Some(last) if last.0 == s.roughness_m => last.1 += wet,
                _ => wet_body_by_roughness.push((s.roughness_m, wet)),
            }
            plan_area += l * (s.r0 + s.r1);
            // Centroid of a trapezoid of parallel sides 2 r0, 2 r1.
            let xc = s.x0 + l * (s.r0 + 2.0 * s.r1) / (3.0 * (s.r0 + s.r1).max(1e-300));
            plan_moment += l * (s.r0 + s.r1) * xc;
        }
        let total_fins: u32 = g.fins.iter().map(|f| f.count).sum();
        let fins = g
            .fins
            .iter()
            .map(|f| {
                let (cr, ct, s, xt) = (f.root_chord_m, f.tip_chord_m, f.span_m, f.sweep_m);
                let area = s * (cr + ct) / 2.0;
                let mid = (xt + ct / 2.0 - cr / 2.0).atan2(s);
                let le = xt.atan2(s);
                // MAC of a trapezoid (N09 eqs. 3.30-3.34).
                let mac = 2.0 / 3.0 * (cr + ct - cr * ct / (cr + ct));
                let x_mac_le = f.position_m + xt * (cr + 2.0 * ct) / (3.0 * (cr + ct));
                // Planform centroid (chordwise), for the crossflow term.
                let x_centroid =
                    f.position_m + (cr * cr + cr * ct + ct * ct + xt * (cr + 2.0 * ct)) / (3.0 * (cr + ct));
                let rt = g.radius_at_m(f.position_m + cr / 2.0);
                // Fin count: sum sin^2 = N/2 for N >= 3 (eq. 3.53; roll-averaged for N = 1, 2),
                // with the fin-fin interference of eq. 3.54, and K_T(B) (eq. 3.55).
                let interference = match total_fins {
                    0..=4 => 1.0,
                    5 => 0.948,
                    6 => 0.913,
                    7 => 0.854,
                    8 => 0.810,
                    _ => 0.750,
                };
                let ktb = 1.0 + rt / (s + rt);
                Fins {
                    n: f.count as f64,
                    area,
                    span: s,
                    cos_mid_sweep: mid.cos(),
                    cos_le_sweep: le.cos(),
                    mac,
                    x_mac_le,
                    x_centroid,
                    aspect: 2.0 * s * s / area,
                    factor: f.count as f64 / 2.0 * interference * ktb,
                    roll_integral: (cr + ct) / 2.0 * rt * rt * s
                        + (cr + 2.0 * ct) / 3.0 * rt * s * s
                        + (cr + 3.0 * ct) / 12.0 * s.powi(3),
                    thickness: f.thickness_m,
                    profile: f.profile,
                    roughness: f.roughness_m.unwrap_or(g.roughness_m),
                }
            })
            .collect();
        let last = segments.last().expect("a nose");
        Prepared {
            length,
            d_max: g.max_diameter_m(),
            lifts,
            plan_area,
            plan_x: plan_moment / plan_area,
            fins,
            wet_body,
            wet_body_by_roughness,
            nose_base_area: area(rn),
            nose_joint_angle: cone.slope(ln).atan(),
            nose_half_angle: rn.atan2(ln),
            base_area: area(last.r1),
            exit_area: PI * g.nozzle_exit_diameter_m.powi(2) / 4.0,
            roughness: g.roughness_m,
            segments,
        }
    }

    /// Normal-force slope of one fin on the reference area, per rad: Diederich's
    /// subsonic relation (N09 eq. 3.40) to Mach 0.9, the first-order Busemann
    /// (Ackeret) flat-plate slope 4/beta on the fin area from Mach 1.5 (Barrowman
    /// 1967; N09 eqs. 3.41-3.47: the pressure coefficient of each face is
    /// K1 eta + K2 eta^2 + K3 eta^3 with K1 = 2/beta; the K2 terms cancel between
    /// the faces of a flat plate), a Hermite blend between.
    fn fin_cn_alpha_one(&self, f: &Fins, m: f64, a_ref: f64) -> f64 {
        let sub = |mm: f64| {
            let beta = (1.0 - mm * mm).max(1e-6).sqrt();
            let k = beta * f.span * f.span / (f.area * f.cos_mid_sweep);
            2.0 * PI * f.span * f.span / a_ref / (1.0 + (1.0 + k * k).sqrt())
        };
        let sup = |mm: f64| f.area / a_ref * 4.0 / (mm * mm - 1.0).max(1e-6).sqrt();
        transonic(m, 0.9, 1.5, sub, sup)
    }

    /// Fin centre of pressure along the MAC: 1/4 below Mach 0.5, the empirical
    /// (A beta - 0.67) / (2 A beta - 1) above Mach 2 (N09 eq. 3.35, Fleeman),
    /// a cubic Hermite between (N09 uses a quintic with the same end values).
    fn fin_cp(&self, f: &Fins, m: f64) -> f64 {
        let sup = |mm: f64| {
            let ab = f.aspect * (mm * mm - 1.0).sqrt();
            (ab - 0.67) / (2.0 * ab - 1.0)
        };
        let rel = if m <= 0.5 {
            0.25
        } else if m >= 2.0 {
            sup(m)
        } else {
            let d1 = (sup(2.0 + 1e-4) - sup(2.0)) / 1e-4;
            hermite(m, 0.5, 0.25, 0.0, 2.0, sup(2.0), d1)
        };
        f.x_mac_le + rel * f.mac
    }

    /// Total normal force and centre of pressure at total angle of attack alpha.
    ///
    /// High-alpha model (stated): body components carry their slender-body
    /// slope as CN_alpha sin(2a)/2 cos(a/2) (Jorgensen, NASA TR R-474, 1977)
    /// plus the viscous crossflow K A_plan/A_ref sin^2 a at the planform
    /// centroid (N09 eq. 3.26); fins carry CN_alpha sin(a)|cos(a)| (the linear
    /// lift, vanishing broadside and reversing with the flow) plus a flat-plate
    /// crossflow 1.2 (N/2) A_fin/A_ref sin^2 a at the fin centroid. Below ~10
    /// deg this is Barrowman's linear result; at 90 deg it is the crossflow drag.
    fn normal_force(&self, m: f64, alpha: f64, a_ref: f64) -> (f64, f64) {
        let (sa, ca) = alpha.sin_cos();
        let body_shape = 0.5 * (2.0 * alpha).sin() * (alpha / 2.0).cos();
        let cross = sa * sa;
        let mut cn = 0.0;
        let mut moment = 0.0;
        let mut slope = 0.0;
        let mut slope_moment = 0.0;
        for l in &self.lifts {
            cn += l.cn_alpha * body_shape;
            moment += l.cn_alpha * body_shape * l.x_cp;
            slope += l.cn_alpha;
            slope_moment += l.cn_alpha * l.x_cp;
        }
        let body = BODY_LIFT_K * self.plan_area / a_ref * cross;
        cn += body;
        moment += body * self.plan_x;
        for f in &self.fins {
            let cna = f.factor * self.fin_cn_alpha_one(f, m, a_ref);
            let xf = self.fin_cp(f, m);
            let lin = cna * sa * ca.abs();
            let plate = PLATE_CN_90 * f.n / 2.0 * f.area / a_ref * cross;
            cn += lin + plate;
            moment += lin * xf + plate * f.x_centroid;
            slope += cna;
            slope_moment += cna * xf;
        }
        let cp = if cn.abs() > 1e-9 * slope.max(1.0) {
            moment / cn
        } else {
            slope_moment / slope
        };
        (cn, cp.clamp(0.0, self.length))
    }

    /// Zero-alpha drag build-up (N09 §3.4).
    fn drag(&self, m: f64, speed_of_sound: f64, kinematic_viscosity: f64, a_ref: f64) -> DragBreakdown {
        let mf = m.max(MIN_FRICTION_MACH);
        let re = mf * speed_of_sound * self.length / kinematic_viscosity;
        let fineness = self.length / self.d_max;
        let fin_wet = |f: &Fins| (1.0 + 2.0 * f.thickness / f.mac) * 2.0 * f.n * f.area;
        // N09 eq. 3.85: body wetted area with (1 + 1/(2 f_B)), fins with (1 + 2 t / MAC),
        // each surface with the friction coefficient of its own roughness (N09
        // §3.4.1: the roughness-limited Cf is taken per component, the Reynolds
        // number on the whole body length).
        let uniform = self.wet_body_by_roughness.iter().all(|w| w.0 == self.roughness)
            && self.fins.iter().all(|f| f.roughness == self.roughness);
        let friction = if uniform {
            let cf = skin_friction(re, mf, self.roughness, self.length);
            let fins: f64 = self.fins.iter().map(fin_wet).sum();
            cf * ((1.0 + 1.0 / (2.0 * fineness)) * self.wet_body + fins) / a_ref
        } else {
            let cf = |k: f64| skin_friction(re, mf, k, self.length);
            let body: f64 = self.wet_body_by_roughness.iter().map(|(k, wet)| cf(*k) * wet).sum();
            let fins: f64 = self.fins.iter().map(|f| cf(f.roughness) * fin_wet(f)).sum();
            ((1.0 + 1.0 / (2.0 * fineness)) * body + fins) / a_ref
        };
        let nose_pressure =
            forebody_pressure_drag(m, self.nose_joint_angle, self.nose_half_angle) * self.nose_base_area / a_ref;
        let mut transition_pressure = 0.0;
        for s in self.segments.iter().skip(1) {
            let (a0, a1) = (PI * s.r0 * s.r0, PI * s.r1 * s.r1);
            let l = s.x1 - s.x0;
            if a1 > a0 + 1e-15 {
                // Shoulder: as a nose cone on the area increase (N09 §3.4.3).
                let eps = (s.r1 - s.r0).atan2(l);
                transition_pressure += forebody_pressure_drag(m, eps, eps) * (a1 - a0) / a_ref;
            } else if a0 > a1 + 1e-15 {
                // Boattail: base drag times (3 - gamma)/2 for 1 < gamma < 3 (N09 eq. 3.88).
                let gamma = l / (2.0 * (s.r0 - s.r1));
                let k = if gamma < 1.0 {
                    1.0
                } else if gamma > 3.0 {
                    0.0
                } else {
                    (3.0 - gamma) / 2.0
                };
                transition_pressure += base_drag(m) * k * (a0 - a1) / a_ref;
            }
        }
        let mut fin_pressure = 0.0;
        for f in &self.fins {
            // Leading edge by the crossflow principle (eq. 3.91), trailing edge as base drag (eq. 3.92).
            let le_perp = match f.profile {
                FinProfile::Square => stagnation_drag(m),
                FinProfile::Rounded | FinProfile::Airfoil => rounded_le_drag(m),
            };
            let te = match f.profile {
                FinProfile::Square => base_drag(m),
                FinProfile::Rounded => base_drag(m) / 2.0,
                FinProfile::Airfoil => 0.0,
            };
            fin_pressure += (le_perp * f.cos_le_sweep.powi(2) + te) * f.n * f.thickness * f.span / a_ref;
        }
        // Base drag; the plume fills the nozzle exit (N09 §3.4.5).
        let base = base_drag(m);
        DragBreakdown {
            friction,
            nose_pressure,
            transition_pressure,
            fin_pressure,
            base_power_off: base * self.base_area / a_ref,
            base_power_on: base * (self.base_area - self.exit_area).max(0.0) / a_ref,
        }
    }

    /// Damping derivatives (per unit omega d / 2V) about the CG station.
    /// Cmq = -2 sum CN_alpha_i ((x_i - x_cg)/d)^2: each component's normal force
    /// at the incidence q (x_i - x_cg)/V the pitch rate induces (quasi-steady tail
    /// damping, Etkin & Reid, *Dynamics of Flight*, 3rd ed., 1996, §5.9).
    /// Clp = -2 N a sum(c xi^2 dxi) / (A_ref d^2) by strip theory (N09 eqs. 3.68-3.70)
    /// with a the fin's three-dimensional slope on its own area.
    fn damping(&self, m: f64, r: &Reference) -> (f64, f64, f64) {
        let d = r.diameter_m;
        let mut cmq = 0.0;
        for l in &self.lifts {
            cmq -= 2.0 * l.cn_alpha * ((l.x_cp - r.cg_station_m) / d).powi(2);
        }
        let mut clp = 0.0;
        let mut cna_fins = 0.0;
        for f in &self.fins {
            let one = self.fin_cn_alpha_one(f, m, r.area_m2);
            let cna = f.factor * one;
            cna_fins += cna;
            cmq -= 2.0 * cna * ((self.fin_cp(f, m) - r.cg_station_m) / d).powi(2);
            let slope_own = one * r.area_m2 / f.area;
            clp -= 2.0 * f.n * slope_own * f.roll_integral / (r.area_m2 * d * d);
        }
        (clp, cmq, cna_fins)
    }
}

/// The estimate at given Mach numbers (zero incidence): drag, slope, CP, damping.
pub fn mach_points(
    geometry: &AeroGeometry,
    reference: &Reference,
    mach: &[f64],
    altitude_m: f64,
) -> SdpsResult<Vec<MachPoint>> {
    geometry.validate("aerodynamics.geometry")?;
    let p = Prepared::new(geometry, reference);
    let air = StandardAtmosphere::standard().at(altitude_m)?;
    let nu = air.viscosity_pa_s / air.density_kg_m3;
    Ok(mach
        .iter()
        .map(|&m| {
            let drag = p.drag(m, air.speed_of_sound_m_s, nu, reference.area_m2);
            let (_, cp) = p.normal_force(m, 0.0, reference.area_m2);
            let (clp, cmq, cna_fins) = p.damping(m, reference);
            let cn_alpha = p.lifts.iter().map(|l| l.cn_alpha).sum::<f64>() + cna_fins;
            MachPoint {
                mach: m,
                drag,
                cn_alpha_per_rad: cn_alpha,
                cp_station_m: cp,
                cn_alpha_fins_per_rad: cna_fins,
                clp,
                cmq,
            }
        })
        .collect())
}

/// Normal-force coefficient and CP at (Mach, total alpha in rad).
pub fn normal_force(geometry: &AeroGeometry, reference: &Reference, mach: f64, alpha_rad: f64) -> (f64, f64) {
    Prepared::new(geometry, reference).normal_force(mach, alpha_rad, reference.area_m2)
}

/// Builds the coefficient table of a geometry. CA(alpha) = CA0 cos(a) |cos(a)|:
/// the axial force follows the axial dynamic pressure q cos^2 a (the
/// independence or crossflow principle, Hoerner 1965 p. 3-11) and reverses
/// with the flow beyond 90 deg.
pub fn estimate_table(geometry: &AeroGeometry, reference: &Reference, grid: &EstimateGrid) -> SdpsResult<Estimate> {
    for (name, nodes, lo, hi) in [
        ("mach", &grid.mach, 0.0, 50.0),
        ("alpha_deg", &grid.alpha_deg, 0.0, 180.0),
    ] {
        if nodes.len() < 2 || nodes.windows(2).any(|w| w[1] <= w[0]) || nodes[0] < lo || nodes[nodes.len() - 1] > hi {
            return Err(SdpsError::invalid(
                format!("estimate grid {name}"),
                format!("{nodes:?}"),
                format!("at least two increasing values in [{lo}, {hi}]"),
            ));
        }
    }
    let points = mach_points(geometry, reference, &grid.mach, grid.altitude_m)?;
    let p = Prepared::new(geometry, reference);
    let mut rows = Rows::new();
    for pt in &points {
        for &a_deg in &grid.alpha_deg {
            let a = a_deg.to_radians();
            let k = a.cos() * a.cos().abs();
            let (cn, cp) = p.normal_force(pt.mach, a, reference.area_m2);
            for (thrust, ca0) in [(0.0, pt.drag.power_off()), (1.0, pt.drag.power_on())] {
                let cols: [(usize, f64); 3] = [(MACH, pt.mach), (ALPHA, a_deg), (THRUST, thrust)];
                for (k_axis, v) in cols {
                    rows.axes[k_axis].get_or_insert_with(Vec::new).push(v);
                }
                for (c, v) in [
                    (Coef::Ca, ca0 * k),
                    (Coef::Cn, cn),
                    (Coef::Cp, cp),
                    (Coef::Clp, pt.clp),
                    (Coef::Cmq, pt.cmq),
                    (Coef::Cnr, pt.cmq),
                ] {
                    rows.coefs[c as usize].get_or_insert_with(Vec::new).push(v);
                }
                rows.lines.push(0);
            }
        }
    }
    let table = AeroTable::from_rows(
        Path::new("(estimated from aerodynamics.geometry)"),
        rows,
        vec!["estimated from the geometry (Barrowman / Niskanen 2009 build-up)".into()],
    )?;
    Ok(Estimate { table, points })
}
