//! Quantities that follow from a case alone, each computed in one place: the
//! reference area, diameter and lengths, the launch site, the inertia tensor of
//! given mass properties and the propellant mass of the motor section.

use super::{Case, MassConfig};
use crate::env::earth::Geodetic;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// The inertia tensor of given moments and products (tensor convention).
pub fn inertia_tensor(m: &MassConfig) -> Matrix3<f64> {
    let [ixx, iyy, izz] = m.inertia_kg_m2;
    let [ixy, ixz, iyz] = m.products_of_inertia_kg_m2;
    Matrix3::new(ixx, -ixy, -ixz, -ixy, iyy, -iyz, -ixz, -iyz, izz)
}

/// The launch site as a geodetic point.
pub fn pad(case: &Case) -> Geodetic {
    Geodetic {
        latitude_deg: case.launch.latitude_deg,
        longitude_deg: case.launch.longitude_deg,
        altitude_m: case.launch.elevation_m,
    }
}

/// Reference area of the vehicle, m^2.
pub fn reference_area_m2(case: &Case) -> f64 {
    match (case.vehicle.reference_area_m2, case.vehicle.reference_diameter_m) {
        (Some(a), _) => a,
        (None, Some(d)) => PI * d * d / 4.0,
        _ => unreachable!("validated: a reference area or diameter exists"),
    }
}

/// Reference diameter of the vehicle, m (given, or from the reference area).
pub fn reference_diameter_m(case: &Case) -> f64 {
    case.vehicle
        .reference_diameter_m
        .unwrap_or_else(|| (4.0 * reference_area_m2(case) / PI).sqrt())
}

/// Reference lengths for roll, pitch and yaw, m.
pub fn reference_lengths_m(case: &Case) -> Vector3<f64> {
    if let Some(l) = case.aerodynamics.reference_lengths_m {
        return Vector3::new(l[0], l[1], l[2]);
    }
    let d = case
        .vehicle
        .reference_diameter_m
        .unwrap_or_else(|| (4.0 * reference_area_m2(case) / PI).sqrt());
    Vector3::repeat(d)
}

/// Total propellant mass of the motor section, kg.
pub fn propellant_mass_kg(case: &Case) -> f64 {
    let m = &case.motor;
    m.propellant_mass_kg
        .unwrap_or_else(|| m.oxidizer_mass_kg.unwrap_or(0.0) + m.fuel_mass_kg.unwrap_or(0.0))
}
