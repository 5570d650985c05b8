//! The Earth: WGS 84 ellipsoid (NIMA TR8350.2, 3rd ed., 2000), frames and
//! conversions between them.
//!
//! Frames (all right-handed):
//! - ECEF: origin at the Earth's centre, z to the North pole, x through
//!   latitude 0 / longitude 0; rotates with the Earth.
//! - ECI: aligned with ECEF at simulation time t = 0, then fixed in space
//!   (the convention of NASA TM-2015-218675); ECEF has turned by
//!   omega * t about z at time t.
//! - NED: local north, east, down at a geodetic position; "down" is along the
//!   ellipsoid normal (geodetic), not toward the centre.

use crate::error::{require_in_range, SdpsError, SdpsResult};
use nalgebra::{Matrix3, Vector3};

/// WGS 84 semi-major axis, m.
pub const WGS84_A_M: f64 = 6_378_137.0;
/// WGS 84 flattening 1/298.257223563.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;
/// WGS 84 semi-minor axis b = a (1 - f), m.
pub const WGS84_B_M: f64 = WGS84_A_M * (1.0 - WGS84_F);
/// First eccentricity squared e^2 = f (2 - f).
pub const WGS84_E2: f64 = WGS84_F * (2.0 - WGS84_F);
/// Earth's gravitational constant including the atmosphere, m^3/s^2.
pub const WGS84_GM_M3_S2: f64 = 3.986_004_418e14;
/// Nominal mean angular velocity of the Earth, rad/s.
pub const WGS84_OMEGA_RAD_S: f64 = 7.292_115e-5;
/// Second zonal harmonic J2 = -sqrt(5) C20, C20 = -0.484166774985e-3 (TR8350.2 Table 5.3).
pub const WGS84_J2: f64 = 1.082_629_821_313e-3;

/// Shape of the reference surface that altitudes and latitudes refer to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EarthShape {
    /// The WGS 84 ellipsoid; latitudes are geodetic.
    Wgs84,
    /// A sphere of the given radius; latitudes are geocentric.
    Sphere { radius_m: f64 },
}

/// A point given by latitude, longitude (degrees) and height above the reference surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geodetic {
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    pub altitude_m: f64,
}

impl Geodetic {
    /// Checks latitude, longitude and altitude (altitude from -1e6 to 1e8 m).
    pub fn checked(latitude_deg: f64, longitude_deg: f64, altitude_m: f64) -> SdpsResult<Self> {
        require_in_range("latitude_deg", latitude_deg, -90.0, 90.0, "deg")?;
        require_in_range("longitude_deg", longitude_deg, -360.0, 360.0, "deg")?;
        require_in_range("altitude_m", altitude_m, -1.0e6, 1.0e8, "m")?;
        Ok(Geodetic {
            latitude_deg,
            longitude_deg,
            altitude_m,
        })
    }
}

impl EarthShape {
    /// Geodetic (or geocentric, for a sphere) position to ECEF, m.
    pub fn to_ecef(&self, p: &Geodetic) -> Vector3<f64> {
        let (sl, cl) = p.latitude_deg.to_radians().sin_cos();
        let (so, co) = p.longitude_deg.to_radians().sin_cos();
        match *self {
            EarthShape::Wgs84 => {
                // TR8350.2 Eq. 4-14, with the prime-vertical radius N.
                let n = WGS84_A_M / (1.0 - WGS84_E2 * sl * sl).sqrt();
                Vector3::new(
                    (n + p.altitude_m) * cl * co,
                    (n + p.altitude_m) * cl * so,
                    (n * (1.0 - WGS84_E2) + p.altitude_m) * sl,
                )
            }
            EarthShape::Sphere { radius_m } => {
                let r = radius_m + p.altitude_m;
                Vector3::new(r * cl * co, r * cl * so, r * sl)
            }
        }
    }

    /// ECEF position to geodetic (geocentric for a sphere).
    pub fn to_geodetic(&self, r: &Vector3<f64>) -> Geodetic {
        self.to_geodetic_trig(r).geo
    }

    /// ECEF position to geodetic coordinates together with the sines and
    /// cosines of latitude and longitude, which the local frame needs; computing
    /// them from the coordinates directly avoids four trigonometric calls in the
    /// equations of motion.
    ///
    /// For WGS 84 this is Olson's method (D. K. Olson, 1996, "Converting
    /// Earth-centered, Earth-fixed coordinates to geodetic coordinates", IEEE
    /// Trans. Aerosp. Electron. Syst. 32(1)): a closed-form first guess and one
    /// Newton correction, five square roots and no trigonometric call, accurate
    /// to nanometres from below the surface to far beyond sounding-rocket heights.
    #[inline]
    pub fn to_geodetic_trig(&self, r: &Vector3<f64>) -> GeodeticTrig {
        let mut g = self.to_geodetic_trig_fast(r);
        if g.geo.latitude_deg.is_nan() {
            g.geo.latitude_deg = g.sin_lat.atan2(g.cos_lat).to_degrees();
            g.geo.longitude_deg = g.sin_lon.atan2(g.cos_lon).to_degrees();
        }
        g
    }

