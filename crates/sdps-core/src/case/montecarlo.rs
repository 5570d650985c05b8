//! The `[montecarlo]` section of a case file: how many samples, the seed, the
//! inputs to perturb and the failures to inject.
//!
//! ```toml
//! [montecarlo]
//! samples = 500
//! seed = 1
//! [[montecarlo.vary]]
//! key = "aerodynamics.scale.cd"
//! dist = "normal"
//! relative_sd = 0.10            # 10 % of the nominal value (or `sd` in the key's unit)
//! [[montecarlo.vary]]
//! key = "environment.wind.from_deg"
//! dist = "uniform_direction"    # 0 to 360 deg
//! [[montecarlo.fail]]
//! what = "recovery.parachutes.main"   # does not deploy: the vehicle falls ballistic
//! probability = 0.02
//! [[montecarlo.fail]]
//! what = "motor.early_burnout"        # burns out at a uniform fraction of the burn
//! probability = 0.01
//! ```

use crate::error::{SdpsError, SdpsResult};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Monte Carlo settings of a case.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MonteCarloConfig {
    /// Number of flights.
    #[serde(default = "default_samples")]
    pub samples: u64,
    /// Seed of the random draws; sample i depends on (seed, i) only.
    #[serde(default)]
    pub seed: u64,
    /// Samples per chunk of the output (and per task on a cluster).
    #[serde(default)]
    pub chunk_size: Option<u64>,
    /// Inputs to perturb, each a key path of the case with a distribution.
    #[serde(default)]
    pub vary: Vec<Perturbation>,
    /// Failures to inject, each with a probability.
    #[serde(default)]
    pub fail: Vec<FailureConfig>,
}

fn default_samples() -> u64 {
    100
}

/// Distributions of a perturbed input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Distribution {
    /// Normal with `mean` (default: the case's value) and `sd` or `relative_sd`.
    Normal,
    /// Normal restricted to [`low`, `high`] (either may be omitted).
    TruncatedNormal,
    /// Uniform on [`low`, `high`).
    Uniform,
    /// A direction uniform on [0, 360) deg (for azimuths and wind directions).
    UniformDirection,
}

/// One perturbed input.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Perturbation {
    /// Key path of the case, e.g. `launch.rail.elevation_deg`,
    /// `recovery.parachutes.main.cd` (array elements by their `name`).
    pub key: String,
    pub dist: Distribution,
    /// Mean of a normal (default: the value in the case).
    #[serde(default)]
    pub mean: Option<f64>,
    /// Standard deviation, in the unit of the key.
    #[serde(default)]
    pub sd: Option<f64>,
    /// Standard deviation as a fraction of |mean|.
    #[serde(default)]
    pub relative_sd: Option<f64>,
    /// Lower bound (uniform, truncated normal).
    #[serde(default)]
    pub low: Option<f64>,
    /// Upper bound (uniform, truncated normal).
    #[serde(default)]
    pub high: Option<f64>,
}

/// One injected failure.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FailureConfig {
    /// `motor.no_ignition` (every copy of the stage's `motor`), `motor.early_burnout`,
    /// `motors.<motor>.no_ignition` (one motor of a set, by its label: "motor_2" of a
    /// ring of `motor.count` copies, or a `[[motors]]` name), `recovery.parachutes.<name>`
    /// (the parachute does not deploy), `stages.<stage>.motor.no_ignition`,
    /// `stages.<stage>.motor.early_burnout` or `stages.<stage>.recovery.parachutes.<name>`
    /// (a lower stage's).
    pub what: String,
    /// Probability that the failure occurs in a flight, 0 to 1.
    pub probability: f64,
    /// For `motor.early_burnout` (and a stage's): the burn ends at a fraction of its duration drawn
    /// uniformly from [min_fraction, max_fraction) (default 0 to 1).
    #[serde(default)]
    pub min_fraction: Option<f64>,
    #[serde(default)]
    pub max_fraction: Option<f64>,
}

