//! Atmospheric soundings: a CSV of wind (and optionally temperature and
//! pressure) against altitude, such as a radiosonde ascent or a reanalysis
//! profile for the launch day.
//!
//! File format (one header row, comma separated, `#` starts a comment line):
//!
//! ```text
//! altitude_m,speed_m_s,from_deg[,temperature_k,pressure_pa]
//! 0,5.0,270
//! 1000,8.5,280
//! ```
//!
//! The wind may instead be given by its components, `wind_east_m_s` and
//! `wind_north_m_s` (the profile `sdps weather` writes: `altitude_m,
//! wind_east_m_s, wind_north_m_s, temperature_k, pressure_pa, density_kg_m3`;
//! a density column is not read, the core computes it from temperature and
//! pressure). Other columns are ignored.
//!
//! Altitudes are geometric, above mean sea level, strictly increasing. When
//! both `temperature_k` and `pressure_pa` are present on every row they replace
//! the standard atmosphere: temperature is interpolated linearly and pressure
//! log-linearly (exact for an isothermal layer, within 1e-4 for 1 km layers of
//! standard lapse). Outside the sounding the US 1976 atmosphere continues from
//! the sounding's end: its lapse rates with the temperature offset of the
//! end row, and the pressure integrated hydrostatically from the end row's
//! (the standard layers of a day whose sea-level temperature is shifted by that
//! offset, scaled to the end pressure), so temperature and pressure are
//! continuous at the join and the air stays in hydrostatic balance above it.

use super::atmosphere::{AirState, StandardAtmosphere, P0_STANDARD_PA, T0_STANDARD_K};
use super::wind::WindProfile;
use crate::error::{SdpsError, SdpsResult};
use std::path::Path;

/// Temperature and pressure tabulated against altitude MSL, joined to the
/// standard atmosphere outside the table.
#[derive(Debug, Clone, PartialEq)]
pub struct TabulatedAtmosphere {
    altitude_msl_m: Vec<f64>,
    temperature_k: Vec<f64>,
    ln_pressure: Vec<f64>,
    // The US 1976 layers continued beyond the table's ends: a day whose
    // temperature is shifted by the end's offset, with its pressure scaled to
    // the end's (a constant factor keeps dp/dz = -rho g).
    below: Box<(StandardAtmosphere, f64)>,
    above: Box<(StandardAtmosphere, f64)>,
}

impl TabulatedAtmosphere {
    /// Builds the table from rows of (altitude_msl_m, temperature_k, pressure_pa).
    pub fn new(field: &str, rows: &[(f64, f64, f64)]) -> SdpsResult<Self> {
        if rows.is_empty() {
            return Err(SdpsError::invalid(
                field,
                "[]",
                "at least one row of altitude, temperature, pressure",
            ));
        }
        for (i, w) in rows.iter().enumerate() {
            if !(w.1.is_finite() && w.1 > 100.0 && w.1 < 400.0) {
                return Err(SdpsError::invalid(
                    format!("{field} row {} temperature_k", i + 1),
                    w.1,
                    "a temperature from 100 to 400 K",
                ));
            }
            if !(w.2.is_finite() && w.2 > 0.0 && w.2 < 200_000.0) {
                return Err(SdpsError::invalid(
                    format!("{field} row {} pressure_pa", i + 1),
                    w.2,
                    "a pressure from 0 to 200000 Pa",
                ));
            }
            if i > 0 && w.0 <= rows[i - 1].0 {
                return Err(SdpsError::invalid(
                    format!("{field} row {} altitude_m", i + 1),
                    w.0,
                    "altitudes strictly increasing",
                ));
            }
        }
        let standard = StandardAtmosphere::standard();
        let join = |alt: f64, t: f64, p: f64| -> SdpsResult<(StandardAtmosphere, f64)> {
            let offset = t - standard.at_unchecked(alt).temperature_k;
            let shifted = StandardAtmosphere::with_sea_level(T0_STANDARD_K + offset, P0_STANDARD_PA).map_err(|_| {
                SdpsError::invalid(
                    format!("{field} temperature_k at {alt} m"),
                    t,
                    "a temperature within 100 K of the US 1976 atmosphere there",
                )
            })?;
            let ratio = p / shifted.at_unchecked(alt).pressure_pa;
            Ok((shifted, ratio))
        };
        let first = rows[0];
        let last = rows[rows.len() - 1];
        Ok(TabulatedAtmosphere {
            altitude_msl_m: rows.iter().map(|r| r.0).collect(),
            temperature_k: rows.iter().map(|r| r.1).collect(),
            ln_pressure: rows.iter().map(|r| r.2.ln()).collect(),
            below: Box::new(join(first.0, first.1, first.2)?),
            above: Box::new(join(last.0, last.1, last.2)?),
        })
    }

