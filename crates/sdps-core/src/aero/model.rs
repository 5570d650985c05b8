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
//!
//! Rate terms (docs/models/aero-rates.md): the damping derivatives `clp`,
//! `cmq`, `cnr`, the rate forces `cn_q`, `cy_r` (acting at the CG, F_z = -q S
//! CN_q q_hat, F_y = q S CY_r r_hat with q_hat = q L / 2V) and the roll forcing
//! `cl_forcing` (M_x = q S L CL_forcing). Without a [`DampingReference`] the
//! derivatives are taken about the current CG as they are tabulated; with one
//! they are moved from its station to the current CG by the exact transfer of
//! the quasi-steady point-surface model (Etkin & Reid, *Dynamics of Flight*,
//! 3rd ed., 1996, §5.9; Niskanen 2009 §3.3), see [`transfer_rate_derivatives`].

use super::grid::{ALPHA, MACH, MAX_VALUES, THRUST};
use super::table::{AeroTable, Coef, ForceSet};
use crate::dynamics::models::{
    body_force_from_coefficients, damping_moment, rate_force, AeroInput, AeroModel, AeroSample,
};
use crate::error::{SdpsError, SdpsResult};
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
    /// The point the rate derivatives (cmq, cnr, cn_q, cy_r, and the Cmq/Cnr
    /// defaults) are about; `None`: about the current CG, wherever it is.
    /// Set with [`TableAero::with_damping_reference`].
    pub damping_reference: Option<DampingReference>,
}

/// Where the transfer of the rate derivatives takes the linear normal-force
/// slope A0 = sum CN_alpha_i from (per rad).
#[derive(Debug, Clone, PartialEq)]
pub enum NormalForceSlope {
    /// The table's `cn_alpha_per_rad` column at the current point.
    Column,
    /// The table's CN at its nonzero alpha node nearest zero over that angle
    /// at zero sideslip, precomputed for every node at its Mach and motor
    /// state and carried as a derived value of the flown table (this index
    /// among its values): interpolated in the same pass as the coefficients,
    /// it equals the slope of the interpolated table.
    Tabulated(usize),
    /// A constant (the case's `aerodynamics.cn_alpha_per_rad`).
    Constant(f64),
}

/// The reference point of a table's rate derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct DampingReference {
    /// Station of the point `cmq`, `cnr`, `cn_q`, `cy_r` are about, m aft of the nose tip.
    pub station_m: f64,
    /// The slope A0 of the transfer.
    pub slope: NormalForceSlope,
    /// The yaw pair is the pitch pair (Cn_r = Cm_q, CY_r = CN_q): an
    /// axisymmetric table that gives no yaw damping of its own.
    pub yaw_from_pitch: bool,
}

/// Moves a rate-derivative pair from a reference point to a point
/// `offset_cal` reference lengths aft of it (Delta = (s_c - s_r) / L).
///
/// For lifting surfaces CN_alpha_i at stations x_i (calibres from the
/// reference), with A0 = sum CN_alpha_i, A1 = sum CN_alpha_i x_i and
/// A2 = sum CN_alpha_i x_i^2, a pitch rate gives each surface the incidence
/// q (x_i - Delta) L / V, so about the new point (Etkin & Reid 1996, §5.9)
///
/// ```text
/// CN_q = 2 sum CN_alpha_i (x_i - Delta)   = CN_q(ref) - 2 Delta A0
/// Cm_q = -2 sum CN_alpha_i (x_i - Delta)^2 = Cm_q(ref) + 2 Delta CN_q(ref) - 2 Delta^2 A0
/// ```
///
/// exactly. The same holds for the yaw pair (Cn_r, CY_r) of an axisymmetric
/// vehicle. Returns (moment derivative, force derivative) about the new point.
#[inline]
pub fn transfer_rate_derivatives(moment: f64, force: f64, slope_per_rad: f64, offset_cal: f64) -> (f64, f64) {
    (
        moment + 2.0 * offset_cal * force - 2.0 * offset_cal * offset_cal * slope_per_rad,
        force - 2.0 * offset_cal * slope_per_rad,
    )
}

