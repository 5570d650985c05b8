//! Numerical integration of the equations of motion.
//!
//! * [`OdeSystem`]: the right-hand side `dy/dt = f(t, y)`.
//! * [`ButcherTableau`]: explicit Runge-Kutta methods as data
//!   ([`EULER`], [`RK4`], [`DORMAND_PRINCE_54`]).
//! * [`RosenbrockW`]: linearly implicit Rosenbrock-W methods as data
//!   ([`ROS34PW2`], the default of a case: L-stable, so its step is not held
//!   by the weathercock oscillation that caps the explicit methods' step;
//!   docs/models/integrators.md).
//! * [`Integrator`]: a one-step driver with fixed steps (Euler, RK4) or
//!   error-controlled steps (DOPRI5, ROS34PW2), dense output on the last
//!   step, and event location ([`Integrator::locate_event`]).
//!
//! This is the simulator's hot path, so the integrator allocates all its work
//! buffers once in [`Integrator::new`]; [`Integrator::step`], [`Integrator::dense`]
//! and [`Integrator::locate_event`] do not touch the heap.
//!
//! # Typical loop
//!
//! ```
//! use sdps_core::integrate::{Direction, FnSystem, Integrator, IntegratorKind, IntegratorSettings};
//!
//! // A ball thrown up at 10 m/s: y = [height, vertical speed].
//! let mut ball = FnSystem::new(|_t, y, dy| {
//!     dy[0] = y[1];
//!     dy[1] = -9.81;
//!     Ok(())
//! });
//! let mut integ = Integrator::new(IntegratorKind::Rk4, 2, IntegratorSettings::default()).unwrap();
//! let (mut t, mut y) = (0.0, [0.0, 10.0]);
//! let mut at_impact = [0.0; 2];
//! let t_impact = loop {
//!     integ.step(&mut ball, &mut t, &mut y, 10.0).unwrap();
//!     if let Some(hit) = integ.locate_event(|_t, y| y[0], Direction::Falling, 1e-9, &mut at_impact) {
//!         break hit.t;
//!     }
//! };
//! assert!((t_impact - 2.0 * 10.0 / 9.81).abs() < 1e-8);
//! ```

mod events;
mod rosenbrock;
mod stepper;
mod tableau;

pub use events::{find_crossing, Direction, EventHit, DEFAULT_EVENT_TOL_S};
pub use rosenbrock::{RosenbrockW, ROS34PW2};
pub use stepper::{Integrator, StepInfo};
pub use tableau::{ButcherTableau, DORMAND_PRINCE_54, EULER, RK4};

use crate::error::{require_non_negative, require_positive, SdpsError, SdpsResult};

/// A system of first-order ODEs `dy/dt = f(t, y)`.
///
/// `&mut self` lets an implementation cache work between calls (e.g. the last
/// atmosphere look-up). It must still be a function of `(t, y)` and of state
/// that changes only between steps: the integrator calls it at trial points
/// (stages, rejected steps) that are not part of the trajectory.
pub trait OdeSystem {
    /// Writes dy/dt at (t, y) into `dydt` (same length as y). An Err stops the integration.
    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> SdpsResult<()>;
}

impl<S: OdeSystem + ?Sized> OdeSystem for &mut S {
    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> SdpsResult<()> {
        (**self).derivative(t, y, dydt)
    }
}

/// Adapter turning a closure `FnMut(t, y, dydt) -> SdpsResult<()>` into an
/// [`OdeSystem`] (a newtype rather than a blanket impl, so that types
/// elsewhere stay free to implement the trait).
pub struct FnSystem<F>(pub F);

impl<F> FnSystem<F>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> SdpsResult<()>,
{
    /// Wraps `f`; going through this constructor lets the compiler infer the
    /// closure's argument and return types.
    pub fn new(f: F) -> Self {
        FnSystem(f)
    }
}

impl<F> OdeSystem for FnSystem<F>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> SdpsResult<()>,
{
    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> SdpsResult<()> {
        (self.0)(t, y, dydt)
    }
}

