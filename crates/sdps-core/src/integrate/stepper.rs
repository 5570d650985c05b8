//! The one-step driver shared by every tableau.

use super::events::{find_crossing, Direction, EventHit, DEFAULT_EVENT_TOL_S};
use super::{ButcherTableau, IntegratorKind, IntegratorSettings, OdeSystem};
use crate::error::{SdpsError, SdpsResult};

mod rosenbrock_step;
use rosenbrock_step::RosenbrockWork;

/// Safety factor of the step-size controller (HNW I, §II.4, eq. 4.13: "fac").
const SAFETY: f64 = 0.9;
/// Smallest step-size ratio per attempt ("facmin").
const FAC_MIN: f64 = 0.2;
/// Largest step-size ratio after an accepted step ("facmax"; Hairer's dopri5
/// uses 10).
const FAC_MAX: f64 = 10.0;
/// A step that would end within this fraction of a step before `t_max` is
/// stretched to end on `t_max` (Hairer's `dopri5.f`: `x + 1.01 h > xend`).
/// This avoids a sliver of a last step, e.g. 1e-15 s left over by roundoff
/// after ten steps of 0.1 s.
const LAST_STEP_STRETCH: f64 = 1.01;

/// The end of a step of size `h` from `t0` toward `t_max`: the step is
/// stretched to land on `t_max` when it would stop just short of it
/// (`LAST_STEP_STRETCH`), so `h` may change; true when it is that last step.
/// An error when the step is too small to advance the time.
pub(super) fn step_end(t0: f64, t_max: f64, h: &mut f64) -> SdpsResult<(bool, f64)> {
    let remaining = t_max - t0;
    let last = *h * LAST_STEP_STRETCH >= remaining;
    if last {
        *h = remaining;
    }
    let t_new = if last { t_max } else { t0 + *h };
    if t_new <= t0 {
        return Err(SdpsError::Simulation(format!(
            "step size {h:e} s at t = {t0} s is too small to advance the time"
        )));
    }
    Ok((last, t_new))
}

/// What one call of [`Integrator::step`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfo {
    /// Start of the accepted step.
    pub t_prev: f64,
    /// End of the accepted step (equal to `t_max` bit for bit when the step
    /// was cut to land on it).
    pub t_new: f64,
    /// Length of the accepted step.
    pub h: f64,
    /// Attempts rejected by the error control before this step was accepted.
    pub rejected_count: u32,
    /// Right-hand-side evaluations spent, rejected attempts included.
    pub evaluations: u32,
}

/// An explicit Runge-Kutta integrator with its work buffers.
///
/// # Derivative reuse ("first same as last")
///
/// Every method ends an accepted step with `f(t_new, y_new)`: DOPRI5 gets it
/// for free as its 7th stage; for Euler and RK4 it is one evaluation at the
/// end of the step. It is needed for the Hermite dense output and event
/// location, and it is *also* the first stage of the next step, which reuses
/// it when called with exactly the `(t, y)` the last step returned. Net cost
/// is therefore one evaluation per run, not per step (RK4: 4 evaluations per
/// step, DOPRI5: 6).
///
/// The reuse compares `t` and `y` bit for bit, so editing the state between
/// steps (staging, an event that resets a velocity) is detected
/// automatically. What cannot be detected is a change *inside* the system
/// (a phase flag, a new mass model) with `(t, y)` untouched: call
/// [`Integrator::reset`] (or [`Integrator::forget_derivative`]) after such a
/// change, otherwise the first stage of the next step is stale.
///
/// On `Err` from [`Integrator::step`], `t` and `y` are left as they were and
/// the dense output still describes the last accepted step.
#[derive(Debug, Clone)]
pub struct Integrator {
    tableau: &'static ButcherTableau,
    kind: Option<IntegratorKind>,
    settings: IntegratorSettings,
    dim: usize,
    adaptive: bool,
    /// Exponent of the error in the step-size controller, 1/(q+1) with q the
    /// lower of the two orders of the pair.
    err_exponent: f64,
    /// b_i - b_err_i.
    e: Vec<f64>,
    /// Stage derivatives, stage j in k[j*dim .. (j+1)*dim].
    k: Vec<f64>,
    y_stage: Vec<f64>,
    y_new: Vec<f64>,
    /// State at the end of the last accepted step (returned to the caller).
    y_last: Vec<f64>,
    /// f(t_last, y_last).
    f_last: Vec<f64>,
    f_last_valid: bool,
    /// Dense-output coefficients of the last step, 5 blocks of `dim`:
    /// y0, y1 - y0, h f0 - (y1 - y0), (y1 - y0) - h f1 - bspl, h sum d_i k_i.
    dense: Vec<f64>,
    has_step: bool,
    t_prev: f64,
    t_last: f64,
    h_last: f64,
    /// Proposed size of the next adaptive step.
    h_next: f64,
    n_eval: u64,
    n_accept: u64,
    n_reject: u64,
    /// The Rosenbrock-W method's data and work (None for explicit methods).
    rosenbrock: Option<Box<RosenbrockWork>>,
}

