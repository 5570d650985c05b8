//! Explicit Runge-Kutta methods as data (Butcher tableaus).
//!
//! Keeping the coefficients as data rather than hand-unrolled code means one
//! stepper ([`super::Integrator`]) serves every method, and a transcription
//! error can be caught by checking the order conditions on the table itself
//! (see `tests/suite/integrators.rs`).

use crate::error::{SdpsError, SdpsResult};

/// The coefficients of an explicit Runge-Kutta method:
///
/// ```text
/// k_i   = f(t + c_i h, y + h * sum_{j<i} a_ij k_j)
/// y_new = y + h * sum_i b_i k_i
/// err   = h * sum_i (b_i - b_err_i) k_i        (embedded pairs only)
/// ```
///
/// Notation follows Hairer, Nørsett & Wanner, *Solving Ordinary Differential
/// Equations I* (2nd ed., Springer 1993), §II.1 and §II.4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ButcherTableau {
    /// Short name used in messages.
    pub name: &'static str,
    /// Strictly lower-triangular matrix, one row per stage: row `i` holds the
    /// `i` coefficients `a_i0 .. a_i(i-1)` (row 0 is empty).
    pub a: &'static [&'static [f64]],
    /// Weights of the propagated solution.
    pub b: &'static [f64],
    /// Weights of the embedded lower-order solution, for error estimation.
    /// `None` for fixed-step methods.
    pub b_err: Option<&'static [f64]>,
    /// Nodes (stage times as fractions of the step).
    pub c: &'static [f64],
    /// Order of the propagated solution (`b`).
    pub order: u8,
    /// Order of the embedded solution (`b_err`); 0 when there is none.
    pub embedded_order: u8,
    /// "First same as last": the last row of `a` equals `b` and the last node
    /// is 1, so the last stage is `f(t + h, y_new)` and serves as the first
    /// stage of the next step.
    pub fsal: bool,
    /// Optional weights `d_i` (one per stage) of a quartic continuous
    /// extension. The dense output is the cubic Hermite interpolant through
    /// `(y0, f0)` and `(y1, f1)` plus the correction
    /// `theta^2 (1-theta)^2 * h * sum_i d_i k_i`, which is the form Hairer's
    /// `dopri5` uses (`contd5`). `None`: plain cubic Hermite interpolation.
    pub dense: Option<&'static [f64]>,
}

impl ButcherTableau {
    /// Number of stages.
    pub fn stages(&self) -> usize {
        self.b.len()
    }

    /// Whether the method carries an error estimate (and so adapts its step).
    pub fn is_adaptive(&self) -> bool {
        self.b_err.is_some()
    }

    /// Checks the shape and the basic consistency conditions (row sums equal
    /// the nodes, weights sum to one, FSAL rows match). Cheap; run once when an
    /// integrator is built from a user-supplied tableau.
    pub fn validate(&self) -> SdpsResult<()> {
        let bad = |what: &str| Err(SdpsError::invalid("integrator.tableau", self.name, what));
        let s = self.b.len();
        if s == 0 {
            return bad("at least one stage");
        }
        if self.a.len() != s || self.c.len() != s {
            return bad("as many rows of `a` and nodes `c` as weights `b`");
        }
        const TOL: f64 = 1e-12;
        for (i, row) in self.a.iter().enumerate() {
            if row.len() != i {
                return bad("an explicit method: row i of `a` has exactly i entries");
            }
            let sum: f64 = row.iter().sum();
            if (sum - self.c[i]).abs() > TOL {
                return bad("row sums of `a` equal to the nodes `c`");
            }
        }
        if (self.b.iter().sum::<f64>() - 1.0).abs() > TOL {
            return bad("weights `b` summing to 1");
        }
        if let Some(be) = self.b_err {
            if be.len() != s || (be.iter().sum::<f64>() - 1.0).abs() > TOL {
                return bad("embedded weights `b_err`, one per stage, summing to 1");
            }
            if self.embedded_order == 0 {
                return bad("an embedded order >= 1 when `b_err` is given");
            }
        }
        if let Some(d) = self.dense {
            if d.len() != s {
                return bad("dense-output weights `d`, one per stage");
            }
        }
        if self.fsal {
            let last = self.a[s - 1];
            let same = last.iter().zip(self.b.iter()).all(|(a, b)| (a - b).abs() <= TOL);
            if s < 2 || !same || self.b[s - 1] != 0.0 || self.c[s - 1] != 1.0 {
                return bad("for FSAL: last row of `a` equal to `b`, last node 1, last weight 0");
            }
        }
        if self.order == 0 {
            return bad("an order >= 1");
        }
        Ok(())
    }
}