/// Which integration method to use (the `integrator` key of a case).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Deserialize, serde::Serialize, schemars::JsonSchema,
)]
#[serde(rename_all = "lowercase")]
pub enum IntegratorKind {
    /// Forward Euler, fixed step (tests and comparisons only).
    Euler,
    /// Classic 4th-order Runge-Kutta, fixed step.
    #[serde(alias = "rk-4", alias = "runge-kutta-4")]
    Rk4,
    /// Dormand-Prince 5(4) with error control and dense output.
    #[serde(alias = "dopri5", alias = "rk45", alias = "dopri", alias = "dormand-prince")]
    Dopri45,
    /// Rang & Angermann's Rosenbrock-W method ROS34PW2: order 3(2), L-stable,
    /// error control and a cubic dense output; a finite-difference Jacobian
    /// kept over several steps. Not held by the stability limit of the
    /// weathercock oscillation that caps the explicit methods' step (default).
    #[default]
    #[serde(alias = "rosenbrock", alias = "rosw")]
    Ros34pw2,
}

impl IntegratorKind {
    /// The coefficients of the method.
    pub fn tableau(self) -> &'static ButcherTableau {
        match self {
            IntegratorKind::Euler => &EULER,
            IntegratorKind::Rk4 => &RK4,
            IntegratorKind::Dopri45 => &DORMAND_PRINCE_54,
            // A W-method with W = 0 is this explicit method (see `RosenbrockW`).
            IntegratorKind::Ros34pw2 => &ROS34PW2.explicit,
        }
    }

    /// The Rosenbrock-W coefficients, for the linearly implicit methods.
    pub fn rosenbrock(self) -> Option<&'static RosenbrockW> {
        match self {
            IntegratorKind::Ros34pw2 => Some(&ROS34PW2),
            _ => None,
        }
    }

    /// Whether the step size is error-controlled.
    pub fn is_adaptive(self) -> bool {
        self.tableau().is_adaptive()
    }

    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            IntegratorKind::Euler => "euler",
            IntegratorKind::Rk4 => "rk4",
            IntegratorKind::Dopri45 => "dopri45",
            IntegratorKind::Ros34pw2 => "ros34pw2",
        }
    }
}

impl std::fmt::Display for IntegratorKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Step-size settings (the `simulation` section of a case).
///
/// * `step_s`: the step of the fixed-step methods, and the first trial step
///   of the adaptive one (which then chooses its own).
/// * `rtol`, `atol`: the adaptive method keeps the RMS over components of
///   `err_i / (atol + rtol * max(|y_i|, |y_new_i|))` at or below 1 per step
///   (HNW I, §II.4, eq. 4.10-4.11). Ignored by fixed-step methods.
/// * `min_step_s`, `max_step_s`: bounds of the adaptive step. A step that
///   must shrink below `min_step_s` to meet the tolerance stops the run
///   (usually a discontinuity in the model or a non-finite quantity).
///   `max_step_s` also limits how far apart events can be while still being
///   seen (a sign change that happens twice within one step is invisible).
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(default)]
pub struct IntegratorSettings {
    pub step_s: f64,
    pub rtol: f64,
    pub atol: f64,
    pub min_step_s: f64,
    pub max_step_s: f64,
}

impl Default for IntegratorSettings {
    fn default() -> Self {
        IntegratorSettings {
            step_s: 0.01,
            rtol: 1e-6,
            atol: 1e-6,
            min_step_s: 1e-10,
            max_step_s: 1.0,
        }
    }
}

impl IntegratorSettings {
    /// Checks every field, naming the first bad one (`simulation.<field>`).
    pub fn validate(&self) -> SdpsResult<()> {
        require_positive("simulation.step_s", self.step_s)?;
        require_non_negative("simulation.rtol", self.rtol)?;
        // atol must be > 0: with atol = 0 the error weight of a component
        // passing through zero is zero and the step size collapses.
        require_positive("simulation.atol", self.atol)?;
        require_non_negative("simulation.min_step_s", self.min_step_s)?;
        require_positive("simulation.max_step_s", self.max_step_s)?;
        if self.min_step_s > self.max_step_s {
            return Err(SdpsError::invalid(
                "simulation.min_step_s",
                self.min_step_s,
                format!("a value <= simulation.max_step_s ({})", self.max_step_s),
            ));
        }
        Ok(())
    }
}