    /// Air properties at a geometric altitude MSL.
    pub fn at_unchecked(&self, altitude_msl_m: f64) -> AirState {
        let z = &self.altitude_msl_m;
        let n = z.len();
        let continued = |(atm, ratio): &(StandardAtmosphere, f64)| {
            let s = atm.at_unchecked(altitude_msl_m);
            AirState::from_temperature_pressure(s.temperature_k, s.pressure_pa * ratio)
        };
        if altitude_msl_m <= z[0] {
            return continued(&self.below);
        }
        if altitude_msl_m >= z[n - 1] {
            return continued(&self.above);
        }
        let i = z.partition_point(|&v| v <= altitude_msl_m) - 1;
        let f = (altitude_msl_m - z[i]) / (z[i + 1] - z[i]);
        let t = self.temperature_k[i] + f * (self.temperature_k[i + 1] - self.temperature_k[i]);
        let lp = self.ln_pressure[i] + f * (self.ln_pressure[i + 1] - self.ln_pressure[i]);
        AirState::from_temperature_pressure(t, lp.exp())
    }
}

/// A sounding read from a file: always a wind profile, and a temperature and
/// pressure table when the file has those columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Sounding {
    pub wind: WindProfile,
    pub atmosphere: Option<TabulatedAtmosphere>,
}

