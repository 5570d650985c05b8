//! Fin sets as mass primitives: planar fins of any [`FinPlanform`] (with
//! their root fillets) and tube fins.
//!
//! Component frame as in [`super::primitives`]: origin on the vehicle axis
//! at the root leading edge station, the first fin along +y, the others
//! evenly spaced in roll (+y toward +z). The fins' cant is not part of the
//! mass model: for N >= 3 evenly spaced fins the set keeps its C_N symmetry,
//! so the products of inertia stay zero and the moments change by O(delta^2)
//! (OpenRocket also computes the mass of uncanted fins).

use std::f64::consts::PI;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{SdpsError, SdpsResult};

use super::mass::{field, finite, non_negative, positive, Fill, MassModel, MassProperties, VolumeProperties};
use super::planform::{FinPlanform, TrapezoidMoments};
use super::primitives::{plate_origin_moments, Cylinder};

fn one() -> f64 {
    1.0
}

/// `count` identical planar fins evenly spaced in roll, the first at
/// `roll_offset_rad` from +y: each a plate of `thickness_m` on its planform
/// (root at radius `body_radius_m`), times `relative_volume` (the share of the
/// slab a cross-section fills: OpenRocket's square 1.00, rounded 0.99,
/// airfoil 0.85), plus a concave root fillet of `fillet_radius_m` on each
/// side. `fill` is one fin's, fillets included (a mass is one fin's share).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanarFinSet {
    pub planform: FinPlanform,
    pub count: u32,
    pub thickness_m: f64,
    #[serde(default)]
    pub body_radius_m: f64,
    #[serde(default)]
    pub roll_offset_rad: f64,
    #[serde(default)]
    pub fillet_radius_m: f64,
    #[serde(default = "one")]
    pub relative_volume: f64,
    pub fill: Fill,
}

/// The cross-section of the two root fillets of one fin (OpenRocket's
/// FinSet.getFilletVolume: a circular concave fillet of radius r_f tangent to
/// the fin's plane and to the body circle of radius R, the fin's thickness
/// ignored). With T = R + r_f, theta_i = asin(r_f/T), theta_o = acos(r_f/T) and
/// the tangent point on the fin at y_c = sqrt(T^2 - r_f^2) from the axis, one
/// side's area is the triangle (axis, tangent point, fillet centre) less the
/// fillet's sector and the body's sector:
/// a = (y_c r_f - theta_o r_f^2 - theta_i R^2) / 2.
/// The centroid follows from the same three first moments (a sector of angle
/// phi has its centroid 4 r sin(phi/2) / (3 phi) along its bisector);
/// OpenRocket puts it at r_f/5 above the root instead.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilletSection {
    /// Area of one side, m^2.
    pub area_m2: f64,
    /// Distance of its centroid from the vehicle axis along the fin, m.
    pub radial_m: f64,
    /// Distance of its centroid from the fin's plane, m.
    pub lateral_m: f64,
}

impl FilletSection {
    pub fn new(fillet_radius_m: f64, body_radius_m: f64) -> Self {
        let (rf, rb) = (fillet_radius_m, body_radius_m);
        if rf <= 0.0 {
            return FilletSection {
                area_m2: 0.0,
                radial_m: rb,
                lateral_m: 0.0,
            };
        }
        let t = rf + rb;
        let (ti, to) = ((rf / t).asin(), (rf / t).acos());
        let yc = ((t - rf) * (t + rf)).sqrt();
        let tri = yc * rf / 2.0;
        let tri_c = [2.0 * yc / 3.0, rf / 3.0];
        let body = ti * rb * rb / 2.0;
        let body_d = if ti > 0.0 {
            4.0 * rb * (ti / 2.0).sin() / (3.0 * ti)
        } else {
            0.0
        };
        let body_c = [body_d * (ti / 2.0).cos(), body_d * (ti / 2.0).sin()];
        let fil = to * rf * rf / 2.0;
        let fil_d = if to > 0.0 {
            4.0 * rf * (to / 2.0).sin() / (3.0 * to)
        } else {
            0.0
        };
        let bisector = -0.75 * PI + ti / 2.0;
        let fil_c = [yc + fil_d * bisector.cos(), rf + fil_d * bisector.sin()];
        let area = tri - body - fil;
        if area <= 0.0 {
            return FilletSection {
                area_m2: 0.0,
                radial_m: rb,
                lateral_m: 0.0,
            };
        }
        let moment = |k: usize| tri * tri_c[k] - body * body_c[k] - fil * fil_c[k];
        FilletSection {
            area_m2: area,
            radial_m: moment(0) / area,
            lateral_m: moment(1) / area,
        }
    }
}

