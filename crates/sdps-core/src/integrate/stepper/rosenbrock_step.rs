//! The Rosenbrock-W step of [`Integrator`] (ROS34PW2): a finite-difference
//! Jacobian kept over several steps, one LU decomposition per step size, one
//! linear solve per stage.

use super::{check_state, evaluate, step_end, Integrator, StepInfo, FAC_MAX, FAC_MIN, SAFETY};
use crate::error::{SdpsError, SdpsResult};
use crate::integrate::rosenbrock::Transformed;
use crate::integrate::OdeSystem;

/// Accepted steps over which one Jacobian is kept (it is also renewed after a
/// rejected step). A W-method's accuracy does not depend on W, only its
/// stability does, and the weathercock frequency changes over seconds, not
/// steps. On the validation vehicle at rtol 1e-6 a Jacobian every step costs
/// 4,277 evaluations (242 steps), every 5 steps 3,159 (313 steps), every 10
/// without the renewal after a rejection 2,601 (401 steps, but 1.8e-4 off in
/// the impact point where the others are within 3.4e-5); see
/// docs/models/integrators.md.
const JACOBIAN_MAX_AGE: u32 = 5;

/// Exponent weights of the PI controller (Gustafsson, Lundh & Söderlind 1988):
/// kI + kP = 0.7 and kP = 0.4, in units of 1/k.
const PI_K_I_PLUS_P: f64 = 0.7;
const PI_K_P: f64 = 0.4;

/// Work buffers of the Rosenbrock-W step.
#[derive(Debug, Clone)]
pub(super) struct RosenbrockWork {
    pub method: Transformed,
    /// Finite-difference Jacobian df/dy, column-major n x n (a column is
    /// one difference quotient).
    pub jacobian: Vec<f64>,
    /// LU factors of I / (h gamma) - W, column-major, with the row pivots.
    lu: Vec<f64>,
    pivots: Vec<usize>,
    /// Step size and Jacobian the LU factors belong to.
    lu_h: f64,
    lu_valid: bool,
    jacobian_valid: bool,
    /// Accepted steps since the Jacobian was computed.
    jacobian_age: u32,
    /// Error norm of the last accepted step (the PI step-size controller).
    err_prev: f64,
    /// f(t0, y0) of the step being attempted.
    f0: Vec<f64>,
    /// Scratch for the Jacobian's columns.
    f_col: Vec<f64>,
    y_pert: Vec<f64>,
    /// The columns of W that are computed; the others are zero (see
    /// [`Integrator::set_jacobian_columns`]).
    pub columns: std::ops::Range<usize>,
    /// Jacobians and LU decompositions computed (for the statistics).
    pub jacobians: u64,
    pub decompositions: u64,
}

impl RosenbrockWork {
    pub fn new(method: Transformed, n: usize) -> Self {
        RosenbrockWork {
            method,
            jacobian: vec![0.0; n * n],
            lu: vec![0.0; n * n],
            pivots: vec![0; n],
            lu_h: f64::NAN,
            lu_valid: false,
            jacobian_valid: false,
            jacobian_age: 0,
            err_prev: 1.0,
            f0: vec![0.0; n],
            f_col: vec![0.0; n],
            y_pert: vec![0.0; n],
            columns: 0..n,
            jacobians: 0,
            decompositions: 0,
        }
    }

    /// Forgets the Jacobian (the system changed discontinuously).
    pub fn forget_jacobian(&mut self) {
        self.jacobian_valid = false;
        self.lu_valid = false;
        // A restart: the step-size controller starts without a history too.
        self.err_prev = 1.0;
    }