/// A failure, resolved against the case.
#[derive(Debug, Clone, PartialEq)]
pub enum FailureKind {
    NoIgnition,
    EarlyBurnout {
        min_fraction: f64,
        max_fraction: f64,
    },
    /// Index of the parachute in `recovery.parachutes`.
    Parachute(usize),
    /// A lower stage's parachute: the stage's index in `[[stages]]` and the
    /// parachute's in its `recovery.parachutes`.
    StageParachute {
        stage: usize,
        index: usize,
    },
    /// One motor of the upper stage's set does not ignite (`motors.<label>.no_ignition`):
    /// a cluster's thrust then pushes off the axis.
    SetMotorNoIgnition {
        label: String,
    },
    /// A lower stage's motors do not ignite (`stages.<stage>.motor.no_ignition`).
    StageNoIgnition {
        stage: usize,
    },
    /// A lower stage's `motor` burns out early (`stages.<stage>.motor.early_burnout`),
    /// at a fraction of its burn drawn from [min_fraction, max_fraction).
    StageEarlyBurnout {
        stage: usize,
        min_fraction: f64,
        max_fraction: f64,
    },
}

/// A distribution with checked, complete parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Resolved {
    Normal { mean: f64, sd: f64 },
    TruncatedNormal { mean: f64, sd: f64, low: f64, high: f64 },
    Uniform { low: f64, high: f64 },
    UniformDirection,
}

impl Perturbation {
    /// Checks the parameters and fills the defaults from the case's value at the key.
    /// `nominal` is the case's value there (None when the key has no number).
    pub fn resolve(&self, field: &str, nominal: Option<f64>) -> SdpsResult<Resolved> {
        let unused = |name: &str, v: Option<f64>| -> SdpsResult<()> {
            match v {
                Some(_) => Err(SdpsError::Config(format!(
                    "{field}.{name}: not used by dist = \"{}\"",
                    self.dist_name()
                ))),
                None => Ok(()),
            }
        };
        let finite = |name: &str, v: f64| -> SdpsResult<f64> {
            if v.is_finite() {
                Ok(v)
            } else {
                Err(SdpsError::invalid(format!("{field}.{name}"), v, "a finite number"))
            }
        };
        match self.dist {
            Distribution::Normal | Distribution::TruncatedNormal => {
                let mean = match (self.mean, nominal) {
                    (Some(m), _) => finite("mean", m)?,
                    (None, Some(n)) => n,
                    (None, None) => {
                        return Err(SdpsError::Config(format!(
                            "{field}.mean: missing: the case has no number at {} to take as the mean",
                            self.key
                        )))
                    }
                };
                let sd = match (self.sd, self.relative_sd) {
                    (Some(_), Some(_)) => {
                        return Err(SdpsError::Config(format!("{field}: give sd or relative_sd, not both")))
                    }
                    (Some(sd), None) => {
                        if !(sd.is_finite() && sd >= 0.0) {
                            return Err(SdpsError::invalid(format!("{field}.sd"), sd, "a finite number >= 0"));
                        }
                        sd
                    }
                    (None, Some(r)) => {
                        if !(r.is_finite() && r >= 0.0) {
                            return Err(SdpsError::invalid(
                                format!("{field}.relative_sd"),
                                r,
                                "a finite fraction >= 0 (0.1 = 10 %)",
                            ));
                        }
                        r * mean.abs()
                    }
                    (None, None) => {
                        return Err(SdpsError::Config(format!(
                            "{field}.sd: missing: a normal needs sd (in the key's unit) or relative_sd"
                        )))
                    }
                };
                if self.dist == Distribution::Normal {
                    unused("low", self.low)?;
                    unused("high", self.high)?;
                    return Ok(Resolved::Normal { mean, sd });
                }
                let low = self
                    .low
                    .map(|v| finite("low", v))
                    .transpose()?
                    .unwrap_or(f64::NEG_INFINITY);
                let high = self
                    .high
                    .map(|v| finite("high", v))
                    .transpose()?
                    .unwrap_or(f64::INFINITY);
                if self.low.is_none() && self.high.is_none() {
                    return Err(SdpsError::Config(format!(
                        "{field}.low: missing: a truncated normal needs low, high or both"
                    )));
                }
                if low >= high {
                    return Err(SdpsError::invalid(
                        format!("{field}.high"),
                        high,
                        format!("a bound above low = {low}"),
                    ));
                }
                if sd == 0.0 && !(low..=high).contains(&mean) {
                    return Err(SdpsError::invalid(
                        format!("{field}.mean"),
                        mean,
                        format!("a mean within [{low}, {high}] when sd = 0"),
                    ));
                }
                Ok(Resolved::TruncatedNormal { mean, sd, low, high })
            }
            Distribution::Uniform => {
                unused("mean", self.mean)?;
                unused("sd", self.sd)?;
                unused("relative_sd", self.relative_sd)?;
                let low = finite("low", self.low.ok_or_else(|| missing(field, "low"))?)?;
                let high = finite("high", self.high.ok_or_else(|| missing(field, "high"))?)?;
                if low >= high {
                    return Err(SdpsError::invalid(
                        format!("{field}.high"),
                        high,
                        format!("a bound above low = {low}"),
                    ));
                }
                Ok(Resolved::Uniform { low, high })
            }
            Distribution::UniformDirection => {
                for (n, v) in [
                    ("mean", self.mean),
                    ("sd", self.sd),
                    ("relative_sd", self.relative_sd),
                    ("low", self.low),
                    ("high", self.high),
                ] {
                    unused(n, v)?;
                }
                Ok(Resolved::UniformDirection)
            }
        }
    }

