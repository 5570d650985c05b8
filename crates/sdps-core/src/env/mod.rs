//! The environment a flight is computed in: the atmosphere, the Earth and its
//! gravity, and the wind.

pub mod atmosphere;
pub mod earth;
pub mod gravity;
pub mod sounding;
pub mod turbulence;
pub mod wind;

pub use atmosphere::{AirState, LaunchDayOffsets, StandardAtmosphere};
pub use earth::{EarthShape, Geodetic};
pub use gravity::{Gravity, GravityModel};
pub use sounding::{Sounding, TabulatedAtmosphere};
pub use turbulence::{Disturbances, TurbulenceConfig, TurbulenceField, TurbulenceSpec};
pub use wind::{Wind, WindProfile};

/// The atmosphere a flight uses: the standard one (optionally with launch-day
/// offsets) or a sounding's temperature and pressure.
#[derive(Debug, Clone, PartialEq)]
pub enum Atmosphere {
    Standard(StandardAtmosphere),
    Tabulated(TabulatedAtmosphere),
}

impl Default for Atmosphere {
    fn default() -> Self {
        Atmosphere::Standard(StandardAtmosphere::standard())
    }
}

impl Atmosphere {
    /// Air properties at a geometric altitude MSL, without range checks.
    #[inline]
    pub fn at_unchecked(&self, altitude_msl_m: f64) -> AirState {
        match self {
            Atmosphere::Standard(s) => s.at_unchecked(altitude_msl_m),
            Atmosphere::Tabulated(t) => t.at_unchecked(altitude_msl_m),
        }
    }

    /// Air properties at a geometric altitude MSL; errors outside [-5 km, 1000 km] or for NaN.
    pub fn at(&self, altitude_msl_m: f64) -> crate::SdpsResult<AirState> {
        atmosphere::check_altitude("altitude_m", altitude_msl_m)?;
        Ok(self.at_unchecked(altitude_msl_m))
    }
}