    /// [`EarthShape::to_geodetic_trig`] without the latitude and longitude
    /// angles (left NaN): the sines and cosines and the altitude are all the
    /// equations of motion need, and the two arctangents are a tenth of their cost.
    #[inline]
    pub fn to_geodetic_trig_fast(&self, r: &Vector3<f64>) -> GeodeticTrig {
        let p2 = r.x * r.x + r.y * r.y;
        let p = p2.sqrt();
        let (sin_lon, cos_lon) = if p > 0.0 { (r.y / p, r.x / p) } else { (0.0, 1.0) };
        let lon_deg = f64::NAN;
        match *self {
            EarthShape::Wgs84 => {
                if p < 1e-9 {
                    // On the polar axis.
                    let s = if r.z >= 0.0 { 1.0 } else { -1.0 };
                    return GeodeticTrig {
                        geo: Geodetic {
                            latitude_deg: 90.0 * s,
                            longitude_deg: 0.0,
                            altitude_m: r.z.abs() - WGS84_B_M,
                        },
                        sin_lat: s,
                        cos_lat: 0.0,
                        sin_lon: 0.0,
                        cos_lon: 1.0,
                    };
                }
                // Olson's method: a closed-form first guess and one correction.
                const A1: f64 = WGS84_A_M * WGS84_E2;
                const A2: f64 = A1 * A1;
                const A3: f64 = A1 * WGS84_E2 / 2.0;
                const A4: f64 = 2.5 * A2;
                const A5: f64 = A1 + A3;
                const A6: f64 = 1.0 - WGS84_E2;
                let zp = r.z.abs();
                let z2 = r.z * r.z;
                let r2 = p2 + z2;
                let rr = r2.sqrt();
                let (s2, c2) = (z2 / r2, p2 / r2);
                let u = A2 / rr;
                let v = A3 - A4 / rr;
                let (s0, c0) = if c2 > 0.3 {
                    let s = (zp / rr) * (1.0 + c2 * (A1 + u + s2 * v) / rr);
                    (s, (1.0 - s * s).sqrt())
                } else {
                    let c = (p / rr) * (1.0 - s2 * (A5 - u - c2 * v) / rr);
                    ((1.0 - c * c).sqrt(), c)
                };
                let g = 1.0 - WGS84_E2 * s0 * s0;
                let rg = WGS84_A_M / g.sqrt();
                let rf = A6 * rg;
                let du = p - rg * c0;
                let dv = zp - rf * s0;
                let f = c0 * du + s0 * dv;
                let m = c0 * dv - s0 * du;
                let dlat = m / (rf / g + f);
                let h = f + 0.5 * m * dlat;
                // Turn (sin, cos) of the first guess by the small correction dlat
                // (|dlat| < 1e-5 rad: the series below is exact to 1e-20).
                let (sd, cd) = (dlat - dlat * dlat * dlat / 6.0, 1.0 - 0.5 * dlat * dlat);
                let sin_lat = (s0 * cd + c0 * sd).copysign(r.z);
                let cos_lat = c0 * cd - s0 * sd;
                GeodeticTrig {
                    geo: Geodetic {
                        latitude_deg: f64::NAN,
                        longitude_deg: lon_deg,
                        altitude_m: h,
                    },
                    sin_lat,
                    cos_lat,
                    sin_lon,
                    cos_lon,
                }
            }
            EarthShape::Sphere { radius_m } => {
                let rn = (p2 + r.z * r.z).sqrt();
                GeodeticTrig {
                    geo: Geodetic {
                        latitude_deg: f64::NAN,
                        longitude_deg: lon_deg,
                        altitude_m: rn - radius_m,
                    },
                    sin_lat: r.z / rn,
                    cos_lat: p / rn,
                    sin_lon,
                    cos_lon,
                }
            }
        }
    }

    /// Unit vector of local "down" in ECEF at the given latitude/longitude.
    pub fn down_ecef(&self, latitude_deg: f64, longitude_deg: f64) -> Vector3<f64> {
        let m = ned_to_ecef(latitude_deg, longitude_deg);
        m.column(2).into_owned()
    }
}

