//! Lower stages of a staged case (`[[stages]]`).
//!
//! A staged vehicle is the upper stage (the components without a `stage`, the
//! case's `[motor]` and `[recovery]`) on top of lower stages listed in the
//! order they separate: the first burns from the pad and separates first.
//! Before a separation the stack flies as one rigid body with the motor of its
//! lowest stage; at the separation the state splits and the dropped stage flies
//! on, with its own motor state and recovery, to its own landing point
//! (`crate::flight::staging`).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{MotorConfig, RecoveryConfig};

/// What a motor's `ignition_time_s` counts from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum IgnitionAfter {
    /// The start of the flight (the launch).
    #[default]
    Launch,
    /// The separation of the stage below (air start of an upper stage).
    Separation,
    /// The burnout of another motor of the same stage
    /// (`ignition_after_motor`, default the stage's `motor`).
    Burnout,
    /// Climbing through `ignition_altitude_m` above the pad (an air start).
    Altitude,
}

/// What separates a stage from the stack above it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SeparationTrigger {
    /// `delay_s` after the burnout of the stage's motor.
    Burnout,
    /// At `time_s` after the launch (plus `delay_s`).
    Time,
    /// Climbing through `altitude_m` above the pad (plus `delay_s`).
    Altitude,
}

/// The separation of a stage.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SeparationConfig {
    pub trigger: SeparationTrigger,
    /// Delay after the trigger, s.
    #[serde(default)]
    pub delay_s: f64,
    /// The time of a `time` trigger, s after the launch.
    #[serde(default)]
    pub time_s: Option<f64>,
    /// The altitude of an `altitude` trigger, m above the pad.
    #[serde(default)]
    pub altitude_m: Option<f64>,
    /// Impulse of the separation mechanism along the body axis, pushing the
    /// stages apart (equal and opposite), N s.
    #[serde(default)]
    pub impulse_n_s: f64,
}

/// A lower stage: its name (components name it in `stage`), its motor, when
/// it separates and its recovery.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StageConfig {
    /// Unique name ("booster"); its results are the body of that name.
    pub name: String,
    /// The stage's motor (the first stage's lights at launch).
    #[serde(default)]
    pub motor: MotorConfig,
    /// More motors of the stage (a cluster of different motors, air starts):
    /// see the case's `[[motors]]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub motors: Vec<MotorConfig>,
    pub separation: SeparationConfig,
    /// The stage's own parachutes after separation.
    #[serde(default)]
    pub recovery: RecoveryConfig,
}