impl Integrator {
    /// Takes the step just computed into `y_new`: the state, the time and the
    /// bookkeeping of the last accepted step (for the dense output and restarts).
    #[allow(clippy::too_many_arguments)]
    fn accept_step(
        &mut self,
        y: &mut [f64],
        t: &mut f64,
        t0: f64,
        t_new: f64,
        h: f64,
        rejected: u32,
        evals: u32,
    ) -> StepInfo {
        y.copy_from_slice(&self.y_new);
        self.y_last.copy_from_slice(&self.y_new);
        *t = t_new;
        self.f_last_valid = true;
        self.has_step = true;
        self.t_prev = t0;
        self.t_last = t_new;
        self.h_last = h;
        self.n_accept += 1;
        StepInfo {
            t_prev: t0,
            t_new,
            h,
            rejected_count: rejected,
            evaluations: evals,
        }
    }

    /// An integrator for a system of `dimension` states with one of the
    /// built-in methods. Validates `settings` (errors name `simulation.<field>`).
    pub fn new(kind: IntegratorKind, dimension: usize, settings: IntegratorSettings) -> SdpsResult<Self> {
        let mut integ = Self::with_tableau(kind.tableau(), dimension, settings)?;
        integ.kind = Some(kind);
        if let Some(method) = kind.rosenbrock() {
            integ.rosenbrock = Some(Box::new(RosenbrockWork::new(method.transformed(), dimension)));
        }
        Ok(integ)
    }

    /// An integrator for any explicit tableau (validated first). Adaptive iff
    /// the tableau has embedded weights.
    pub fn with_tableau(
        tableau: &'static ButcherTableau,
        dimension: usize,
        settings: IntegratorSettings,
    ) -> SdpsResult<Self> {
        settings.validate()?;
        tableau.validate()?;
        if dimension == 0 {
            return Err(SdpsError::invalid(
                "integrator.dimension",
                dimension,
                "at least 1 state",
            ));
        }
        let s = tableau.stages();
        let e = match tableau.b_err {
            Some(be) => tableau.b.iter().zip(be).map(|(b, be)| b - be).collect(),
            None => vec![0.0; s],
        };
        let q = if tableau.is_adaptive() {
            tableau.order.min(tableau.embedded_order)
        } else {
            tableau.order
        };
        let h0 = if tableau.is_adaptive() {
            settings.step_s.clamp(settings.min_step_s, settings.max_step_s)
        } else {
            settings.step_s
        };
        Ok(Integrator {
            tableau,
            kind: None,
            settings,
            dim: dimension,
            adaptive: tableau.is_adaptive(),
            err_exponent: 1.0 / (f64::from(q) + 1.0),
            e,
            k: vec![0.0; s * dimension],
            y_stage: vec![0.0; dimension],
            y_new: vec![0.0; dimension],
            y_last: vec![0.0; dimension],
            f_last: vec![0.0; dimension],
            f_last_valid: false,
            dense: vec![0.0; 5 * dimension],
            has_step: false,
            t_prev: f64::NAN,
            t_last: f64::NAN,
            h_last: f64::NAN,
            h_next: h0,
            n_eval: 0,
            n_accept: 0,
            n_reject: 0,
            rosenbrock: None,
        })
    }