/// Geodetic coordinates with the sines and cosines of latitude and longitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeodeticTrig {
    pub geo: Geodetic,
    pub sin_lat: f64,
    pub cos_lat: f64,
    pub sin_lon: f64,
    pub cos_lon: f64,
}

impl GeodeticTrig {
    /// Rotation ECEF -> NED at this point.
    #[inline]
    pub fn ecef_to_ned(&self) -> Matrix3<f64> {
        ned_to_ecef_trig(self.sin_lat, self.cos_lat, self.sin_lon, self.cos_lon).transpose()
    }
}

/// Rotation matrix taking NED components to ECEF components at a
/// latitude/longitude (geodetic for WGS 84, geocentric for a sphere).
/// Columns are the north, east and down unit vectors in ECEF.
pub fn ned_to_ecef(latitude_deg: f64, longitude_deg: f64) -> Matrix3<f64> {
    let (sl, cl) = latitude_deg.to_radians().sin_cos();
    let (so, co) = longitude_deg.to_radians().sin_cos();
    ned_to_ecef_trig(sl, cl, so, co)
}

/// [`ned_to_ecef`] from the sines and cosines of latitude and longitude.
#[inline]
pub fn ned_to_ecef_trig(sl: f64, cl: f64, so: f64, co: f64) -> Matrix3<f64> {
    Matrix3::new(
        -sl * co,
        -so,
        -cl * co, //
        -sl * so,
        co,
        -cl * so, //
        cl,
        0.0,
        -sl,
    )
}

/// Rotation matrix taking ECEF components to NED components.
pub fn ecef_to_ned(latitude_deg: f64, longitude_deg: f64) -> Matrix3<f64> {
    ned_to_ecef(latitude_deg, longitude_deg).transpose()
}

/// Earth rotation vector in ECEF (and ECI) components, rad/s.
pub fn earth_rotation_vector(omega_rad_s: f64) -> Vector3<f64> {
    Vector3::new(0.0, 0.0, omega_rad_s)
}

/// Rotation matrix taking ECI components to ECEF components at time t
/// (frames aligned at t = 0, ECEF turned by omega t about z since then).
pub fn eci_to_ecef(t_s: f64, omega_rad_s: f64) -> Matrix3<f64> {
    let (s, c) = (omega_rad_s * t_s).sin_cos();
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// ECI position and velocity to ECEF position and Earth-relative velocity:
/// r_e = C r_i, v_e = C (v_i - omega x r_i).
pub fn eci_to_ecef_state(
    t_s: f64,
    omega_rad_s: f64,
    r_eci: &Vector3<f64>,
    v_eci: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let c = eci_to_ecef(t_s, omega_rad_s);
    let w = earth_rotation_vector(omega_rad_s);
    (c * r_eci, c * (v_eci - w.cross(r_eci)))
}

/// ECEF position and Earth-relative velocity to ECI: r_i = C^T r_e, v_i = C^T v_e + omega x r_i.
pub fn ecef_to_eci_state(
    t_s: f64,
    omega_rad_s: f64,
    r_ecef: &Vector3<f64>,
    v_ecef: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let ct = eci_to_ecef(t_s, omega_rad_s).transpose();
    let r_i = ct * r_ecef;
    let w = earth_rotation_vector(omega_rad_s);
    (r_i, ct * v_ecef + w.cross(&r_i))
}

/// Distance along the surface and initial bearing (deg clockwise from north)
/// from point 1 to point 2: the geodesic on the WGS 84 ellipsoid, or the great
/// circle of a sphere (Karney 2013, "Algorithms for geodesics", J. Geodesy 87,
/// through geographiclib-rs, accurate to nanometres). Latitudes are geodetic on
/// the ellipsoid and geocentric on a sphere, as elsewhere in this module.
pub fn distance_bearing(shape: EarthShape, lat1_deg: f64, lon1_deg: f64, lat2_deg: f64, lon2_deg: f64) -> (f64, f64) {
    use geographiclib_rs::{Geodesic, InverseGeodesic};
    let geodesic = match shape {
        EarthShape::Wgs84 => Geodesic::wgs84(),
        EarthShape::Sphere { radius_m } => Geodesic::new(radius_m, 0.0),
    };
    let (s12, azi1, _azi2, _a12): (f64, f64, f64, f64) = geodesic.inverse(lat1_deg, lon1_deg, lat2_deg, lon2_deg);
    (s12, azi1.rem_euclid(360.0))
}

/// Errors if a position is not finite.
pub fn check_position(field: &str, r: &Vector3<f64>) -> SdpsResult<()> {
    if r.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(SdpsError::invalid(field, format!("{r:?}"), "a finite position"))
    }
}
