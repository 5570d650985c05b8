//! Monte Carlo dispersion and deterministic sweeps on one runner.
//!
//! - [`config`]: the `[montecarlo]` section (samples, seed, perturbations, failures).
//! - [`keypath`]: key paths into the case's value tree, checked against the base case.
//! - [`sample`]: the per-sample generator (seed, index) and the distributions.
//! - [`runner`]: the [`Plan`] of samples and its thread-pool runner.
//! - [`table`]: the per-flight table.
//!
//! The statistics, the output files, resuming and the Dask backend live in
//! Python (`sdps.montecarlo`); they call [`Plan::run`] on chunks of indices.

/// The `[montecarlo]` section of a case (its schema lives with the case).
pub use crate::case::montecarlo as config;
pub mod keypath;
pub mod runner;
pub mod sample;
pub mod table;

pub use config::{Distribution, FailureConfig, MonteCarloConfig, Perturbation};
pub use keypath::KeyPath;
pub use runner::{case_from_value, Draw, Plan, SampleResult, Status};
pub use table::{table, Column};