impl PlanarFinSet {
    /// Checks the set; errors name `path.<field>`.
    pub fn validate(&self, path: &str) -> SdpsResult<()> {
        if self.count == 0 {
            return Err(SdpsError::invalid(field(path, "count"), self.count, "at least 1 fin"));
        }
        self.planform.validate(path)?;
        positive(path, "thickness_m", self.thickness_m)?;
        non_negative(path, "body_radius_m", self.body_radius_m)?;
        finite(path, "roll_offset_rad", self.roll_offset_rad)?;
        non_negative(path, "fillet_radius_m", self.fillet_radius_m)?;
        if !(self.relative_volume > 0.0 && self.relative_volume <= 1.0) {
            return Err(SdpsError::invalid(
                field(path, "relative_volume"),
                self.relative_volume,
                "a fraction > 0 and <= 1",
            ));
        }
        Ok(())
    }

    /// The fillets' total volume on one fin (both sides), m^3.
    pub fn fillet_volume_m3(&self) -> f64 {
        2.0 * FilletSection::new(self.fillet_radius_m, self.body_radius_m).area_m2 * self.planform.root_chord_m()
    }

    /// One fin (the first, along +y) with its fillets, per unit density.
    pub fn one_fin_volume_properties(&self, path: &str) -> SdpsResult<VolumeProperties> {
        self.validate(path)?;
        let p = self.planform.integrals();
        let m = TrapezoidMoments {
            area: p.area_m2,
            x: p.first_x_m3,
            y: p.first_y_m3,
            xx: p.second_x_m4,
            yy: p.second_y_m4,
            xy: p.product_xy_m4,
        };
        let k = self.relative_volume;
        let (mut v, mut first, mut second) = plate_origin_moments(&m, self.thickness_m, self.body_radius_m);
        if k != 1.0 {
            (v, first, second) = (k * v, k * first, k * second);
        }
        let f = FilletSection::new(self.fillet_radius_m, self.body_radius_m);
        if f.area_m2 > 0.0 {
            // The two fillets run along the root chord (x from 0 to c_r) at
            // (y, +-z) = (radial, lateral): a line mass along x whose section's
            // own moments (order r_f^2 a) are neglected; the +-z pair cancels
            // the xz and yz products.
            let cr = self.planform.root_chord_m();
            let vf = 2.0 * f.area_m2 * cr;
            let (xx, yy, zz) = (
                vf * cr * cr / 3.0,
                vf * f.radial_m * f.radial_m,
                vf * f.lateral_m * f.lateral_m,
            );
            let xy = -vf * cr / 2.0 * f.radial_m;
            v += vf;
            first += Vector3::new(-vf * cr / 2.0, vf * f.radial_m, 0.0);
            second += Matrix3::new(yy + zz, -xy, 0.0, -xy, xx + zz, 0.0, 0.0, 0.0, xx + yy);
        }
        Ok(VolumeProperties::from_origin_moments(v, first, second))
    }
}

impl MassModel for PlanarFinSet {
    fn mass_properties(&self, path: &str) -> SdpsResult<MassProperties> {
        let one = self.one_fin_volume_properties(path)?.with_fill(path, &self.fill)?;
        let n = self.count as f64;
        Ok((0..self.count)
            .map(|k| one.rolled(self.roll_offset_rad + 2.0 * PI * k as f64 / n))
            .sum())
    }
}

/// `count` tube fins (OpenRocket's tube fin set): tubes of `length_m`, outer
/// and inner radius, lying along the body with their axes at radius
/// `body_radius_m + outer_radius_m` (touching the body), the first along +y.
/// `fill` is one tube's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TubeFinSet {
    pub length_m: f64,
    pub outer_radius_m: f64,
    #[serde(default)]
    pub inner_radius_m: f64,
    pub body_radius_m: f64,
    pub count: u32,
    #[serde(default)]
    pub roll_offset_rad: f64,
    pub fill: Fill,
}

impl TubeFinSet {
    /// Radius of the tubes' axes, m.
    pub fn axis_radius_m(&self) -> f64 {
        self.body_radius_m + self.outer_radius_m
    }
}

impl MassModel for TubeFinSet {
    fn mass_properties(&self, path: &str) -> SdpsResult<MassProperties> {
        if self.count == 0 {
            return Err(SdpsError::invalid(field(path, "count"), self.count, "at least 1 tube"));
        }
        non_negative(path, "body_radius_m", self.body_radius_m)?;
        finite(path, "roll_offset_rad", self.roll_offset_rad)?;
        let tube = Cylinder::tube(self.length_m, self.outer_radius_m, self.inner_radius_m, self.fill)
            .mass_properties(path)?
            .translated(&Vector3::new(0.0, self.axis_radius_m(), 0.0));
        let n = self.count as f64;
        Ok((0..self.count)
            .map(|k| tube.rolled(self.roll_offset_rad + 2.0 * PI * k as f64 / n))
            .sum())
    }
}
