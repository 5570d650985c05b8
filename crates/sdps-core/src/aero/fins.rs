//! The aerodynamics of fin sets: planar fins of any planform (Barrowman 1967
//! as extended by Niskanen 2009, "N09", §3.2.2 and §3.3) and tube fins
//! (OpenRocket's TubeFinSetCalc and TubeCalc, after Ribner 1947).
//!
//! Each set is prepared once from its geometry; its slope, CP, roll
//! coefficients and drag are then functions of the Mach number. Slopes are
//! per rad on the reference area; roll coefficients on the reference area
//! and diameter d: `roll_forcing` is the roll-moment coefficient at zero roll
//! rate (positive cant: positive moment about +x, nose forward), `clp` the
//! damping derivative per unit p d / 2V.

use std::f64::consts::PI;

use super::geometry::{FinProfile, FinSetGeometry, TubeFinSetGeometry};
use super::laws::{base_drag, cp_fraction, rounded_le_drag, stagnation_drag, transonic};
use super::protuberances::tube_pressure_drag;
use crate::vehicle::FinPlanform;

/// Normal-force coefficient of a low-aspect-ratio flat plate broadside to the
/// flow, on its planform (Hoerner, *Fluid-Dynamic Drag*, 1965, p. 3-16: 1.17 to 1.2).
pub(crate) const PLATE_CN_90: f64 = 1.2;
/// Crossflow drag coefficient of a circular cylinder on its side area
/// (subcritical Reynolds number; Hoerner 1965, p. 3-9: about 1.2).
pub(crate) const CYLINDER_CN_90: f64 = 1.2;

/// Fin-fin interference of N09 eq. 3.54 for the total number of fins.
fn interference(total_fins: u32) -> f64 {
    match total_fins {
        0..=4 => 1.0,
        5 => 0.948,
        6 => 0.913,
        7 => 0.854,
        8 => 0.810,
        _ => 0.750,
    }
}

/// A planar fin set, prepared.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PlanarFins {
    /// Index of the component it belongs to.
    pub owner: usize,
    pub n: f64,
    pub area: f64,
    pub span: f64,
    pub cos_mid_sweep: f64,
    /// Span average of cos^2(Gamma_LE).
    pub le_cos2: f64,
    pub mac: f64,
    /// MAC leading edge, m aft of the nose tip.
    pub x_mac_le: f64,
    /// Y_MAC, m from the root.
    pub y_mac: f64,
    /// Planform centroid station (crossflow term), m aft of the nose tip.
    pub x_centroid: f64,
    pub aspect: f64,
    /// Body interference K_T(B) times the fin-count factor.
    pub factor: f64,
    /// int c (r_t + y)^2 dy over one fin (N09 eq. 3.69).
    pub roll_integral: f64,
    /// Body radius at the root, m.
    pub r_t: f64,
    pub thickness: f64,
    pub profile: FinProfile,
    /// Surface roughness height, m.
    pub roughness: f64,
    pub cant_rad: f64,
}

impl PlanarFins {
    /// `outline` is the set's checked planform, `r_t` the body radius at the
    /// root mid-chord, `total_fins` the number of fins around the body at this
    /// set's station (this set's and those overlapping it, for the fin-fin interference).
    pub fn new(
        g: &FinSetGeometry,
        outline: &FinPlanform,
        r_t: f64,
        total_fins: u32,
        default_roughness: f64,
        owner: usize,
    ) -> Self {
        let p = outline.integrals();
        let s = p.span_m;
        // Fin count: sum sin^2 = N/2 for N >= 3 (eq. 3.53; roll-averaged for N = 1, 2),
        // with the fin-fin interference of eq. 3.54, and K_T(B) (eq. 3.55).
        let ktb = 1.0 + r_t / (s + r_t);
        PlanarFins {
            owner,
            n: g.count as f64,
            area: p.area_m2,
            span: s,
            cos_mid_sweep: p.cos_mid_chord_sweep,
            le_cos2: p.leading_edge_cos2_mean,
            mac: p.mac_length_m,
            x_mac_le: g.position_m + p.mac_leading_edge_m,
            y_mac: p.mac_span_position_m,
            x_centroid: g.position_m + p.centroid_x_m,
            aspect: p.aspect_ratio(),
            factor: g.count as f64 / 2.0 * interference(total_fins) * ktb,
            roll_integral: outline.roll_integral_m5(r_t),
            r_t,
            thickness: g.thickness_m,
            profile: g.profile,
            roughness: g.roughness_m.unwrap_or(default_roughness),
            cant_rad: g.cant_deg.unwrap_or(0.0).to_radians(),
        }
    }

