//! One error type for the whole core. Every variant carries what a user needs
//! to fix the input: the field (a key path where there is one), the offending
//! value, and what was expected.

use std::path::PathBuf;

/// Result alias used throughout the core.
pub type SdpsResult<T> = Result<T, SdpsError>;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SdpsError {
    /// A value outside its valid domain (NaN, negative mass, altitude below the model, ...).
    #[error("{field} = {value}: expected {expected}")]
    InvalidValue {
        field: String,
        value: String,
        expected: String,
    },

    /// A data file that cannot be read or does not have the expected content.
    #[error("{}{}: {message}", path.display(), line.map(|l| format!(", line {l}")).unwrap_or_default())]
    File {
        path: PathBuf,
        line: Option<usize>,
        message: String,
    },

    /// A case (configuration) that cannot be used as written.
    #[error("{0}")]
    Config(String),

    /// A simulation that could not continue (the partial result is kept by the caller).
    #[error("simulation stopped: {0}")]
    Simulation(String),
}

impl SdpsError {
    /// Shorthand for [`SdpsError::InvalidValue`].
    pub fn invalid(field: impl Into<String>, value: impl ToString, expected: impl Into<String>) -> Self {
        SdpsError::InvalidValue {
            field: field.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }

    /// Shorthand for [`SdpsError::File`].
    pub fn file(path: impl Into<PathBuf>, line: Option<usize>, message: impl Into<String>) -> Self {
        SdpsError::File {
            path: path.into(),
            line,
            message: message.into(),
        }
    }

    /// The key path the error is about (`motor.tank.volume_m3`,
    /// `recovery.parachutes[0].cd`), or the name of the argument for errors of
    /// a function's input (`altitude_m`); `None` where there is none.
    ///
    /// - [`SdpsError::InvalidValue`]: its `field`.
    /// - [`SdpsError::Config`]: the key path that leads the message
    ///   (`"<key>: <reason>"`, `"<key> = <value>: <reason>"` or
    ///   `"<key> (<name>): <reason>"`). A leading case-file path, as
    ///   [`Case::from_path`](crate::case::Case::from_path) writes it
    ///   (`"<file>: <key>: <reason>"`), is skipped: a first part that holds a
    ///   path separator or ends in `.toml` or `.json` is taken for a file.
    ///   `None` when the message does not start with a key path (a component
    ///   name with spaces in it, for example, is not read as one).
    /// - [`SdpsError::File`] and [`SdpsError::Simulation`]: `None`.
    pub fn key(&self) -> Option<String> {
        match self {
            SdpsError::InvalidValue { field, .. } => Some(field.clone()),
            SdpsError::Config(message) => config_key(message).map(str::to_string),
            SdpsError::File { .. } | SdpsError::Simulation(_) => None,
        }
    }

    /// The line (from 1) of the file the error is about, where it is known:
    /// the `line` of [`SdpsError::File`], or the `" (line N)"` that ends the
    /// message of a [`SdpsError::Config`] read from a TOML case.
    pub fn line(&self) -> Option<usize> {
        match self {
            SdpsError::File { line, .. } => *line,
            SdpsError::Config(message) => {
                let rest = message.strip_suffix(')')?;
                let start = rest.rfind(" (line ")?;
                rest[start + " (line ".len()..].parse().ok()
            }
            SdpsError::InvalidValue { .. } | SdpsError::Simulation(_) => None,
        }
    }
}

/// Whether the first `": "`-separated part of a message names a file (a path
/// with a separator in it, or a `.toml` or `.json` file name).
fn is_file_prefix(part: &str) -> bool {
    let lower = part.to_ascii_lowercase();
    part.contains('/') || part.contains('\\') || lower.ends_with(".toml") || lower.ends_with(".json")
}

/// Whether `text` reads as a key path: names of letters, digits, `_` or `-`
/// joined by `.`, each optionally followed by `[index]` parts.
fn is_key_path(text: &str) -> bool {
    !text.is_empty()
        && text.split('.').all(|segment| {
            let name_end = segment.find('[').unwrap_or(segment.len());
            let (name, mut indices) = segment.split_at(name_end);
            if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
                return false;
            }
            while !indices.is_empty() {
                let Some(close) = indices.find(']') else {
                    return false;
                };
                let index = &indices[1..close];
                if !indices.starts_with('[') || index.is_empty() || index.contains('[') {
                    return false;
                }
                indices = &indices[close + 1..];
            }
            true
        })
}

/// The key path that leads a [`SdpsError::Config`] message (see [`SdpsError::key`]).
fn config_key(message: &str) -> Option<&str> {
    let rest = match message.split_once(": ") {
        Some((first, rest)) if is_file_prefix(first) => rest,
        _ => message,
    };
    // "<key>: <reason>", "<key> = <value>: <reason>" or "<key> (<name>): <reason>".
    let (head, _reason) = rest.split_once(": ")?;
    let key = [" = ", " ("]
        .iter()
        .filter_map(|sep| head.find(sep))
        .min()
        .map_or(head, |end| &head[..end]);
    is_key_path(key).then_some(key)
}