    fn dist_name(&self) -> &'static str {
        match self.dist {
            Distribution::Normal => "normal",
            Distribution::TruncatedNormal => "truncated_normal",
            Distribution::Uniform => "uniform",
            Distribution::UniformDirection => "uniform_direction",
        }
    }
}

fn missing(field: &str, name: &str) -> SdpsError {
    SdpsError::Config(format!(
        "{field}.{name}: missing: dist = \"uniform\" needs low and high"
    ))
}

impl FailureConfig {
    /// Checks the probability and names the failure; `parachutes` are the case's parachute names.
    /// `parachutes`: the case's; `stages`: each lower stage's name and parachutes.
    /// The range of an early burnout's fraction of the burn: 0 <= min < max <= 1.
    fn fractions(&self, field: &str) -> SdpsResult<(f64, f64)> {
        let lo = self.min_fraction.unwrap_or(0.0);
        let hi = self.max_fraction.unwrap_or(1.0);
        if !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo < hi && hi <= 1.0) {
            return Err(SdpsError::Config(format!(
                "{field}: min_fraction = {lo}, max_fraction = {hi}: expected 0 <= min_fraction < max_fraction <= 1"
            )));
        }
        Ok((lo, hi))
    }

    pub fn resolve(
        &self,
        field: &str,
        parachutes: &[String],
        stages: &[(String, Vec<String>)],
        motor_labels: &[String],
    ) -> SdpsResult<FailureKind> {
        if !(self.probability.is_finite() && (0.0..=1.0).contains(&self.probability)) {
            return Err(SdpsError::invalid(
                format!("{field}.probability"),
                self.probability,
                "a probability from 0 to 1",
            ));
        }
        let fractions_unused = || -> SdpsResult<()> {
            if self.min_fraction.is_some() || self.max_fraction.is_some() {
                Err(SdpsError::Config(format!(
                    "{field}.min_fraction: only used by an early burnout (what = \"motor.early_burnout\" or \
                     \"stages.<stage>.motor.early_burnout\")"
                )))
            } else {
                Ok(())
            }
        };
        match self.what.as_str() {
            "motor.no_ignition" => {
                fractions_unused()?;
                Ok(FailureKind::NoIgnition)
            }
            "motor.early_burnout" => {
                let (lo, hi) = self.fractions(field)?;
                Ok(FailureKind::EarlyBurnout {
                    min_fraction: lo,
                    max_fraction: hi,
                })
            }
            other => {
                // stages.<stage>.recovery.parachutes.<name>: a lower stage's parachute.
                if let Some(label) = other
                    .strip_prefix("motors.")
                    .and_then(|r| r.strip_suffix(".no_ignition"))
                {
                    fractions_unused()?;
                    if motor_labels.len() > 1 && motor_labels.iter().any(|l| l == label) {
                        return Ok(FailureKind::SetMotorNoIgnition {
                            label: label.to_string(),
                        });
                    }
                    return Err(SdpsError::invalid(
                        format!("{field}.what"),
                        format!("\"{other}\""),
                        if motor_labels.len() > 1 {
                            format!(
                                "motors.<motor>.no_ignition with one of the motors {}",
                                motor_labels.join(", ")
                            )
                        } else {
                            "motor.no_ignition: the case has one motor".to_string()
                        },
                    ));
                }
                // stages.<stage>.motor.<failure>: a lower stage's motor, by the stage's name.
                let stage_of = |suffix: &str| -> Option<SdpsResult<usize>> {
                    let stage = other.strip_prefix("stages.")?.strip_suffix(suffix)?;
                    Some(stages.iter().position(|(name, _)| name == stage).ok_or_else(|| {
                        let names: Vec<&str> = stages.iter().map(|(n, _)| n.as_str()).collect();
                        SdpsError::invalid(
                            format!("{field}.what"),
                            format!("\"{other}\""),
                            format!("stages.<stage>{suffix} with one of the stages {}", names.join(", ")),
                        )
                    }))
                };
                if let Some(stage) = stage_of(".motor.early_burnout") {
                    let (lo, hi) = self.fractions(field)?;
                    return Ok(FailureKind::StageEarlyBurnout {
                        stage: stage?,
                        min_fraction: lo,
                        max_fraction: hi,
                    });
                }
                if let Some(stage) = stage_of(".motor.no_ignition") {
                    fractions_unused()?;
                    return Ok(FailureKind::StageNoIgnition { stage: stage? });
                }
                if let Some(rest) = other.strip_prefix("stages.") {
                    fractions_unused()?;
                    let found = stages.iter().enumerate().find_map(|(k, (stage, chutes))| {
                        let name = rest
                            .strip_prefix(stage.as_str())?
                            .strip_prefix(".recovery.parachutes.")?;
                        chutes
                            .iter()
                            .position(|p| p == name)
                            .map(|index| FailureKind::StageParachute { stage: k, index })
                    });
                    return found.ok_or_else(|| {
                        let known: Vec<String> = stages
                            .iter()
                            .flat_map(|(st, chutes)| {
                                chutes
                                    .iter()
                                    .map(move |c| format!("stages.{st}.recovery.parachutes.{c}"))
                            })
                            .collect();
                        SdpsError::Config(format!(
                            "{field}.what = \"{other}\": the case has no such stage parachute (it has: {})",
                            if known.is_empty() {
                                "none".to_string()
                            } else {
                                known.join(", ")
                            }
                        ))
                    });
                }
                if let Some(name) = other.strip_prefix("recovery.parachutes.") {
                    fractions_unused()?;
                    return parachutes
                        .iter()
                        .position(|p| p == name)
                        .map(FailureKind::Parachute)
                        .ok_or_else(|| {
                            SdpsError::Config(format!(
                                "{field}.what = \"{other}\": the case has no parachute named \"{name}\" (it has: {})",
                                if parachutes.is_empty() {
                                    "none".to_string()
                                } else {
                                    parachutes.join(", ")
                                }
                            ))
                        });
                }
                Err(SdpsError::Config(format!(
                    "{field}.what = \"{other}\": expected \"motor.no_ignition\", \"motor.early_burnout\", \
                     \"motors.<motor>.no_ignition\", \"recovery.parachutes.<name>\", \
                     \"stages.<stage>.motor.no_ignition\", \"stages.<stage>.motor.early_burnout\" or \
                     \"stages.<stage>.recovery.parachutes.<name>\""
                )))
            }
        }
    }
}