impl NormalForceSlope {
    /// The slope a table's rate terms are moved with: its `cn_alpha_per_rad`
    /// column, else its CN at its first nonzero alpha node over that angle,
    /// else `constant_per_rad`. The tabulated slope needs a derived value in
    /// the table: the table to fly is returned with it.
    pub fn of_table(table: &AeroTable, constant_per_rad: f64) -> SdpsResult<(Self, Option<AeroTable>)> {
        if table.has(Coef::CnAlpha) {
            return Ok((NormalForceSlope::Column, None));
        }
        let has_normal = match table.force_set {
            ForceSet::AxialNormal => table.has(Coef::Cn),
            ForceSet::DragLift | ForceSet::WindAxes => true,
        };
        // The nonzero alpha node nearest zero (a positive one first).
        let alphas = table.axis_nodes(ALPHA);
        let positive = alphas.iter().copied().filter(|a| *a > 0.0).reduce(f64::min);
        let negative = alphas.iter().copied().filter(|a| *a < 0.0).reduce(f64::max);
        let alpha_deg = positive.or(negative);
        let Some(alpha_deg) = alpha_deg.filter(|_| has_normal) else {
            return Ok((NormalForceSlope::Constant(constant_per_rad), None));
        };
        let (sa, ca) = alpha_deg.to_radians().sin_cos();
        let mut v = [0.0; MAX_VALUES];
        let slopes: Vec<f64> = (0..table.grid.node_count())
            .map(|node| {
                let p = table.node_point(node);
                table.eval(&[p[MACH], alpha_deg, 0.0, p[THRUST]], &mut v);
                let cn = match table.force_set {
                    ForceSet::AxialNormal => table.get(&v, Coef::Cn).unwrap_or(0.0),
                    // Body normal force at zero sideslip: CN = CL cos a + CD sin a (N09 eq. 3.1).
                    _ => table.get(&v, Coef::Cl).unwrap_or(0.0) * ca + table.get(&v, Coef::Cd).unwrap_or(0.0) * sa,
                };
                cn / alpha_deg.to_radians()
            })
            .collect();
        let (flown, index) = table.with_derived_value(&slopes)?;
        Ok((NormalForceSlope::Tabulated(index), Some(flown)))
    }

    /// The slope at the current Mach and motor state, per rad.
    #[inline]
    fn at(&self, table: &AeroTable, v: &[f64; MAX_VALUES]) -> f64 {
        match self {
            NormalForceSlope::Column => table.get(v, Coef::CnAlpha).unwrap_or(0.0),
            NormalForceSlope::Tabulated(index) => v[*index],
            NormalForceSlope::Constant(c) => *c,
        }
    }
}

impl TableAero {
    /// Station the moment columns refer to: the nose tip (m aft of it).
    pub const MOMENT_REFERENCE_STATION_M: f64 = 0.0;

    /// The model with its rate derivatives about `station_m` (m aft of the
    /// nose tip), moved to the current CG at every evaluation. The table must
    /// give `cn_q` (the transfer of Cm_q needs CN_q at the reference) and, in
    /// a six-component table, `cy_r` and `cnr` (or its default). An
    /// axisymmetric table without `cnr` and `cy_r` (and no `cnr` default:
    /// `cnr_default_given` false) flies Cn_r = Cm_q and CY_r = CN_q by
    /// symmetry. Where the slope comes from the table's CN, the flown table
    /// gains it as a derived value ([`NormalForceSlope::Tabulated`]). Errors
    /// name `aerodynamics.damping_reference_m`.
    pub fn with_damping_reference(mut self, station_m: f64, cnr_default_given: bool) -> SdpsResult<Self> {
        const KEY: &str = "aerodynamics.damping_reference_m";
        let t = &self.table;
        if !station_m.is_finite() {
            return Err(SdpsError::invalid(
                KEY,
                station_m,
                "a finite station, m aft of the nose tip",
            ));
        }
        if !t.has(Coef::CnQ) {
            return Err(SdpsError::invalid(
                KEY,
                station_m,
                format!(
                    "a table with a 'cn_q' column ({} has none): moving cmq to the CG needs the pitch-rate normal \
                     force at the reference",
                    t.source.display()
                ),
            ));
        }
        let axisymmetric = t.force_set != ForceSet::WindAxes;
        if !axisymmetric && !(t.has(Coef::CyR) && (t.has(Coef::Cnr) || cnr_default_given)) {
            return Err(SdpsError::invalid(
                KEY,
                station_m,
                format!(
                    "a six-component table with 'cy_r' and 'cnr' columns ({} lacks one): its yaw pair does not \
                     follow from the pitch pair",
                    t.source.display()
                ),
            ));
        }
        let yaw_from_pitch = axisymmetric && !t.has(Coef::Cnr) && !t.has(Coef::CyR) && !cnr_default_given;
        let (slope, flown) = NormalForceSlope::of_table(t, self.cn_alpha_default_per_rad)?;
        if let Some(flown) = flown {
            self.table = flown;
        }
        self.damping_reference = Some(DampingReference {
            station_m,
            slope,
            yaw_from_pitch,
        });
        Ok(self)
    }