/// A number as an error message shows it: as Rust prints it, but in
/// exponent form when very large or very small (1e300 would be 301 digits).
pub fn compact_number(value: f64) -> String {
    let a = value.abs();
    if value.is_finite() && a != 0.0 && !(1e-4..1e9).contains(&a) {
        format!("{value:e}")
    } else {
        value.to_string()
    }
}

/// Checks that `value` is finite; names the field otherwise.
pub fn require_finite(field: &str, value: f64) -> SdpsResult<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(SdpsError::invalid(field, compact_number(value), "a finite number"))
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn require_positive(field: &str, value: f64) -> SdpsResult<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SdpsError::invalid(field, compact_number(value), "a finite number > 0"))
    }
}

/// Checks that `value` is finite and not negative.
pub fn require_non_negative(field: &str, value: f64) -> SdpsResult<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(SdpsError::invalid(field, compact_number(value), "a finite number >= 0"))
    }
}

/// Checks that `value` lies in the closed interval [lo, hi].
pub fn require_in_range(field: &str, value: f64, lo: f64, hi: f64, unit: &str) -> SdpsResult<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(SdpsError::invalid(
            field,
            compact_number(value),
            format!("a number from {lo} to {hi} {unit}").trim_end().to_string(),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(message: &str) -> SdpsError {
        SdpsError::Config(message.to_string())
    }

    #[test]
    fn key_of_an_invalid_value_is_its_field() {
        let e = SdpsError::invalid("vehicle.mass.mass_kg", -1.0, "a finite number > 0");
        assert_eq!(e.key().as_deref(), Some("vehicle.mass.mass_kg"));
        assert_eq!(e.to_string(), "vehicle.mass.mass_kg = -1: expected a finite number > 0");
        assert_eq!(e.line(), None);
    }

    #[test]
    fn key_of_a_config_message_is_its_leading_key_path() {
        for (message, key) in [
            (
                "motor.tank.volume_m3: missing: this key is required",
                Some("motor.tank.volume_m3"),
            ),
            (
                "vehicle.mass.mass_kg: invalid type: string \"a\", expected f64",
                Some("vehicle.mass.mass_kg"),
            ),
            (
                "recovery.parachutes[0].name: expected a non-empty name",
                Some("recovery.parachutes[0].name"),
            ),
            (
                "recovery.parachutes[1] (drogue): give cds_m2, or cd and diameter_m",
                Some("recovery.parachutes[1]"),
            ),
            (
                "montecarlo.vary[2].key = \"x\": varied twice",
                Some("montecarlo.vary[2].key"),
            ),
            (
                "vehicle.components.nose_cone.length_m: missing: shape = \"tube\" needs length_m",
                Some("vehicle.components.nose_cone.length_m"),
            ),
            (
                "launch.rail.lenght_m: unknown key, expected one of `length_m` (line 12)",
                Some("launch.rail.lenght_m"),
            ),
            (
                "initial: give either [launch.rail] or [initial], not both",
                Some("initial"),
            ),
            // A prefix naming the field around an inner error: the outer key leads.
            (
                "montecarlo.vary[0]: vehicle.mass.mass_kg = -1: expected a finite number > 0",
                Some("montecarlo.vary[0]"),
            ),
            // No key path at the start.
            ("key path \"a..b\": empty segment", None),
            (
                "vehicle.components.nose cone.length_m: missing: shape = \"tube\" needs length_m",
                None,
            ),
            ("no colon here", None),
            ("", None),
        ] {
            assert_eq!(config(message).key().as_deref(), key, "{message}");
        }
    }

    #[test]
    fn key_skips_the_case_file_prefix() {
        for (message, key) in [
            (
                "examples/case.toml: vehicle.mass.mass_kg: missing: this key is required",
                Some("vehicle.mass.mass_kg"),
            ),
            (
                "case.toml: motor: give propellant_mass_kg or oxidizer_mass_kg/fuel_mass_kg, not both",
                Some("motor"),
            ),
            (
                "C:\\cases\\case.TOML: launch.rail.length_m: invalid type (line 3)",
                Some("launch.rail.length_m"),
            ),
            (
                "/tmp/my case.json: aerodynamics.cd: invalid type: string \"x\", expected f64",
                Some("aerodynamics.cd"),
            ),
            ("/tmp/case.toml: invalid type: map, expected a case", None),
            ("/tmp/case.toml: vehicle (line 3)", None),
            ("/tmp/case.toml: expected a table (line 1)", None),
        ] {
            assert_eq!(config(message).key().as_deref(), key, "{message}");
        }
    }

    #[test]
    fn files_and_simulations_have_no_key() {
        let e = SdpsError::file("aero/table.csv", Some(7), "expected 5 columns");
        assert_eq!(e.key(), None);
        assert_eq!(e.line(), Some(7));
        assert_eq!(e.to_string(), "aero/table.csv, line 7: expected 5 columns");
        let e = SdpsError::Simulation("the state is not finite".into());
        assert_eq!(e.key(), None);
        assert_eq!(e.line(), None);
    }

    #[test]
    fn line_of_a_config_message() {
        assert_eq!(config("launch.rail.length_m: invalid type (line 12)").line(), Some(12));
        assert_eq!(config("case.toml: launch: unknown key (line 3)").line(), Some(3));
        assert_eq!(config("launch.rail.length_m: invalid type").line(), None);
        assert_eq!(config("vehicle (line x)").line(), None);
    }
}