    /// Forward-difference Jacobian at (t, y) with f(t, y) = `f0`; increments
    /// sqrt(eps * max(1e-5, |y_j|)) as in Hairer's RADAU5 (HNW II §IV.8).
    fn compute_jacobian<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t: f64, y: &[f64]) -> SdpsResult<u32> {
        let n = y.len();
        self.y_pert.copy_from_slice(y);
        for (col, &y_col) in y.iter().enumerate().take(self.columns.end).skip(self.columns.start) {
            let delta = (f64::EPSILON * y_col.abs().max(1e-5)).sqrt();
            self.y_pert[col] = y_col + delta;
            // The increment as represented, so that the quotient is exact in it.
            let step = self.y_pert[col] - y_col;
            evaluate(sys, t, &self.y_pert, &mut self.f_col)?;
            self.y_pert[col] = y_col;
            let column = &mut self.jacobian[col * n..(col + 1) * n];
            for ((j, f), f0) in column.iter_mut().zip(&self.f_col).zip(&self.f0) {
                *j = (f - f0) / step;
            }
        }
        self.jacobian_valid = true;
        self.jacobian_age = 0;
        self.lu_valid = false;
        self.jacobians += 1;
        Ok(self.columns.len() as u32)
    }

    /// LU decomposition with partial pivoting of I / (h gamma) - W. False if
    /// the matrix is singular (h gamma equal to the inverse of an eigenvalue).
    ///
    /// The columns of W before `columns.start` are zero (the states left out of
    /// W), so with l = `columns.start` the matrix is block upper triangular,
    /// [[d I_l, -W_12], [0, d I - W_22]] with d = 1 / (h gamma): only the
    /// trailing (n - l) x (n - l) block is factorised, and [`Self::solve`] finds
    /// the leading unknowns by back substitution through -W_12 (in free flight
    /// l = 3, the position: a 10 x 10 factorisation in place of 13 x 13).
    fn decompose(&mut self, h: f64) -> bool {
        let n = self.f0.len();
        let lead = self.lead();
        let m = n - lead;
        let diag = 1.0 / (h * self.method.gamma);
        // (`max(1)`: no chunk at all when W is zero, m = 0.)
        for (c, column) in self.lu[..m * m].chunks_exact_mut(m.max(1)).enumerate() {
            let from = &self.jacobian[(lead + c) * n + lead..(lead + c + 1) * n];
            for (l, j) in column.iter_mut().zip(from) {
                *l = -j;
            }
            column[c] += diag;
        }
        self.decompositions += 1;
        self.lu_h = h;
        self.lu_valid = lu_in_place(&mut self.lu[..m * m], &mut self.pivots[..m], m);
        self.lu_valid
    }

    /// The states before the first column of W (see [`Self::decompose`]).
    fn lead(&self) -> usize {
        let n = self.f0.len();
        if self.columns.is_empty() {
            n
        } else {
            self.columns.start.min(n)
        }
    }

    /// Solves (I / (h gamma) - W) x = b in place with the factors of
    /// [`Self::decompose`].
    fn solve(&self, x: &mut [f64]) {
        let n = x.len();
        let lead = self.lead();
        let m = n - lead;
        let (head, tail) = x.split_at_mut(lead);
        lu_solve(&self.lu[..m * m], &self.pivots[..m], tail);
        // d x_1 - W_12 x_2 = b_1, with W's leading columns zero.
        let d = 1.0 / (self.lu_h * self.method.gamma);
        for (i, xi) in head.iter_mut().enumerate() {
            let coupling: f64 = (lead..n).map(|c| self.jacobian[c * n + i] * tail[c - lead]).sum();
            *xi = (*xi + coupling) / d;
        }
    }
}

/// In-place LU with partial pivoting (Golub & Van Loan, Alg. 3.4.1, the
/// column-oriented "kji" form) of a column-major n x n matrix: element (i, j)
/// at `a[j * n + i]`. Column-major keeps every inner loop an independent
/// update of a contiguous column (the pivot search, the multipliers, the
/// rank-one update), which the compiler vectorises; the row-oriented dot
/// products it replaces were chains of dependent additions.
fn lu_in_place(a: &mut [f64], piv: &mut [usize], n: usize) -> bool {
    for k in 0..n {
        let (mut p, mut best) = (k, a[k * n + k].abs());
        for (i, v) in a[k * n + k + 1..(k + 1) * n].iter().enumerate() {
            if v.abs() > best {
                (p, best) = (k + 1 + i, v.abs());
            }
        }
        piv[k] = p;
        // `!(best > 0)` also catches a NaN pivot.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if !(best > 0.0) {
            return false;
        }
        if p != k {
            for j in 0..n {
                a.swap(j * n + k, j * n + p);
            }
        }
        let inv = 1.0 / a[k * n + k];
        for l in &mut a[k * n + k + 1..(k + 1) * n] {
            *l *= inv;
        }
        let (left, right) = a.split_at_mut((k + 1) * n);
        let multipliers = &left[k * n + k + 1..];
        for column in right.chunks_exact_mut(n) {
            let u = column[k];
            if u != 0.0 {
                for (c, l) in column[k + 1..].iter_mut().zip(multipliers) {
                    *c -= l * u;
                }
            }
        }
    }
    true
}