    /// The moment and force of the rate terms about and at the CG: damping
    /// (moved to the CG when there is a reference), the rate forces and the
    /// roll forcing.
    #[inline]
    fn rate_terms(&self, v: &[f64; MAX_VALUES], input: &AeroInput) -> (Vector3<f64>, Option<Vector3<f64>>) {
        let t = &self.table;
        let d = &self.damping_default_per_rad;
        let clp = t.get(v, Coef::Clp).unwrap_or(d.x);
        let mut cm_q = t.get(v, Coef::Cmq).unwrap_or(d.y);
        let mut cn_q = t.get(v, Coef::CnQ).unwrap_or(0.0);
        let (mut cn_r, mut cy_r) = match &self.damping_reference {
            Some(r) if r.yaw_from_pitch => (cm_q, cn_q),
            // An axisymmetric table's yaw-rate side force is its pitch-rate normal force.
            _ => (
                t.get(v, Coef::Cnr).unwrap_or(d.z),
                t.get(v, Coef::CyR)
                    .or_else(|| {
                        (t.force_set != ForceSet::WindAxes)
                            .then(|| t.get(v, Coef::CnQ))
                            .flatten()
                    })
                    .unwrap_or(0.0),
            ),
        };
        let l = &self.reference_length_m;
        if let Some(r) = &self.damping_reference {
            let a0 = r.slope.at(t, v);
            let offset_m = -input.cg_body_m.x - r.station_m;
            (cm_q, cn_q) = transfer_rate_derivatives(cm_q, cn_q, a0, offset_m / l.y);
            (cn_r, cy_r) = transfer_rate_derivatives(cn_r, cy_r, a0, offset_m / l.z);
        }
        let s = &self.scale;
        let mut moment = damping_moment(
            input.density_kg_m3,
            input.airspeed_m_s,
            self.reference_area_m2,
            l,
            &(s.damping * Vector3::new(clp, cm_q, cn_r)),
            &input.omega_body_rad_s,
        );
        if let Some(forcing) = t.get(v, Coef::ClForcing) {
            moment.x += s.cm * input.dynamic_pressure_pa * self.reference_area_m2 * l.x * forcing;
        }
        let has_rate_force = self.damping_reference.is_some() || t.has(Coef::CnQ) || t.has(Coef::CyR);
        let force = has_rate_force.then(|| {
            rate_force(
                input.density_kg_m3,
                input.airspeed_m_s,
                self.reference_area_m2,
                l,
                s.damping * cn_q,
                s.damping * cy_r,
                &input.omega_body_rad_s,
            )
        });
        (moment, force)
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
        let mut force = Vector3::new(-q_s * ca, 0.0, 0.0) + normal;
        let (mut moment, rate_force) = self.rate_terms(&v, input);
        if let Some(cp) = cp {
            let arm = Vector3::new(-cp, 0.0, 0.0) - input.cg_body_m;
            moment += self.scale.cm * arm.cross(&normal);
        }
        // The rate forces act at the CG: their moment is in the damping derivatives.
        if let Some(f) = rate_force {
            force += f;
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
        let (mut moment, rate_force) = self.rate_terms(&v, input);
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
        // The rate forces act at the CG (after the static moments were carried there).
        let force = match rate_force {
            Some(f) => force + f,
            None => force,
        };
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

    /// True when the table tabulates a rate derivative that depends on the
    /// point it is about (cmq, cnr, cn_q, cy_r).
    pub fn table_has_rate_derivatives_about_a_point(&self) -> bool {
        let t = &self.table;
        t.has(Coef::Cmq) || t.has(Coef::Cnr) || t.has(Coef::CnQ) || t.has(Coef::CyR)
    }
}

/// A measured or computed drag curve flown together with the normal force,
/// centre of pressure and damping of another model (the estimate from the
/// vehicle's components): the axial force of `drag`, everything across the
/// axis from `rest` (its normal force and its rate forces `cn_q`, `cy_r`,
/// which act across the axis too). The axial force acts along the body axis,
/// so it adds no moment; the moments (damping and roll forcing included) are
/// `rest`'s.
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
