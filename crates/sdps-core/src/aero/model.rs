//! The rocket aerodynamics model that flies a coefficient table.
//!
//! Axisymmetric tables (no sideslip axis, no side-force or moment columns)
//! are read at the total angle of attack alpha_t = atan2(sqrt(v^2 + w^2), u)
//! of the air-relative velocity in body axes. The axial force -q S CA acts
//! along -x and the normal force q S CN in the crossflow plane, opposing the
//! crossflow velocity (v, w), at the centre of pressure. With the wind-axis
//! pair the conversion is (e.g. Niskanen 2009, eq. 3.1 and §3.4.7)
//!
//! ```text
//! CA = CD cos a - CL sin a        CN = CL cos a + CD sin a
//! CD = CA cos a + CN sin a        CL = CN cos a - CA sin a
//! ```
//!
//! A Mach-only `cd` with `cn_alpha_per_rad` keeps its earlier meaning: CD is
//! taken as the axial coefficient (exact at zero incidence, within
//! 1 - cos alpha_t for small angles) and CN = CN_alpha alpha_t.
//!
//! Six-component tables (`beta_deg` axis, or cy/cl_roll/cm_pitch/cn_yaw)
//! are read at the paper's alpha = atan2(w, u), beta = asin(v / V) and give
//! the body force through the paper's Eq. 2; their moment coefficients are
//! about `moment_reference_station_m` and are carried to the CG.
//!
//! The motor state (thrust fraction) is an axis clamped to the table without
//! counting as out of table: the thrust of a curve can exceed its nominal value.

use super::grid::MAX_VALUES;
use super::table::{AeroTable, Coef, ForceSet};
use crate::dynamics::models::{body_force_from_coefficients, damping_moment, AeroInput, AeroModel, AeroSample};
use nalgebra::Vector3;

/// Per-flight multipliers on the coefficient families.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoefficientScale {
    /// Axial force / drag.
    pub cd: f64,
    /// Normal, lift and side force.
    pub cn: f64,
    /// Static moments (through the centre of pressure or the moment columns).
    pub cm: f64,
    /// Damping derivatives.
    pub damping: f64,
}

impl Default for CoefficientScale {
    fn default() -> Self {
        CoefficientScale {
            cd: 1.0,
            cn: 1.0,
            cm: 1.0,
            damping: 1.0,
        }
    }
}

/// Rocket aerodynamics from a coefficient table (with fallbacks for what it lacks).
#[derive(Debug, Clone, PartialEq)]
pub struct TableAero {
    pub table: AeroTable,
    pub reference_area_m2: f64,
    /// Reference lengths for roll, pitch and yaw moments, m.
    pub reference_length_m: Vector3<f64>,
    /// Used where the table has no normal-force column, per rad.
    pub cn_alpha_default_per_rad: f64,
    /// Used where the table has no cp column, m aft of the nose tip.
    pub cp_station_default_m: Option<f64>,
    /// Used for each of Clp, Cmq, Cnr that the table lacks, per rad.
    pub damping_default_per_rad: Vector3<f64>,
    pub scale: CoefficientScale,
}

impl TableAero {
    /// Station the moment columns refer to: the nose tip (m aft of it).
    pub const MOMENT_REFERENCE_STATION_M: f64 = 0.0;

    #[inline]
    fn damping(&self, v: &[f64; MAX_VALUES], input: &AeroInput) -> Vector3<f64> {
        let t = &self.table;
        let d = &self.damping_default_per_rad;
        let derivs = Vector3::new(
            t.get(v, Coef::Clp).unwrap_or(d.x),
            t.get(v, Coef::Cmq).unwrap_or(d.y),
            t.get(v, Coef::Cnr).unwrap_or(d.z),
        );
        damping_moment(
            input.density_kg_m3,
            input.airspeed_m_s,
            self.reference_area_m2,
            &self.reference_length_m,
            &(self.scale.damping * derivs),
            &input.omega_body_rad_s,
        )
    }

    #[inline]
    fn axisymmetric(&self, input: &AeroInput) -> AeroSample {
        let t = &self.table;
        let u_hat = input.airflow_body;
        let cross = (u_hat.y * u_hat.y + u_hat.z * u_hat.z).sqrt();
        let alpha_t = cross.atan2(u_hat.x);
        let mut v = [0.0; MAX_VALUES];
        let out = t.eval(
            &[input.mach, alpha_t.to_degrees(), 0.0, input.thrust_fraction.max(0.0)],
            &mut v,
        );
        // u_hat is a unit vector: sin(alpha_t) and cos(alpha_t) are its crossflow and axial parts.
        let (sa, ca_) = (cross, u_hat.x);
        let (ca, cn) = match t.force_set {
            ForceSet::DragLift => {
                let (cd, cl) = (t.get(&v, Coef::Cd).unwrap_or(0.0), t.get(&v, Coef::Cl).unwrap_or(0.0));
                (cd * ca_ - cl * sa, cl * ca_ + cd * sa)
            }
            _ => {
                let axial = t.get(&v, Coef::Ca).or(t.get(&v, Coef::Cd)).unwrap_or(0.0);
                let normal = match t.get(&v, Coef::Cn) {
                    Some(cn) => cn,
                    None => t.get(&v, Coef::CnAlpha).unwrap_or(self.cn_alpha_default_per_rad) * alpha_t,
                };
                (axial, normal)
            }
        };
        let (ca, cn) = (self.scale.cd * ca, self.scale.cn * cn);
        let cp = t.get(&v, Coef::Cp).or(self.cp_station_default_m);
        let q_s = input.dynamic_pressure_pa * self.reference_area_m2;
        let normal = if cross > 1e-12 {
            -q_s * cn / cross * Vector3::new(0.0, u_hat.y, u_hat.z)
        } else {
            Vector3::zeros()
        };
        let force = Vector3::new(-q_s * ca, 0.0, 0.0) + normal;
        let mut moment = self.damping(&v, input);
        if let Some(cp) = cp {
            let arm = Vector3::new(-cp, 0.0, 0.0) - input.cg_body_m;
            moment += self.scale.cm * arm.cross(&normal);
        }
        // Wind-axis lift in the crossflow plane, resolved into the paper's CL and CY.
        let lift = cn * ca_ - ca * sa;
        let (crossflow_y, crossflow_z) = if cross > 1e-12 {
            (u_hat.y / cross, u_hat.z / cross)
        } else {
            (0.0, 0.0)
        };
        // A legacy Mach-only cd is reported as it is tabulated; otherwise the wind-axis drag.
        let cd = if t.force_set == ForceSet::AxialNormal && !t.has(Coef::Ca) {
            ca
        } else {
            ca * ca_ + cn * sa
        };
        AeroSample {
            force_body_n: force,
            moment_body_n_m: moment,
            cd,
            cl: lift * crossflow_z,
            cy: -lift * crossflow_y,
            cp_station_m: cp,
            out_of_table: out,
        }
    }

