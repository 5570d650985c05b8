//! Rosenbrock-W methods as data: ROS34PW2.
//!
//! A Rosenbrock-W method (HNW II §IV.7, "W-methods") solves one linear system
//! per stage with a matrix `W` that need only approximate the Jacobian
//! `df/dy`: its order conditions hold for *any* `W`, so the Jacobian can be
//! a finite-difference one, kept over several steps, and the accuracy of the
//! step does not depend on it. What `W` buys is stability: with `W` close to
//! the Jacobian the method is L-stable, and a step is no longer held to
//! |lambda h| of about 2-3 on the weathercock (short-period) oscillation of a
//! statically stable rocket, as an explicit method's is (see
//! docs/validation/timestep-study.md and docs/models/integrators.md).

// The coefficients are written with the 17 digits they are published with.
#![allow(clippy::excessive_precision)]

use super::ButcherTableau;

/// The coefficients of an s-stage Rosenbrock-W method in the form of HNW II
/// §IV.7, eq. (7.4), for `y' = f(t, y)` with W approximating `df/dy`:
///
/// ```text
/// (I - h gamma_ii W) k_i = h f(t + c_i h, y + sum_{j<i} alpha_ij k_j) + h W sum_{j<i} gamma_ij k_j
/// y_new = y + sum_i b_i k_i,   y_hat = y + sum_i b_hat_i k_i   (embedded)
/// ```
///
/// `explicit` holds alpha (its `a`), `b`, `b_hat` (its `b_err`), the nodes
/// and the orders: with W = 0 a W-method *is* that explicit Runge-Kutta
/// method, which is how the order conditions can be checked on it. No
/// `h^2 gamma_i df/dt` term is needed: for a W-method the time column of the
/// Jacobian of the autonomous form may be approximated by zero, so the stage
/// times are `t + c_i h`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RosenbrockW {
    pub explicit: ButcherTableau,
    /// gamma_ij, j <= i: row i has i + 1 entries (the diagonal last; all
    /// diagonals equal, so one LU decomposition serves every stage).
    pub gamma: &'static [&'static [f64]],
    /// Continuous extension: `y(t + theta h) = y + sum_i b_i(theta) k_i` with
    /// `b_i(theta) = sum_p interp[i][p] theta^(p+1)`; `b_i(1) = b_i`.
    pub interp: &'static [&'static [f64]],
}

/// gamma of ROS34PW2, the root of the L-stability condition (Rang & Angermann 2005).
const G: f64 = 4.358_665_215_084_590_0e-1;

/// ROS34PW2: J. Rang and L. Angermann, "New Rosenbrock W-methods of order 3
/// for partial differential algebraic equations of index 1", BIT Numer. Math.
/// 45 (2005) 761-787. Four stages, order 3 for any W (a W-method), embedded
/// order 2, L-stable (R(inf) = 0), stiffly accurate (y_new is the last
/// stage's argument plus its implicit part). Coefficients as published
/// (also PETSc's TSROSWRA34PW2). The cubic continuous extension is the one
/// PETSc distributes with the method (`binterpt`, interpolation order 3); its
/// order is checked in tests/suite/rosenbrock.rs.
pub const ROS34PW2: RosenbrockW = RosenbrockW {
    explicit: ButcherTableau {
        name: "ros34pw2",
        a: &[
            &[],
            &[8.717_330_430_169_180_1e-1],
            &[8.445_706_001_536_942_3e-1, -1.129_906_423_648_418_5e-1],
            &[0.0, 0.0, 1.0],
        ],
        b: &[
            2.421_238_070_609_534_6e-1,
            -1.223_250_583_904_514_7,
            1.545_260_255_335_102_0,
            G,
        ],
        b_err: Some(&[
            3.781_090_314_581_936_9e-1,
            -9.604_229_221_242_317_8e-2,
            5.0e-1,
            2.179_332_607_542_295_0e-1,
        ]),
        c: &[
            0.0,
            8.717_330_430_169_180_1e-1,
            8.445_706_001_536_942_3e-1 - 1.129_906_423_648_418_5e-1,
            1.0,
        ],
        order: 3,
        embedded_order: 2,
        fsal: false,
        dense: None,
    },
    gamma: &[
        &[G],
        &[-8.717_330_430_169_180_1e-1, G],
        &[-9.033_805_701_304_408_2e-1, 5.418_067_238_809_532_6e-2, G],
        &[
            2.421_238_070_609_534_6e-1,
            -1.223_250_583_904_514_7,
            5.452_602_553_351_021_4e-1,
            G,
        ],
    ],
    interp: &[
        &[
            1.056_429_845_579_409_4,
            -1.386_488_269_975_957_3,
            5.721_822_314_575_016e-1,
        ],
        &[2.296_429_974_281_067, -8.262_611_700_275_677, 4.742_931_142_090_097],
        &[-1.307_599_564_525_376, 7.250_979_895_056_055, -4.398_120_075_195_578],
        &[-1.045_260_255_335_102, 2.398_120_075_195_581, -9.169_932_983_520_199e-1],
    ],
};