    /// Advances `(t, y)` by one accepted step, never beyond `t_max` (which may
    /// be `f64::INFINITY`).
    ///
    /// Fixed-step methods take `settings.step_s`, cut (or stretched by at
    /// most 1 %) to land exactly on `t_max`. The adaptive method retries
    /// rejected attempts internally with the elementary controller of HNW I
    /// §II.4: `h_new = h * clamp(0.9 * err^(-1/(q+1)), 0.2, 10)`, no growth
    /// right after a rejection, where `err` is the RMS of
    /// `err_i / (atol + rtol * max(|y_i|, |y_new_i|))` and q = 4 for DOPRI5.
    ///
    /// Errors (with `t`, `y` unchanged): `y.len()` differs from the
    /// dimension; `t` not finite or `t_max` not after `t`; the step would
    /// have to fall below `min_step_s`; a derivative or the new state is not
    /// finite (the message names the component index); or the system's own
    /// error.
    pub fn step<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: &mut f64,
        y: &mut [f64],
        t_max: f64,
    ) -> SdpsResult<StepInfo> {
        let n = self.dim;
        if y.len() != n {
            return Err(SdpsError::invalid(
                "integrator state length",
                y.len(),
                format!("{n} (the dimension the integrator was built for)"),
            ));
        }
        let t0 = *t;
        if !t0.is_finite() {
            return Err(SdpsError::Simulation(format!(
                "integration time t = {t0} is not finite"
            )));
        }
        // `!(a > b)` rather than `a <= b` so that a NaN t_max is refused too.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if !(t_max > t0) {
            return Err(SdpsError::Simulation(format!(
                "cannot step from t = {t0} s to t_max = {t_max} s: t_max must be later"
            )));
        }
        check_state(y, t0, "at the start of the step")?;

        let tab = self.tableau;
        let s = tab.stages();
        let mut evals = 0u32;

        // First stage: reuse f(t_last, y_last) when the caller hands back
        // exactly what the last step returned.
        let reuse = self.f_last_valid && t0 == self.t_last && y[..] == self.y_last[..];
        if reuse {
            self.k[..n].copy_from_slice(&self.f_last);
        } else {
            evals += 1;
            self.n_eval += 1;
            evaluate(sys, t0, y, &mut self.k[..n])?;
        }

        if self.rosenbrock.is_some() {
            return self.step_rosenbrock(sys, t, y, t_max, evals);
        }

        let mut h = if self.adaptive {
            self.h_next
        } else {
            self.settings.step_s
        };
        let planned = h;
        let mut rejected = 0u32;

        loop {
            let (last, t_new) = step_end(t0, t_max, &mut h)?;

            // Stages 2..s. With FSAL the last stage is evaluated at y_new,
            // which is then built directly in `y_new`.
            for st in 1..s {
                let fsal_stage = tab.fsal && st == s - 1;
                let (done, rest) = self.k.split_at_mut(st * n);
                let target: &mut [f64] = if fsal_stage { &mut self.y_new } else { &mut self.y_stage };
                combine(target, y, h, tab.a[st], done, n);
                let ts = if tab.c[st] == 1.0 { t_new } else { t0 + tab.c[st] * h };
                if fsal_stage {
                    check_state(target, t_new, "after the step")?;
                }
                evals += 1;
                self.n_eval += 1;
                evaluate(sys, ts, target, &mut rest[..n])?;
            }
            if !tab.fsal {
                combine(&mut self.y_new, y, h, tab.b, &self.k, n);
                check_state(&self.y_new, t_new, "after the step")?;
            }

            if self.adaptive {
                let err = self.error_norm(y, h);
                // `!(err <= 1)` also rejects a NaN error.
                #[allow(clippy::neg_cmp_op_on_partial_ord)]
                if !(err <= 1.0) {
                    rejected += 1;
                    self.n_reject += 1;
                    let fac = if err.is_finite() {
                        (SAFETY * err.powf(-self.err_exponent)).max(FAC_MIN)
                    } else {
                        FAC_MIN
                    };
                    h *= fac;
                    if h < self.settings.min_step_s {
                        return Err(SdpsError::Simulation(format!(
                            "at t = {t0} s the step size h = {h:e} s fell below simulation.min_step_s = {:e} s \
                             without meeting the tolerance (error norm {err:.3e} after {rejected} rejections): \
                             a discontinuity or a stiff/ill-posed model",
                            self.settings.min_step_s
                        )));
                    }
                    continue;
                }
                let mut fac = if err == 0.0 {
                    FAC_MAX
                } else {
                    (SAFETY * err.powf(-self.err_exponent)).clamp(FAC_MIN, FAC_MAX)
                };
                if rejected > 0 {
                    fac = fac.min(1.0);
                }
                let mut h_next = h * fac;
                if last && rejected == 0 {
                    // A step cut short to land on t_max says nothing against
                    // the step planned before the cut.
                    h_next = h_next.max(planned);
                }
                self.h_next = h_next.clamp(self.settings.min_step_s, self.settings.max_step_s);
            }

            // Accepted. f(t_new, y_new): free with FSAL, one evaluation otherwise.
            self.f_last_valid = false;
            if tab.fsal {
                self.f_last.copy_from_slice(&self.k[(s - 1) * n..s * n]);
            } else {
                evals += 1;
                self.n_eval += 1;
                evaluate(sys, t_new, &self.y_new, &mut self.f_last)?;
            }
            self.store_dense(y, h);

            return Ok(self.accept_step(y, t, t0, t_new, h, rejected, evals));
        }
    }

    /// RMS over components of err_i / (atol + rtol * max(|y_i|, |y_new_i|)),
    /// err = h * sum_j (b_j - b_err_j) k_j (HNW I §II.4, eq. 4.11).
    fn error_norm(&self, y: &[f64], h: f64) -> f64 {
        let n = self.dim;
        let (atol, rtol) = (self.settings.atol, self.settings.rtol);
        let mut sum = 0.0;
        for (i, (&y0, &y1)) in y.iter().zip(&self.y_new).enumerate() {
            let mut e = 0.0;
            for (j, &ej) in self.e.iter().enumerate() {
                if ej != 0.0 {
                    e += ej * self.k[j * n + i];
                }
            }
            let sc = atol + rtol * y0.abs().max(y1.abs());
            let r = h * e / sc;
            sum += r * r;
        }
        (sum / n as f64).sqrt()
    }

    /// Stores the interpolation coefficients of the accepted step from `y`
    /// (start), `y_new`, `k` and `f_last`, in the form of Hairer's `dopri5`
    /// (`contd5`):
    /// `y(theta) = y0 + theta*(D + (1-theta)*(B + theta*(C + (1-theta)*E)))`
    /// with D = y1 - y0, B = h f0 - D, C = D - h f1 - B. With E = 0 this is
    /// exactly the cubic Hermite interpolant of (y0, f0), (y1, f1); DOPRI5
    /// adds E = h * sum d_i k_i, raising it to order 4.
    fn store_dense(&mut self, y: &[f64], h: f64) {
        let n = self.dim;
        let (y0b, rest) = self.dense.split_at_mut(n);
        let (db, rest) = rest.split_at_mut(n);
        let (bb, rest) = rest.split_at_mut(n);
        let (cb, eb) = rest.split_at_mut(n);
        for i in 0..n {
            let d = self.y_new[i] - y[i];
            let b = h * self.k[i] - d;
            y0b[i] = y[i];
            db[i] = d;
            bb[i] = b;
            cb[i] = d - h * self.f_last[i] - b;
        }
        if let Some(dw) = self.tableau.dense {
            combine(eb, &self.f_last[..0], h, dw, &self.k, n);
        }
    }

    /// The interpolated state at `t` on the last accepted step,
    /// `[t_prev, t_new]`, written to `out` (`t` is clamped to that interval;
    /// the ends give the stored states exactly). Order 4 for DOPRI5
    /// (Shampine's continuous extension), cubic Hermite for Euler and RK4
    /// (its error, O(h^4) per step, is within RK4's own global O(h^4)).
    ///
    /// # Panics
    /// If no step has been taken yet or `out.len()` is not the dimension
    /// (programming errors, like an out-of-range slice index).
    pub fn dense(&self, t: f64, out: &mut [f64]) {
        assert!(self.has_step, "Integrator::dense called before the first step");
        assert_eq!(out.len(), self.dim, "Integrator::dense: output length");
        let n = self.dim;
        if t >= self.t_last {
            out.copy_from_slice(&self.y_last);
            return;
        }
        // `!(t > t_prev)` also sends a NaN t to the start.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if !(t > self.t_prev) {
            out.copy_from_slice(&self.dense[..n]);
            return;
        }
        let th = (t - self.t_prev) / self.h_last;
        let th1 = 1.0 - th;
        let c = &self.dense;
        for (i, o) in out.iter_mut().enumerate() {
            *o = c[i] + th * (c[n + i] + th1 * (c[2 * n + i] + th * (c[3 * n + i] + th1 * c[4 * n + i])));
        }
    }

    /// Looks for a zero crossing of the event function `g(t, y)` on the last
    /// accepted step and locates it to within `tol_s` seconds (a non-finite
    /// or non-positive `tol_s` means [`DEFAULT_EVENT_TOL_S`]).
    ///
    /// A crossing is `g(t_prev) < 0 <= g(t_new)` (rising) or
    /// `g(t_prev) > 0 >= g(t_new)` (falling); a step that *starts* at g = 0
    /// has no crossing, so an event is not found again on the step after the
    /// one where it was found. The root of `g(t, dense(t))` is bracketed
    /// with the Illinois method, with bisection when it stalls
    /// ([`find_crossing`]). The returned time is the end of the final
    /// bracket on the far side of the crossing (within `tol_s` after the
    /// root, or on it), so `g` there already has its new sign; the state at
    /// that time is written to `state_out`.
    ///
    /// Only the signs at the two ends are compared: a function that crosses
    /// twice within one step is not seen (bound the step with `max_step_s`).
    /// With several events, call this for each and keep the earliest.
    /// Returns `None` before the first step.
    ///
    /// # Panics
    /// If `state_out.len()` is not the dimension.
    pub fn locate_event<G>(&self, mut g: G, direction: Direction, tol_s: f64, state_out: &mut [f64]) -> Option<EventHit>
    where
        G: FnMut(f64, &[f64]) -> f64,
    {
        if !self.has_step {
            return None;
        }
        let (t0, t1) = (self.t_prev, self.t_last);
        let g0 = g(t0, &self.dense[..self.dim]);
        let g1 = g(t1, &self.y_last);
        let rising = g0 < 0.0 && g1 >= 0.0;
        let falling = g0 > 0.0 && g1 <= 0.0;
        let wanted = match direction {
            Direction::Rising => rising,
            Direction::Falling => falling,
            Direction::Either => rising || falling,
        };
        if !wanted {
            return None;
        }
        let tol = if tol_s.is_finite() && tol_s > 0.0 {
            tol_s
        } else {
            DEFAULT_EVENT_TOL_S
        };
        let t_event = find_crossing(
            |tm| {
                self.dense(tm, state_out);
                g(tm, state_out)
            },
            t0,
            g0,
            t1,
            g1,
            tol,
        );
        self.dense(t_event, state_out);
        Some(EventHit { t: t_event, rising })
    }

    /// Forgets the cached end-of-step derivative and restarts the adaptive
    /// step size at `settings.step_s`. Call after changing the system
    /// discontinuously (staging, parachute, ...) when `(t, y)` are unchanged.
    /// The dense output of the last step stays available.
    pub fn reset(&mut self) {
        self.f_last_valid = false;
        if let Some(w) = self.rosenbrock.as_deref_mut() {
            w.forget_jacobian();
        }
        self.h_next = if self.adaptive {
            self.settings
                .step_s
                .clamp(self.settings.min_step_s, self.settings.max_step_s)
        } else {
            self.settings.step_s
        };
    }

    /// Forgets only the cached end-of-step derivative (see the type docs).
    pub fn forget_derivative(&mut self) {
        self.f_last_valid = false;
        if let Some(w) = self.rosenbrock.as_deref_mut() {
            w.forget_jacobian();
        }
    }

    /// The built-in method, if the integrator was made with [`Integrator::new`].
    pub fn kind(&self) -> Option<IntegratorKind> {
        self.kind
    }

    /// The coefficients in use.
    pub fn tableau(&self) -> &'static ButcherTableau {
        self.tableau
    }

    /// The validated settings.
    pub fn settings(&self) -> &IntegratorSettings {
        &self.settings
    }

    /// Number of states.
    pub fn dimension(&self) -> usize {
        self.dim
    }

    /// Whether the step size is error-controlled.
    pub fn is_adaptive(&self) -> bool {
        self.adaptive
    }

    /// `(t_prev, t_new)` of the last accepted step, if any.
    pub fn last_step(&self) -> Option<(f64, f64)> {
        self.has_step.then_some((self.t_prev, self.t_last))
    }

    /// The step the next call will try (adaptive), or `step_s` (fixed).
    pub fn next_step_size(&self) -> f64 {
        if self.adaptive {
            self.h_next
        } else {
            self.settings.step_s
        }
    }

    /// Total right-hand-side evaluations.
    pub fn evaluations(&self) -> u64 {
        self.n_eval
    }

    /// Total accepted steps.
    pub fn accepted_steps(&self) -> u64 {
        self.n_accept
    }

    /// Total rejected attempts.
    pub fn rejected_steps(&self) -> u64 {
        self.n_reject
    }

    /// Restricts the finite-difference Jacobian W of a Rosenbrock-W method to
    /// the columns `columns` (the derivatives with respect to those states);
    /// the other columns are taken as zero. A W-method keeps its order for
    /// any W, so this changes only which modes are treated implicitly, and it
    /// saves an evaluation per column left out; an empty range makes the step
    /// the explicit order-3 Runge-Kutta method (alpha, b) with its embedded
    /// order-2 estimate. The flight loop uses that on the rail, whose rest
    /// condition switches the acceleration: a difference quotient across it
    /// would put a spurious, huge entry into W.
    /// No effect on explicit methods; the range is clipped to the dimension;
    /// setting the range in use again keeps the Jacobian.
    pub fn set_jacobian_columns(&mut self, columns: std::ops::Range<usize>) {
        let n = self.dim;
        if let Some(w) = self.rosenbrock.as_deref_mut() {
            let columns = columns.start.min(n)..columns.end.min(n).max(columns.start.min(n));
            if w.columns != columns {
                w.columns = columns;
                w.jacobian.fill(0.0);
                w.forget_jacobian();
            }
        }
    }

    /// Finite-difference Jacobians computed (Rosenbrock-W methods; 0 otherwise).
    /// Their evaluations are included in [`Integrator::evaluations`].
    pub fn jacobians(&self) -> u64 {
        self.rosenbrock.as_ref().map_or(0, |w| w.jacobians)
    }

    /// LU decompositions of I/(h gamma) - W (Rosenbrock-W methods; 0 otherwise).
    pub fn decompositions(&self) -> u64 {
        self.rosenbrock.as_ref().map_or(0, |w| w.decompositions)
    }
}

