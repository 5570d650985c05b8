//! Wind models. A wind is the velocity of the air relative to the ground,
//! returned in local NED components (north, east, down), m/s.
//!
//! Direction convention (meteorological, WMO): `from_deg` is the direction the
//! wind comes FROM, in degrees clockwise from true north. A wind from the north
//! (0 deg) blows toward the south: v_north = -speed cos(from), v_east = -speed sin(from).
//!
//! Profiles interpolate the north and east *components* linearly in altitude
//! (interpolating speed and direction separately would swing through the
//! wrong quadrant when the direction crosses north). Outside the tabulated
//! altitudes the nearest end value is held.

use super::turbulence::Disturbances;
use crate::error::{require_finite, require_non_negative, require_positive, SdpsError, SdpsResult};
use nalgebra::Vector3;

/// NED wind components from a speed and a meteorological "from" direction.
pub fn wind_from_direction_ned(speed_m_s: f64, from_deg: f64) -> Vector3<f64> {
    let (s, c) = from_deg.to_radians().sin_cos();
    Vector3::new(-speed_m_s * c, -speed_m_s * s, 0.0)
}

/// Wind speed and meteorological "from" direction (0..360 deg) of an NED wind vector.
pub fn speed_and_from_direction(wind_ned: &Vector3<f64>) -> (f64, f64) {
    let speed = (wind_ned.x * wind_ned.x + wind_ned.y * wind_ned.y).sqrt();
    let from = (-wind_ned.y).atan2(-wind_ned.x).to_degrees().rem_euclid(360.0);
    (speed, from)
}

/// A wind profile: altitudes above mean sea level (strictly increasing) with
/// the wind's north and east components there.
#[derive(Debug, Clone, PartialEq)]
pub struct WindProfile {
    altitude_msl_m: Vec<f64>,
    north_m_s: Vec<f64>,
    east_m_s: Vec<f64>,
}

impl WindProfile {
    /// Builds a profile from (altitude_msl_m, speed_m_s, from_deg) rows.
    /// `field` names the input in error messages (a key path or a file).
    pub fn from_speed_direction(field: &str, rows: &[(f64, f64, f64)]) -> SdpsResult<Self> {
        if rows.is_empty() {
            return Err(SdpsError::invalid(
                field,
                "[]",
                "at least one [altitude_m, speed_m_s, from_deg] row",
            ));
        }
        let mut profile = WindProfile {
            altitude_msl_m: Vec::with_capacity(rows.len()),
            north_m_s: Vec::with_capacity(rows.len()),
            east_m_s: Vec::with_capacity(rows.len()),
        };
        for (i, &(alt, speed, from)) in rows.iter().enumerate() {
            require_finite(&format!("{field}[{i}].altitude_m"), alt)?;
            require_non_negative(&format!("{field}[{i}].speed_m_s"), speed)?;
            require_finite(&format!("{field}[{i}].from_deg"), from)?;
            if let Some(&prev) = profile.altitude_msl_m.last() {
                if alt <= prev {
                    return Err(SdpsError::invalid(
                        format!("{field}[{i}].altitude_m"),
                        alt,
                        format!("altitudes strictly increasing (previous row: {prev} m)"),
                    ));
                }
            }
            let w = wind_from_direction_ned(speed, from);
            profile.altitude_msl_m.push(alt);
            profile.north_m_s.push(w.x);
            profile.east_m_s.push(w.y);
        }
        Ok(profile)
    }

    /// Wind at an altitude above mean sea level, NED m/s.
    #[inline]
    pub fn at(&self, altitude_msl_m: f64) -> Vector3<f64> {
        let z = &self.altitude_msl_m;
        let n = z.len();
        if n == 1 || altitude_msl_m <= z[0] {
            return Vector3::new(self.north_m_s[0], self.east_m_s[0], 0.0);
        }
        if altitude_msl_m >= z[n - 1] {
            return Vector3::new(self.north_m_s[n - 1], self.east_m_s[n - 1], 0.0);
        }
        let i = z.partition_point(|&v| v <= altitude_msl_m) - 1;
        let f = (altitude_msl_m - z[i]) / (z[i + 1] - z[i]);
        Vector3::new(
            self.north_m_s[i] + f * (self.north_m_s[i + 1] - self.north_m_s[i]),
            self.east_m_s[i] + f * (self.east_m_s[i + 1] - self.east_m_s[i]),
            0.0,
        )
    }