    /// Normal-force slope of one fin on the reference area, per rad: Diederich's
    /// subsonic relation (N09 eq. 3.40) to Mach 0.9, the first-order Busemann
    /// (Ackeret) flat-plate slope 4/beta on the fin area from Mach 1.5 (Barrowman
    /// 1967; N09 eqs. 3.41-3.47: the pressure coefficient of each face is
    /// K1 eta + K2 eta^2 + K3 eta^3 with K1 = 2/beta; the K2 terms cancel between
    /// the faces of a flat plate), a Hermite blend between.
    pub fn cn_alpha_one(&self, m: f64, a_ref: f64) -> f64 {
        let sub = |mm: f64| {
            let beta = (1.0 - mm * mm).max(1e-6).sqrt();
            let k = beta * self.span * self.span / (self.area * self.cos_mid_sweep);
            2.0 * PI * self.span * self.span / a_ref / (1.0 + (1.0 + k * k).sqrt())
        };
        let sup = |mm: f64| self.area / a_ref * 4.0 / (mm * mm - 1.0).max(1e-6).sqrt();
        transonic(m, 0.9, 1.5, sub, sup)
    }

    /// The set's normal-force slope (interference included), per rad.
    pub fn cn_alpha(&self, m: f64, a_ref: f64) -> f64 {
        self.factor * self.cn_alpha_one(m, a_ref)
    }

    /// CP station: the MAC leading edge plus the Mach-dependent fraction of the MAC.
    pub fn cp_station(&self, m: f64) -> f64 {
        self.x_mac_le + cp_fraction(self.aspect, m) * self.mac
    }

    /// Roll forcing at zero roll rate, N09 eq. 3.66: C_lf = N (Y_MAC + r_t)
    /// (CN_alpha)_1 delta / d, "applicable for both subsonic and supersonic
    /// speeds" with the (CN_alpha)_1 of each regime. Like N09, without the
    /// body interference (OpenRocket's FinSetCalc multiplies by K_T(B)).
    pub fn roll_forcing(&self, m: f64, a_ref: f64, d: f64) -> f64 {
        self.n * (self.y_mac + self.r_t) * self.cn_alpha_one(m, a_ref) * self.cant_rad / d
    }

    /// Roll damping per unit p d / 2V: -2 N a int c (r_t + y)^2 dy / (A_ref d^2)
    /// by strip theory (N09 eqs. 3.68-3.70). Each strip carries the
    /// two-dimensional slope a of N09: 2 pi / beta subsonic (eq. 3.38 as used in
    /// eq. 3.69) and the linear supersonic strip slope 4 / beta (the K1 = 2/beta
    /// term of eq. 3.41 on both faces), faired between Mach 0.9 and 1.5 as the
    /// fin slope is (where 2 pi / beta diverges). The three-dimensional slope of
    /// the whole fin would damp about 4 times less than this and than
    /// OpenRocket's stored roll of simulation-extensions.ork
    /// (docs/validation/aerodynamics-openrocket.md, "Roll").
    pub fn clp(&self, m: f64, a_ref: f64, d: f64) -> f64 {
        let strip_slope = transonic(
            m,
            0.9,
            1.5,
            |mm| 2.0 * PI / (1.0 - mm * mm).max(1e-6).sqrt(),
            |mm| 4.0 / (mm * mm - 1.0).max(1e-6).sqrt(),
        );
        -2.0 * self.n * strip_slope * self.roll_integral / (a_ref * d * d)
    }