/// The method in the form that avoids products with W (HNW II §IV.7,
/// eq. 7.25): with `u_i = sum_{j<=i} gamma_ij k_i` and `Gamma = (gamma_ij)`,
///
/// ```text
/// (I / (h gamma) - W) u_i = f(t + c_i h, y + sum_{j<i} a_ij u_j) + sum_{j<i} (c_ij / h) u_j
/// y_new = y + sum_i m_i u_i
/// ```
///
/// with `a = alpha Gamma^-1`, `c_ij = -(Gamma^-1)_ij` (j < i), `m = b Gamma^-1`.
/// The interpolation weights transform the same way. Computed once from the
/// published coefficients, so only those appear in the source.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Transformed {
    pub stages: usize,
    pub gamma: f64,
    /// a_ij, row-major s x s (strictly lower).
    pub a: Vec<f64>,
    /// c_ij, row-major s x s (strictly lower).
    pub c: Vec<f64>,
    pub m: Vec<f64>,
    /// m_i - m_hat_i: the error estimate is sum_i e_i u_i.
    pub e: Vec<f64>,
    /// Interpolation weights of u_i, row-major s x 3: the step's cubic is
    /// `y + theta D0 + theta^2 D1 + theta^3 D2`, `D_p = sum_i w[i][p] u_i`.
    pub interp: Vec<f64>,
    pub nodes: Vec<f64>,
    pub order: u8,
    pub embedded_order: u8,
}

impl RosenbrockW {
    pub(crate) fn transformed(&self) -> Transformed {
        let s = self.explicit.stages();
        // Gamma^-1 by forward substitution (Gamma is lower triangular).
        let gamma = |i: usize, j: usize| if j <= i { self.gamma[i][j] } else { 0.0 };
        let mut inv = vec![0.0; s * s];
        for col in 0..s {
            for i in 0..s {
                let mut v = if i == col { 1.0 } else { 0.0 };
                for j in 0..i {
                    v -= gamma(i, j) * inv[j * s + col];
                }
                inv[i * s + col] = v / gamma(i, i);
            }
        }
        let alpha = |i: usize, j: usize| if j < i { self.explicit.a[i][j] } else { 0.0 };
        let mut a = vec![0.0; s * s];
        let mut c = vec![0.0; s * s];
        for i in 0..s {
            for j in 0..i {
                a[i * s + j] = (0..s).map(|k| alpha(i, k) * inv[k * s + j]).sum();
                c[i * s + j] = -inv[i * s + j];
            }
        }
        let row_times_inv = |w: &dyn Fn(usize) -> f64| -> Vec<f64> {
            (0..s).map(|j| (0..s).map(|k| w(k) * inv[k * s + j]).sum()).collect()
        };
        let b_hat = self.explicit.b_err.expect("a Rosenbrock-W pair has embedded weights");
        let m = row_times_inv(&|k| self.explicit.b[k]);
        let m_hat = row_times_inv(&|k| b_hat[k]);
        let mut interp = vec![0.0; s * 3];
        for p in 0..3 {
            let w = row_times_inv(&|k| self.interp[k][p]);
            for i in 0..s {
                interp[i * 3 + p] = w[i];
            }
        }
        Transformed {
            stages: s,
            gamma: self.gamma[0][0],
            a,
            c,
            e: m.iter().zip(&m_hat).map(|(m, mh)| m - mh).collect(),
            m,
            interp,
            nodes: self.explicit.c.to_vec(),
            order: self.explicit.order,
            embedded_order: self.explicit.embedded_order,
        }
    }
}