impl Sounding {
    /// Reads a sounding CSV. Errors name the file, the line and the column.
    pub fn from_csv_path(path: &Path) -> SdpsResult<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SdpsError::file(path, None, format!("cannot read the sounding file: {e}")))?;
        Self::from_csv_str(path, &text)
    }

    /// Parses sounding CSV text; `path` is used in error messages only.
    pub fn from_csv_str(path: &Path, text: &str) -> SdpsResult<Self> {
        let mut reader = crate::csv_file::reader(text);
        let headers = reader
            .headers()
            .map_err(|e| SdpsError::file(path, Some(1), format!("cannot read the header: {e}")))?
            .clone();
        let col = |name: &str| headers.iter().position(|h| h.trim().eq_ignore_ascii_case(name));
        // Wind by components (the profile of `sdps weather`) or by speed and direction.
        let components = col("wind_east_m_s").zip(col("wind_north_m_s"));
        let required: [&str; 3] = if components.is_some() {
            ["altitude_m", "wind_east_m_s", "wind_north_m_s"]
        } else {
            ["altitude_m", "speed_m_s", "from_deg"]
        };
        let mut idx = [0usize; 3];
        for (k, name) in required.iter().enumerate() {
            idx[k] = col(name).ok_or_else(|| {
                SdpsError::file(
                    path,
                    Some(1),
                    format!(
                        "missing column '{name}'; expected a header altitude_m,speed_m_s,from_deg[,temperature_k,pressure_pa] \
                         or altitude_m,wind_east_m_s,wind_north_m_s[,temperature_k,pressure_pa], found '{}'",
                        headers.iter().collect::<Vec<_>>().join(",")
                    ),
                )
            })?;
        }
        let t_col = col("temperature_k");
        let p_col = col("pressure_pa");
        if t_col.is_some() != p_col.is_some() {
            return Err(SdpsError::file(
                path,
                Some(1),
                "give both temperature_k and pressure_pa columns, or neither",
            ));
        }
        let mut wind_rows = Vec::new();
        let mut air_rows = Vec::new();
        for record in reader.records() {
            let record = record.map_err(|e| crate::csv_file::row_error(path, e))?;
            let line = crate::csv_file::line_of(&record);
            let num = |c: usize, name: &str| -> SdpsResult<f64> {
                let cell = record.get(c).unwrap_or("");
                match cell.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(SdpsError::file(
                        path,
                        line,
                        format!("column '{name}': '{cell}' is not a finite number"),
                    )),
                }
            };
            let alt = num(idx[0], "altitude_m")?;
            let (speed, from) = if components.is_some() {
                let east = num(idx[1], "wind_east_m_s")?;
                let north = num(idx[2], "wind_north_m_s")?;
                super::wind::speed_and_from_direction(&nalgebra::Vector3::new(north, east, 0.0))
            } else {
                (num(idx[1], "speed_m_s")?, num(idx[2], "from_deg")?)
            };
            if speed < 0.0 {
                return Err(SdpsError::file(
                    path,
                    line,
                    format!("column 'speed_m_s': {speed} is negative"),
                ));
            }
            if let Some(&(prev, _, _)) = wind_rows.last() {
                if alt <= prev {
                    return Err(SdpsError::file(
                        path,
                        line,
                        format!("column 'altitude_m': {alt} does not increase (previous row {prev})"),
                    ));
                }
            }
            wind_rows.push((alt, speed, from));
            if let (Some(tc), Some(pc)) = (t_col, p_col) {
                air_rows.push((alt, num(tc, "temperature_k")?, num(pc, "pressure_pa")?));
            }
        }
        if wind_rows.is_empty() {
            return Err(SdpsError::file(
                path,
                None,
                "the sounding has a header but no data rows",
            ));
        }
        let name = path.display().to_string();
        let wind = WindProfile::from_speed_direction(&name, &wind_rows)?;
        let atmosphere = if air_rows.is_empty() {
            None
        } else {
            Some(TabulatedAtmosphere::new(&name, &air_rows)?)
        };
        Ok(Sounding { wind, atmosphere })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::atmosphere::{geopotential_from_geometric_m, G0_M_S2};

    #[test]
    fn above_and_below_the_table_the_air_stays_hydrostatic_and_continuous() {
        // A warm table (+12 K on the standard day) ending at 2 km with its own pressure.
        let rows = [(400.0, 295.0, 96_500.0), (2_000.0, 283.0, 80_100.0)];
        let atm = TabulatedAtmosphere::new("t", &rows).unwrap();
        // Continuous at the ends (within rounding).
        for (z, t, p) in rows {
            let s = atm.at_unchecked(z);
            assert!((s.temperature_k - t).abs() < 1e-9 && (s.pressure_pa / p - 1.0).abs() < 1e-12);
        }
        // dp/dH = -rho g0 in geopotential H (US 1976 Eq. 33's hydrostatics), by central
        // differences over 1 m: the truncation error is below 1e-8 relative.
        for z in [100.0, 3_000.0, 15_000.0, 40_000.0] {
            let (a, b) = (atm.at_unchecked(z - 0.5), atm.at_unchecked(z + 0.5));
            let dh = geopotential_from_geometric_m(z + 0.5) - geopotential_from_geometric_m(z - 0.5);
            let dp_dh = (b.pressure_pa - a.pressure_pa) / dh;
            let rho = atm.at_unchecked(z).density_kg_m3;
            assert!(
                (dp_dh / (-rho * G0_M_S2) - 1.0).abs() < 1e-6,
                "at {z} m: {dp_dh} vs {}",
                -rho * G0_M_S2
            );
        }
        // Above the top the temperature keeps the table's offset from the standard day.
        let std = StandardAtmosphere::standard();
        let offset = 283.0 - std.at_unchecked(2_000.0).temperature_k;
        let t10 = atm.at_unchecked(10_000.0).temperature_k;
        assert!((t10 - std.at_unchecked(10_000.0).temperature_k - offset).abs() < 1e-9);
    }
}