    /// Wetted area with the thickness correction (1 + 2 t / MAC), both faces
    /// of every fin (N09 eq. 3.85), m^2.
    pub fn wetted_area(&self) -> f64 {
        (1.0 + 2.0 * self.thickness / self.mac) * 2.0 * self.n * self.area
    }

    /// Leading edge by the crossflow principle (eq. 3.91, with the span
    /// average of cos^2 Gamma_LE), trailing edge as base drag (eq. 3.92), on
    /// the frontal area N t s (eq. 3.93).
    pub fn pressure_drag(&self, m: f64, a_ref: f64) -> f64 {
        let le_perp = match self.profile {
            FinProfile::Square => stagnation_drag(m),
            FinProfile::Rounded | FinProfile::Airfoil => rounded_le_drag(m),
        };
        let te = match self.profile {
            FinProfile::Square => base_drag(m),
            FinProfile::Rounded => base_drag(m) / 2.0,
            FinProfile::Airfoil => 0.0,
        };
        (le_perp * self.le_cos2 + te) * self.n * self.thickness * self.span / a_ref
    }

    /// Broadside normal force on the reference area (times sin^2 alpha), at the centroid.
    pub fn crossflow(&self, a_ref: f64) -> f64 {
        PLATE_CN_90 * self.n / 2.0 * self.area / a_ref
    }
}

/// A tube fin set, prepared (OpenRocket's TubeFinSetCalc, per tube; the set
/// is `n` tubes, each an axisymmetric ring whose normal force does not
/// depend on the roll angle).
#[derive(Debug, Clone, Copy)]
pub(crate) struct TubeFins {
    pub owner: usize,
    pub n: f64,
    pub length: f64,
    pub r_o: f64,
    pub r_i: f64,
    /// Fore end, m aft of the nose tip.
    pub x0: f64,
    /// Radius of the tubes' axes, m.
    pub axis_radius: f64,
    /// CN_alpha of one tube times A_ref: Ribner's ring airfoil (Ribner, "The
    /// ring airfoil in nonaxial flow", J. Aero. Sci. 14(9), 1947, eq. 5, as
    /// OpenRocket's TubeFinSetCalc): 2 pi^2 r_i L A'/(1 + A') with
    /// A = 2 r_i / L and A' = 2 A / pi.
    pub cna_area: f64,
    /// Aspect ratio 2 r_i / L (for the supersonic CP).
    pub aspect: f64,
    /// One tube's wetted area: its outer surface outside the interstice with
    /// the body, less the body surface it covers (OpenRocket), m^2.
    pub wetted: f64,
    /// The gap between a tube, the body and the tangent lines (OpenRocket's
    /// "interstice"), m^2: stagnation plus base drag on it.
    pub interstice: f64,
    pub roughness: f64,
    pub cant_rad: f64,
}

impl TubeFins {
    pub fn new(g: &TubeFinSetGeometry, r_b: f64, default_roughness: f64, owner: usize) -> Self {
        let (l, r_o, r_i) = (g.length_m, g.outer_diameter_m / 2.0, g.inner_diameter_m / 2.0);
        let aspect = 2.0 * r_i / l;
        let a_prime = 2.0 * aspect / PI;
        // The right triangle (body centre, tangent point, tube centre) of
        // hypotenuse r_b + r_o and leg r_o, mirrored on the hypotenuse: its
        // area less the tube's and the body's sectors is the interstice.
        let leg = ((r_b + r_o).powi(2) - r_o * r_o).sqrt();
        let theta1 = (r_o / (r_o + r_b)).acos();
        let theta2 = PI / 2.0 - theta1;
        let interstice = leg * r_o - r_o * r_o * theta1 - r_b * r_b * theta2;
        let outer = l * 2.0 * (PI - theta1) * r_o;
        let masked = l * 2.0 * theta2 * r_b;
        TubeFins {
            owner,
            n: g.count as f64,
            length: l,
            r_o,
            r_i,
            x0: g.position_m,
            axis_radius: r_b + r_o,
            cna_area: 2.0 * (a_prime / (1.0 + a_prime)) * PI * PI * r_i * l,
            aspect,
            wetted: outer - masked,
            interstice,
            roughness: g.roughness_m.unwrap_or(default_roughness),
            cant_rad: g.cant_deg.unwrap_or(0.0).to_radians(),
        }
    }

