//! The bounds every input is held to before a flight, so that the work stays
//! finite and the physics meaningful. Each limit is far beyond any sounding
//! rocket, so that a real case never meets it, and close enough that a typo
//! (a missing decimal point, 1e300) is caught with a line naming the key, the
//! value and the limit instead of a NaN, a hang or a full disk.

use crate::error::{compact_number, SdpsError, SdpsResult};

/// Longest component dimension or station, m: four times the longest sounding
/// rocket (the 2-stage Black Brant XII is 20 m).
pub const MAX_DIMENSION_M: f64 = 100.0;
/// Heaviest component or vehicle, kg (a Black Brant XII is about 5,000 kg).
pub const MAX_MASS_KG: f64 = 100_000.0;
/// Densest material, kg/m^3 (osmium is 22,590).
pub const MAX_DENSITY_KG_M3: f64 = 25_000.0;
/// Longest rail or tower, m (the longest launch towers are about 50 m).
pub const MAX_RAIL_LENGTH_M: f64 = 100.0;
/// Largest thrust, N (ten times a Black Brant's, above any sounding motor).
pub const MAX_THRUST_N: f64 = 1.0e7;
/// Longest burn, s.
pub const MAX_BURN_TIME_S: f64 = 10_000.0;
/// Fastest initial speed, m/s (beyond orbital speed).
pub const MAX_INITIAL_SPEED_M_S: f64 = 10_000.0;
/// Fastest initial body rate, deg/s (100 revolutions a second).
pub const MAX_INITIAL_RATE_DEG_S: f64 = 36_000.0;
/// Largest canopy side-force coefficient (on the canopy area): gliding canopies
/// reach about 0.5; above 1 the descent's stiff side force asks for millions of steps.
pub const MAX_CANOPY_CY: f64 = 1.0;
/// Most rows a recorded history could ask for (max_time_s / output_step_s),
/// checked before the flight. The flight itself stops recording at
/// `flight::runner`'s limit of 2 million rows (0.8 GB of 52 columns); this
/// looser bound lets a fine output step through for a flight that ends early.
pub const MAX_HISTORY_ROWS: f64 = 1.0e7;

/// Checks `0 < value <= limit`, naming the key and the limit (a value that is
/// not positive gets the usual "a finite number > 0").
pub fn positive_at_most(key: &str, value: f64, limit: f64, unit: &str) -> SdpsResult<f64> {
    let value = crate::error::require_positive(key, value)?;
    if value <= limit {
        Ok(value)
    } else {
        Err(SdpsError::invalid(
            key,
            compact_number(value),
            format!("at most {limit} {unit} (a bound far beyond any sounding rocket)").replace("  ", " "),
        ))
    }
}

/// Checks `|value| <= limit`, naming the key and the limit.
pub fn within(key: &str, value: f64, limit: f64, unit: &str) -> SdpsResult<f64> {
    if value.is_finite() && value.abs() <= limit {
        Ok(value)
    } else {
        Err(SdpsError::invalid(
            key,
            compact_number(value),
            format!("a number from -{limit} to {limit} {unit}")
                .trim_end()
                .to_string(),
        ))
    }
}