/// `out = base + h * sum_j w_j k_j` over the first `w.len()` stages in `k`
/// (zero weights skipped). An empty `base` means zero.
#[inline]
fn combine(out: &mut [f64], base: &[f64], h: f64, w: &[f64], k: &[f64], n: usize) {
    if base.is_empty() {
        out.fill(0.0);
    } else {
        out.copy_from_slice(base);
    }
    for (j, &wj) in w.iter().enumerate() {
        if wj != 0.0 {
            let hw = h * wj;
            let kj = &k[j * n..(j + 1) * n];
            for (o, &kv) in out.iter_mut().zip(kj) {
                *o += hw * kv;
            }
        }
    }
}

/// Calls the system and refuses a non-finite derivative, naming the index.
#[inline]
fn evaluate<S: OdeSystem + ?Sized>(sys: &mut S, t: f64, y: &[f64], out: &mut [f64]) -> SdpsResult<()> {
    sys.derivative(t, y, out)?;
    if let Some(i) = out.iter().position(|v| !v.is_finite()) {
        return Err(SdpsError::Simulation(format!(
            "the derivative of state index {i} is {} at t = {t} s",
            out[i]
        )));
    }
    Ok(())
}

/// Refuses a non-finite state, naming the index.
#[inline]
fn check_state(y: &[f64], t: f64, when: &str) -> SdpsResult<()> {
    if let Some(i) = y.iter().position(|v| !v.is_finite()) {
        return Err(SdpsError::Simulation(format!(
            "state index {i} is {} {when} (t = {t} s)",
            y[i]
        )));
    }
    Ok(())
}