    /// One tube's slope on the reference area, per rad (Mach-independent, as
    /// OpenRocket's).
    pub fn cn_alpha_one(&self, a_ref: f64) -> f64 {
        self.cna_area / a_ref
    }

    /// The set's slope, per rad.
    pub fn cn_alpha(&self, a_ref: f64) -> f64 {
        self.n * self.cn_alpha_one(a_ref)
    }

    /// CP: the tube's chord fraction of [`cp_fraction`] with A = 2 r_i / L,
    /// kept within 1/4..1/2 of the length: the empirical supersonic law is
    /// singular at A beta = 1/2, which short tubes reach (OpenRocket's
    /// transonic polynomial for tubes is never initialised and puts the CP at
    /// the tube's fore end between Mach 0.5 and 2).
    pub fn cp_station(&self, m: f64) -> f64 {
        let f = cp_fraction(self.aspect, m);
        self.x0 + if f.is_finite() { f.clamp(0.25, 0.5) } else { 0.5 } * self.length
    }

    /// Roll forcing at zero roll rate: each tube's normal force at the cant
    /// angle acting at its axis radius R = r_b + r_o: N R CN_alpha,1 delta / d
    /// (OpenRocket's form, which fixes the cant of tube fins at 0).
    pub fn roll_forcing(&self, a_ref: f64, d: f64) -> f64 {
        self.n * self.axis_radius * self.cn_alpha_one(a_ref) * self.cant_rad / d
    }

    /// Roll damping per unit p d / 2V: each tube sees the incidence p R / V at
    /// radius R, so C_l = -N CN_alpha,1 R^2 p / (V d) = -2 N CN_alpha,1 (R/d)^2
    /// (p d / 2V). (OpenRocket's TubeFinSetCalc has R where R^2 belongs.)
    pub fn clp(&self, a_ref: f64, d: f64) -> f64 {
        -2.0 * self.n * self.cn_alpha_one(a_ref) * (self.axis_radius / d).powi(2)
    }

    /// Friction area: every tube's wetted area, m^2 (no body fineness correction).
    pub fn wetted_area(&self) -> f64 {
        self.n * self.wetted
    }

    /// Pressure drag of the set (OpenRocket's TubeFinSetCalc): each tube as a
    /// tube in the flow ([`tube_pressure_drag`]) plus stagnation and base drag
    /// on the interstice.
    pub fn pressure_drag(&self, m: f64, speed_m_s: f64, kinematic_viscosity: f64, a_ref: f64) -> f64 {
        let tube = tube_pressure_drag(
            m,
            speed_m_s,
            kinematic_viscosity,
            self.roughness,
            self.length,
            self.r_o,
            self.r_i,
            a_ref,
        );
        self.n * (tube + (stagnation_drag(m) + base_drag(m)) * self.interstice / a_ref)
    }

    /// Broadside normal force on the reference area (times sin^2 alpha): the
    /// side area of every tube, at the tubes' mid-length.
    pub fn crossflow(&self, a_ref: f64) -> f64 {
        CYLINDER_CN_90 * self.n * self.length * 2.0 * self.r_o / a_ref
    }
}