    /// The profile with its speeds multiplied by `speed_scale` and its directions
    /// turned clockwise (seen from above) by `rotation_deg`: a perturbation of a
    /// measured or forecast profile. (n, e) -> (n cos t - e sin t, n sin t + e cos t).
    pub fn scaled_and_turned(&self, speed_scale: f64, rotation_deg: f64) -> Self {
        let (s, c) = rotation_deg.to_radians().sin_cos();
        let mut out = self.clone();
        for (n, e) in out.north_m_s.iter_mut().zip(out.east_m_s.iter_mut()) {
            let (n0, e0) = (*n, *e);
            *n = speed_scale * (n0 * c - e0 * s);
            *e = speed_scale * (n0 * s + e0 * c);
        }
        out
    }

    /// The tabulated altitudes, m MSL.
    pub fn altitudes_msl_m(&self) -> &[f64] {
        &self.altitude_msl_m
    }
}

/// The wind a flight sees.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Wind {
    /// No wind.
    #[default]
    Calm,
    /// The same wind at every altitude (NED components, m/s).
    Constant { ned_m_s: Vector3<f64> },
    /// An altitude profile (inline in the case or from a sounding file).
    Profile(WindProfile),
    /// Power-law boundary layer: speed = reference_speed (h / reference_height)^exponent,
    /// h the height above the ground (Hellmann's law; exponent about 1/7 over open
    /// land, 0.1 over the sea). Below 0.1 m the speed is held at its 0.1 m value.
    PowerLaw {
        reference_speed_m_s: f64,
        reference_height_m: f64,
        exponent: f64,
        from_deg: f64,
        ground_elevation_m: f64,
    },
    /// A mean wind with turbulence and/or a discrete gust added
    /// (see [`super::turbulence`]).
    Disturbed {
        mean: Box<Wind>,
        disturbances: Box<Disturbances>,
    },
}

impl Wind {
    /// A constant wind of a speed from a meteorological direction.
    pub fn constant(speed_m_s: f64, from_deg: f64) -> SdpsResult<Self> {
        require_non_negative("environment.wind.speed_m_s", speed_m_s)?;
        require_finite("environment.wind.from_deg", from_deg)?;
        Ok(Wind::Constant {
            ned_m_s: wind_from_direction_ned(speed_m_s, from_deg),
        })
    }

    /// A power-law profile, with checked parameters.
    pub fn power_law(
        reference_speed_m_s: f64,
        reference_height_m: f64,
        exponent: f64,
        from_deg: f64,
        ground_elevation_m: f64,
    ) -> SdpsResult<Self> {
        require_non_negative("environment.wind.speed_m_s", reference_speed_m_s)?;
        require_positive("environment.wind.reference_height_m", reference_height_m)?;
        if !(exponent.is_finite() && (0.0..=1.0).contains(&exponent)) {
            return Err(SdpsError::invalid(
                "environment.wind.exponent",
                exponent,
                "a number from 0 to 1 (1/7 is typical)",
            ));
        }
        require_finite("environment.wind.from_deg", from_deg)?;
        Ok(Wind::PowerLaw {
            reference_speed_m_s,
            reference_height_m,
            exponent,
            from_deg,
            ground_elevation_m,
        })
    }

    /// Wind at an altitude above mean sea level, NED m/s.
    #[inline]
    pub fn velocity_ned(&self, altitude_msl_m: f64) -> Vector3<f64> {
        match self {
            Wind::Calm => Vector3::zeros(),
            Wind::Constant { ned_m_s } => *ned_m_s,
            Wind::Profile(p) => p.at(altitude_msl_m),
            Wind::PowerLaw {
                reference_speed_m_s,
                reference_height_m,
                exponent,
                from_deg,
                ground_elevation_m,
            } => {
                let h = (altitude_msl_m - ground_elevation_m).max(0.1);
                let speed = reference_speed_m_s * (h / reference_height_m).powf(*exponent);
                wind_from_direction_ned(speed, *from_deg)
            }
            Wind::Disturbed { mean, disturbances } => {
                mean.velocity_ned(altitude_msl_m) + disturbances.at(altitude_msl_m)
            }
        }
    }

    /// Draws the turbulence again from another stream (a Monte Carlo sample's);
    /// a wind without turbulence is unchanged.
    pub fn redraw_turbulence(&mut self, rng: &mut rand_chacha::ChaCha8Rng) {
        if let Wind::Disturbed { disturbances, .. } = self {
            disturbances.redraw(rng);
        }
    }
}
