//! Launch guides as mass primitives: launch lugs and rail buttons, each on
//! the body surface in a radial direction `direction_rad` (from +y toward +z).
//! Their stations are what the rail phase reads ([`RailGuide`]).

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{SdpsError, SdpsResult};

use super::mass::VolumeProperties;
use super::mass::{field, finite, non_negative, parallel_axis_kg_m2, positive, Fill, MassModel, MassProperties};
use super::primitives::Cylinder;

/// A launch lug: a tube of `length_m` along the body, touching it (its axis
/// at `body_radius_m + outer_radius_m`), fore end at the component origin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LaunchLug {
    pub length_m: f64,
    pub outer_radius_m: f64,
    pub inner_radius_m: f64,
    pub body_radius_m: f64,
    #[serde(default)]
    pub direction_rad: f64,
    pub fill: Fill,
}

impl LaunchLug {
    /// Radius of the lug's axis, m.
    pub fn axis_radius_m(&self) -> f64 {
        self.body_radius_m + self.outer_radius_m
    }
}

impl MassModel for LaunchLug {
    fn mass_properties(&self, path: &str) -> SdpsResult<MassProperties> {
        non_negative(path, "body_radius_m", self.body_radius_m)?;
        finite(path, "direction_rad", self.direction_rad)?;
        Ok(
            Cylinder::tube(self.length_m, self.outer_radius_m, self.inner_radius_m, self.fill)
                .mass_properties(path)?
                .translated(&Vector3::new(0.0, self.axis_radius_m(), 0.0))
                .rolled(self.direction_rad),
        )
    }
}

/// A rail button (OpenRocket's dimensions): standing on the body surface
/// (radius `body_radius_m`) with its axis radial, a base (standoff) of
/// `base_height_m` and a flange of `flange_height_m`, both of
/// `outer_diameter_m`, joined by a waist of `inner_diameter_m`; `height_m` is
/// the total. The component origin is on the vehicle axis at the station of
/// the button's axis. Each part is a solid cylinder (I = m r^2/2 about its
/// axis, m (3 r^2 + h^2)/12 across it); OpenRocket's optional screw is left out.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RailButton {
    pub outer_diameter_m: f64,
    pub inner_diameter_m: f64,
    pub height_m: f64,
    pub base_height_m: f64,
    pub flange_height_m: f64,
    pub body_radius_m: f64,
    #[serde(default)]
    pub direction_rad: f64,
    pub fill: Fill,
}

impl RailButton {
    /// Height of the waist (the rail's slot), m.
    pub fn inner_height_m(&self) -> f64 {
        self.height_m - self.base_height_m - self.flange_height_m
    }

    pub fn validate(&self, path: &str) -> SdpsResult<()> {
        let d = positive(path, "outer_diameter_m", self.outer_diameter_m)?;
        let di = positive(path, "inner_diameter_m", self.inner_diameter_m)?;
        if di >= d {
            return Err(SdpsError::invalid(
                field(path, "inner_diameter_m"),
                di,
                format!("a diameter < outer_diameter_m ({d} m)"),
            ));
        }
        let h = positive(path, "height_m", self.height_m)?;
        let hb = non_negative(path, "base_height_m", self.base_height_m)?;
        let hf = non_negative(path, "flange_height_m", self.flange_height_m)?;
        if hb + hf >= h {
            return Err(SdpsError::invalid(
                field(path, "height_m"),
                h,
                format!("a height above base_height_m + flange_height_m ({} m)", hb + hf),
            ));
        }
        non_negative(path, "body_radius_m", self.body_radius_m)?;
        finite(path, "direction_rad", self.direction_rad)?;
        Ok(())
    }

    /// Per unit density, before the roll to `direction_rad` (axis along +y).
    pub fn volume_properties(&self, path: &str) -> SdpsResult<VolumeProperties> {
        self.validate(path)?;
        let (ro, ri) = (self.outer_diameter_m / 2.0, self.inner_diameter_m / 2.0);
        let hb = self.base_height_m;
        let hi = self.inner_height_m();
        let hf = self.flange_height_m;
        let y0 = self.body_radius_m;
        let mut v = 0.0;
        let mut first = Vector3::zeros();
        let mut second = Matrix3::zeros();
        for (r, y_from, h) in [(ro, y0, hb), (ri, y0 + hb, hi), (ro, y0 + hb + hi, hf)] {
            if h <= 0.0 {
                continue;
            }
            let vol = std::f64::consts::PI * r * r * h;
            let c = Vector3::new(0.0, y_from + h / 2.0, 0.0);
            let across = vol * (3.0 * r * r + h * h) / 12.0;
            let own = Matrix3::from_diagonal(&Vector3::new(across, vol * r * r / 2.0, across));
            v += vol;
            first += vol * c;
            second += own + parallel_axis_kg_m2(vol, &c);
        }
        Ok(VolumeProperties::from_origin_moments(v, first, second))
    }
}

impl MassModel for RailButton {
    fn mass_properties(&self, path: &str) -> SdpsResult<MassProperties> {
        Ok(self
            .volume_properties(path)?
            .with_fill(path, &self.fill)?
            .rolled(self.direction_rad))
    }
}

/// What holds the vehicle on the launcher: a lug or a button, by its stations.
#[derive(Debug, Clone, PartialEq)]
pub struct RailGuide {
    /// The component's name.
    pub name: String,
    /// Fore and aft ends of the guide's contact with the rail or rod, m aft
    /// of the nose tip (a lug's ends; a button's waist, fore and aft of its axis).
    pub fore_station_m: f64,
    pub aft_station_m: f64,
    /// Radial direction from +y toward +z, rad.
    pub direction_rad: f64,
    /// How far the guide stands off the body surface, m.
    pub standoff_m: f64,
}