    #[inline]
    fn six_component(&self, input: &AeroInput) -> AeroSample {
        let t = &self.table;
        let (alpha, beta) = (input.alpha_rad(), input.beta_rad());
        let mut v = [0.0; MAX_VALUES];
        let out = t.eval(
            &[
                input.mach,
                alpha.to_degrees(),
                beta.to_degrees(),
                input.thrust_fraction.max(0.0),
            ],
            &mut v,
        );
        let s = &self.scale;
        let cd = s.cd * t.get(&v, Coef::Cd).unwrap_or(0.0);
        let cl = s.cn * t.get(&v, Coef::Cl).unwrap_or(0.0);
        let cy = s.cn * t.get(&v, Coef::Cy).unwrap_or(0.0);
        let q_s = input.dynamic_pressure_pa * self.reference_area_m2;
        let force = body_force_from_coefficients(q_s, cd, cl, cy, alpha, beta);
        let mut moment = self.damping(&v, input);
        let cp = t.get(&v, Coef::Cp).or(self.cp_station_default_m);
        let l = &self.reference_length_m;
        let has_moments = t.has(Coef::ClRoll) || t.has(Coef::CmPitch) || t.has(Coef::CnYaw);
        if has_moments {
            let m_ref = q_s
                * Vector3::new(
                    l.x * t.get(&v, Coef::ClRoll).unwrap_or(0.0),
                    l.y * t.get(&v, Coef::CmPitch).unwrap_or(0.0),
                    l.z * t.get(&v, Coef::CnYaw).unwrap_or(0.0),
                );
            let arm = Vector3::new(-Self::MOMENT_REFERENCE_STATION_M, 0.0, 0.0) - input.cg_body_m;
            moment += s.cm * (m_ref + arm.cross(&force));
        } else if let Some(cp) = cp {
            let arm = Vector3::new(-cp, 0.0, 0.0) - input.cg_body_m;
            moment += s.cm * arm.cross(&force);
        }
        AeroSample {
            force_body_n: force,
            moment_body_n_m: moment,
            cd,
            cl,
            cy,
            cp_station_m: if has_moments { None } else { cp },
            out_of_table: out,
        }
    }
}

impl AeroModel for TableAero {
    #[inline]
    fn evaluate(&self, input: &AeroInput) -> AeroSample {
        match self.table.force_set {
            ForceSet::WindAxes => self.six_component(input),
            _ => self.axisymmetric(input),
        }
    }
}

impl TableAero {
    /// True when the table brings a normal force of its own (`cn`,
    /// `cn_alpha_per_rad`, a `cl` with `cd`, or a six-component set), not
    /// only drag.
    pub fn table_has_normal_force(&self) -> bool {
        let t = &self.table;
        t.force_set != ForceSet::AxialNormal || t.has(Coef::Cn) || t.has(Coef::CnAlpha)
    }

    /// True when the table tabulates any of the damping derivatives.
    pub fn table_has_damping(&self) -> bool {
        let t = &self.table;
        t.has(Coef::Clp) || t.has(Coef::Cmq) || t.has(Coef::Cnr)
    }
}

/// A measured or computed drag curve flown together with the normal force,
/// centre of pressure and damping of another model (the estimate from the
/// vehicle's components): the axial force of `drag`, everything across the
/// axis from `rest`. The axial force acts along the body axis, so it adds no
/// moment; the moments are `rest`'s.
#[derive(Debug, Clone, PartialEq)]
pub struct DragOverride {
    /// A table that brings the drag (axial force) only.
    pub drag: TableAero,
    /// The model of the normal force, its centre of pressure and the damping.
    pub rest: TableAero,
}

impl AeroModel for DragOverride {
    #[inline]
    fn evaluate(&self, input: &AeroInput) -> AeroSample {
        let d = self.drag.evaluate(input);
        let r = self.rest.evaluate(input);
        AeroSample {
            force_body_n: Vector3::new(d.force_body_n.x, r.force_body_n.y, r.force_body_n.z),
            moment_body_n_m: r.moment_body_n_m,
            cd: d.cd,
            cl: r.cl,
            cy: r.cy,
            cp_station_m: r.cp_station_m,
            out_of_table: d.out_of_table || r.out_of_table,
        }
    }
}