/// Explicit (forward) Euler, order 1. For tests and comparison only: its
/// error is far too large for flight simulation at practical step sizes.
pub const EULER: ButcherTableau = ButcherTableau {
    name: "euler",
    a: &[&[]],
    b: &[1.0],
    b_err: None,
    c: &[0.0],
    order: 1,
    embedded_order: 0,
    fsal: false,
    dense: None,
};

/// The classic fourth-order Runge-Kutta method (Kutta 1901; Hairer, Nørsett &
/// Wanner, Solving ODEs I, §II.1).
pub const RK4: ButcherTableau = ButcherTableau {
    name: "rk4",
    a: &[&[], &[0.5], &[0.0, 0.5], &[0.0, 0.0, 1.0]],
    b: &[1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
    b_err: None,
    c: &[0.0, 0.5, 0.5, 1.0],
    order: 4,
    embedded_order: 0,
    fsal: false,
    dense: None,
};

/// Dormand & Prince's embedded 5(4) pair ("DOPRI5"): J. R. Dormand and
/// P. J. Prince, "A family of embedded Runge-Kutta formulae", J. Comput. Appl.
/// Math. 6 (1980) 19-26; coefficients as in Hairer, Nørsett & Wanner, Solving
/// ODEs I, Table 5.2 (§II.5). The 5th-order solution is propagated (local
/// extrapolation) and the 4th-order one only estimates the error. Seven
/// stages, but FSAL: the 7th stage is f(t+h, y_new) and is reused as the next
/// step's first stage, so an accepted step costs 6 evaluations.
///
/// Dense output: the order-4 continuous extension of Hairer's `dopri5.f`
/// (subroutine `contd5`; HNW I §II.6), whose coefficients are due to
/// L. F. Shampine, "Some practical Runge-Kutta formulas", Math. Comp. 46
/// (1986) 135-150. It costs no extra evaluation.
pub const DORMAND_PRINCE_54: ButcherTableau = ButcherTableau {
    name: "dopri45",
    a: &[
        &[],
        &[1.0 / 5.0],
        &[3.0 / 40.0, 9.0 / 40.0],
        &[44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0],
        &[19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0],
        &[
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
        ],
        &[
            35.0 / 384.0,
            0.0,
            500.0 / 1113.0,
            125.0 / 192.0,
            -2187.0 / 6784.0,
            11.0 / 84.0,
        ],
    ],
    b: &[
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
        0.0,
    ],
    b_err: Some(&[
        5179.0 / 57600.0,
        0.0,
        7571.0 / 16695.0,
        393.0 / 640.0,
        -92097.0 / 339200.0,
        187.0 / 2100.0,
        1.0 / 40.0,
    ]),
    c: &[0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0],
    order: 5,
    embedded_order: 4,
    fsal: true,
    dense: Some(&[
        -12715105075.0 / 11282082432.0,
        0.0,
        87487479700.0 / 32700410799.0,
        -10690763975.0 / 1880347072.0,
        701980252875.0 / 199316789632.0,
        -1453857185.0 / 822651844.0,
        69997945.0 / 29380423.0,
    ]),
};