/// Solves (LU) x = b in place, with the column-major factors of [`lu_in_place`].
fn lu_solve(a: &[f64], piv: &[usize], x: &mut [f64]) {
    let n = piv.len();
    for (k, &p) in piv.iter().enumerate() {
        x.swap(k, p);
    }
    // L y = b (unit diagonal), column by column.
    for k in 0..n {
        let xk = x[k];
        if xk != 0.0 {
            for (v, l) in x[k + 1..].iter_mut().zip(&a[k * n + k + 1..(k + 1) * n]) {
                *v -= l * xk;
            }
        }
    }
    // U x = y, column by column from the last.
    for k in (0..n).rev() {
        x[k] /= a[k * n + k];
        let xk = x[k];
        if xk != 0.0 {
            for (v, u) in x[..k].iter_mut().zip(&a[k * n..k * n + k]) {
                *v -= u * xk;
            }
        }
    }
}

impl Integrator {
    /// One accepted Rosenbrock-W step from (t0, y) with f(t0, y) in `k[..n]`
    /// (see [`Integrator::step`] for the contract; `evals` counts what the
    /// caller already spent).
    pub(super) fn step_rosenbrock<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: &mut f64,
        y: &mut [f64],
        t_max: f64,
        mut evals: u32,
    ) -> SdpsResult<StepInfo> {
        let n = self.dim;
        let t0 = *t;
        let w = self.rosenbrock.as_deref_mut().expect("a Rosenbrock-W integrator");
        let s = w.method.stages;
        w.f0.copy_from_slice(&self.k[..n]);
        if w.columns.is_empty() {
            // W = 0: nothing to compute, and nothing to renew on a rejection.
            w.jacobian_valid = true;
            w.jacobian_age = 0;
        } else if !w.jacobian_valid || w.jacobian_age >= JACOBIAN_MAX_AGE {
            let spent = w.compute_jacobian(sys, t0, y)?;
            evals += spent;
            self.n_eval += u64::from(spent);
        }
        let mut h = self.h_next;
        let planned = h;
        let mut rejected = 0u32;
        let err_exponent = 1.0 / (f64::from(w.method.order.min(w.method.embedded_order)) + 1.0);
        loop {
            let (last, t_new) = step_end(t0, t_max, &mut h)?;
            if (!w.lu_valid || w.lu_h != h) && !w.decompose(h) {
                // Singular: h gamma hits an eigenvalue's inverse; a shorter step moves off it.
                h *= 0.5;
                rejected += 1;
                self.n_reject += 1;
                if h < self.settings.min_step_s {
                    return Err(SdpsError::Simulation(format!(
                        "at t = {t0} s the Rosenbrock matrix I/(h gamma) - J stayed singular down to h = {h:e} s"
                    )));
                }
                continue;
            }

            // Stages u_0 .. u_{s-1}, stored in k.
            for i in 0..s {
                let (done, rest) = self.k.split_at_mut(i * n);
                let ui = &mut rest[..n];
                if i == 0 {
                    ui.copy_from_slice(&w.f0);
                } else {
                    self.y_stage.copy_from_slice(y);
                    for j in 0..i {
                        let a = w.method.a[i * s + j];
                        if a != 0.0 {
                            for (ys, u) in self.y_stage.iter_mut().zip(&done[j * n..(j + 1) * n]) {
                                *ys += a * u;
                            }
                        }
                    }
                    let ts = if w.method.nodes[i] == 1.0 {
                        t_new
                    } else {
                        t0 + w.method.nodes[i] * h
                    };
                    check_state(&self.y_stage, ts, "at a Rosenbrock stage")?;
                    evals += 1;
                    self.n_eval += 1;
                    evaluate(sys, ts, &self.y_stage, ui)?;
                }
                for j in 0..i {
                    let c = w.method.c[i * s + j] / h;
                    if c != 0.0 {
                        for (v, u) in ui.iter_mut().zip(&done[j * n..(j + 1) * n]) {
                            *v += c * u;
                        }
                    }
                }
                w.solve(ui);
            }

            // y_new and the error estimate.
            let (atol, rtol) = (self.settings.atol, self.settings.rtol);
            let mut sum = 0.0;
            for (i, &y0) in y.iter().enumerate() {
                let (mut yn, mut e) = (y0, 0.0);
                for j in 0..s {
                    let u = self.k[j * n + i];
                    yn += w.method.m[j] * u;
                    e += w.method.e[j] * u;
                }
                self.y_new[i] = yn;
                let r = e / (atol + rtol * y0.abs().max(yn.abs()));
                sum += r * r;
            }
            let err = (sum / n as f64).sqrt();
            check_state(&self.y_new, t_new, "after the step")?;

            // `!(err <= 1)` also rejects a NaN error.
            #[allow(clippy::neg_cmp_op_on_partial_ord)]
            if !(err <= 1.0) {
                rejected += 1;
                self.n_reject += 1;
                let fac = if err.is_finite() {
                    (SAFETY * err.powf(-err_exponent)).max(FAC_MIN)
                } else {
                    FAC_MIN
                };
                h *= fac;
                if h < self.settings.min_step_s {
                    return Err(SdpsError::Simulation(format!(
                        "at t = {t0} s the step size h = {h:e} s fell below simulation.min_step_s = {:e} s \
                         without meeting the tolerance (error norm {err:.3e} after {rejected} rejections): \
                         a discontinuity or an ill-posed model",
                        self.settings.min_step_s
                    )));
                }
                // A stale Jacobian may be what failed when a shorter step failed
                // too (the first rejection is most often the controller's
                // overshoot): take a fresh one then, once.
                if rejected >= 2 && w.jacobian_age > 0 && !w.columns.is_empty() {
                    let spent = w.compute_jacobian(sys, t0, y)?;
                    evals += spent;
                    self.n_eval += u64::from(spent);
                }
                continue;
            }
            // The PI step-size controller of Gustafsson, Lundh & Söderlind (1988),
            // "A PI stepsize control for the numerical solution of ordinary
            // differential equations", BIT 28: h_new = h * safety * err^-(kI + kP)
            // * err_prev^kP with kI = 0.3/k, kP = 0.4/k, k = 3 (the embedded
            // order plus one). The weathercock mode makes the error a
            // non-monotonic function of h; the plain controller (err^-1/k alone)
            // overshot and had 133 of 441 steps rejected on the validation
            // vehicle, the PI one 18 (2,808 -> 2,374 evaluations, same accuracy).
            let mut fac = if err == 0.0 {
                FAC_MAX
            } else {
                (SAFETY * err.powf(-PI_K_I_PLUS_P * err_exponent) * w.err_prev.powf(PI_K_P * err_exponent))
                    .clamp(FAC_MIN, FAC_MAX)
            };
            // Floored so that one very accurate step does not shrink the next.
            w.err_prev = err.max(1e-4);
            if rejected > 0 {
                fac = fac.min(1.0);
            }
            let mut h_next = h * fac;
            if last && rejected == 0 {
                h_next = h_next.max(planned);
            }
            self.h_next = h_next.clamp(self.settings.min_step_s, self.settings.max_step_s);
            w.jacobian_age += 1;

            // Accepted: f(t_new, y_new) for the next step's first stage, and the
            // last call the system sees (its cached evaluation is at the new state).
            self.f_last_valid = false;
            evals += 1;
            self.n_eval += 1;
            evaluate(sys, t_new, &self.y_new, &mut self.f_last)?;

            // Dense output y0 + theta D0 + theta^2 D1 + theta^3 D2, stored in
            // the Hermite-like blocks of `dense()`: D = D0 + D1 + D2 (= y1 - y0),
            // B = -(D1 + D2), C = -D2, E = 0.
            {
                let (y0b, rest) = self.dense.split_at_mut(n);
                let (db, rest) = rest.split_at_mut(n);
                let (bb, rest) = rest.split_at_mut(n);
                let (cb, eb) = rest.split_at_mut(n);
                for i in 0..n {
                    // D0 is implied: D - D1 - D2 (the weights of theta^1..3 sum to b).
                    let (mut d1, mut d2) = (0.0, 0.0);
                    for j in 0..s {
                        let u = self.k[j * n + i];
                        d1 += w.method.interp[j * 3 + 1] * u;
                        d2 += w.method.interp[j * 3 + 2] * u;
                    }
                    y0b[i] = y[i];
                    db[i] = self.y_new[i] - y[i];
                    bb[i] = -(d1 + d2);
                    cb[i] = -d2;
                    eb[i] = 0.0;
                }
            }

            return Ok(self.accept_step(y, t, t0, t_new, h, rejected, evals));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{lu_in_place, lu_solve, RosenbrockWork};
    use crate::integrate::rosenbrock::ROS34PW2;

    /// With W's leading columns left out, the block solve (a factorisation of
    /// the trailing block and back substitution for the leading unknowns)
    /// solves the whole system (I / (h gamma) - W) x = b: its residual, formed
    /// with the full matrix, is round-off (1e-13 of |M| |x|, as below), for
    /// the free-flight pattern (lead 3 of 13, with the position rows' unit
    /// entries on the velocity), W = 0 (the rail) and no lead (the descent).
    #[test]
    fn block_solve_with_leading_columns_left_out_solves_the_whole_system() {
        let n = 13;
        for lead in [3usize, 13, 0] {
            let mut w = RosenbrockWork::new(ROS34PW2.transformed(), n);
            w.columns = if lead == n { 0..0 } else { lead..n };
            for c in w.columns.clone() {
                for i in 0..n {
                    let v = if i < 3 && c == i + 3 {
                        1.0
                    } else {
                        ((i * 7 + c * 3) % 11) as f64 * 0.3 - 1.2 + if i == c { -4.0 } else { 0.0 }
                    };
                    w.jacobian[c * n + i] = v;
                }
            }
            let h = 0.37;
            assert!(w.decompose(h));
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 1.3).cos() * 10.0).collect();
            let mut x = b.clone();
            w.solve(&mut x);
            let d = 1.0 / (h * w.method.gamma);
            let m = |i: usize, c: usize| if i == c { d } else { 0.0 } - w.jacobian[c * n + i];
            let scale = (0..n)
                .flat_map(|i| (0..n).map(move |c| (i, c)))
                .fold(0.0f64, |a, (i, c)| a.max(m(i, c).abs()))
                * x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for i in 0..n {
                let mx: f64 = (0..n).map(|c| m(i, c) * x[c]).sum();
                assert!(
                    (mx - b[i]).abs() <= 1e-13 * scale * n as f64,
                    "lead {lead}, row {i}: {mx} vs {}",
                    b[i]
                );
            }
        }
    }

    /// The factors solve A x = b for a matrix that needs row exchanges (a zero
    /// leading entry, rows of very different scale): the residual |A x - b| is
    /// round-off, 1e-13 of |A| |x| for n = 13 (backward stability of partial
    /// pivoting, Golub & Van Loan Thm. 3.4.2: a few n eps), and a singular
    /// matrix is reported as such.
    #[test]
    fn column_major_lu_solves_with_pivoting() {
        let n = 13;
        // A deterministic, non-symmetric matrix: a Hilbert-like part plus a
        // skew pattern, with a(0,0) = 0 so the first column must pivot.
        let entry = |i: usize, j: usize| {
            let base = 1.0 / (1.0 + i as f64 + 2.0 * j as f64) + if (i + 3 * j) % 5 == 0 { 2.0 } else { 0.0 };
            if i == 0 && j == 0 {
                0.0
            } else {
                base * if i == 4 { 1e3 } else { 1.0 }
            }
        };
        let mut a = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..n {
                a[j * n + i] = entry(i, j);
            }
        }
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin() + 0.1).collect();
        let mut lu = a.clone();
        let mut piv = vec![0; n];
        assert!(lu_in_place(&mut lu, &mut piv, n));
        assert!(
            piv.iter().enumerate().any(|(k, &p)| p != k),
            "the test matrix needs pivoting"
        );
        let mut x = b.clone();
        lu_solve(&lu, &piv, &mut x);
        let norm_a = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let norm_x = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for i in 0..n {
            let ax: f64 = (0..n).map(|j| entry(i, j) * x[j]).sum();
            assert!(
                (ax - b[i]).abs() <= 1e-13 * norm_a * norm_x * n as f64,
                "row {i}: {ax} vs {}",
                b[i]
            );
        }
        // Two equal columns: singular.
        let mut s = a.clone();
        let (c0, c1) = s.split_at_mut(n);
        c1[..n].copy_from_slice(c0);
        assert!(!lu_in_place(&mut s, &mut piv, n));
    }
}
