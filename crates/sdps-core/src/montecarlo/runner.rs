//! The runner: a plan of samples (random draws or a grid of set values) on a
//! base case, each sample flown independently on a thread pool.
//!
//! A sample is the base case as a JSON value tree with the sample's values set
//! at their key paths, deserialised and checked as any case file, built into a
//! [`FlightSetup`], given its failures, and flown without a history. A sample
//! that cannot be built, or whose flight fails, panics or ends at the maximum
//! time, is recorded with its status and reason; the batch goes on.

use super::config::{FailureKind, MonteCarloConfig, Resolved};
use super::keypath::KeyPath;
use super::sample::{draw, sample_rng, uniform01};
use crate::case::Case;
use crate::case::MotorKind;
use crate::error::{SdpsError, SdpsResult};
use crate::flight::motor::Motor;
use crate::flight::motor_set::{MotorIdentity, UPPER_BODY};
use crate::flight::staging::StagedSetup;
use crate::flight::{EndReason, FlightSetup, Summary};
use rayon::prelude::*;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// What a sample's values come from.
#[derive(Debug, Clone)]
enum Source {
    /// Draws from distributions, with failures, under a seed.
    Random {
        seed: u64,
        dists: Vec<Resolved>,
        failures: Vec<(f64, FailureKind)>,
    },
    /// Every combination of the listed values (the last key varies fastest).
    Grid { values: Vec<Vec<Value>> },
}

/// A checked plan: the base case, the keys set per sample and where their values come from.
#[derive(Debug, Clone)]
pub struct Plan {
    base: Value,
    base_dir: PathBuf,
    keys: Vec<KeyPath>,
    source: Source,
    samples: u64,
    /// Names of the failure columns (`motor.no_ignition`, `recovery.parachutes.main`, ...).
    pub failure_names: Vec<String>,
    stop_at_max_time: bool,
    /// A staged case's dropped stages, in the order they separate: each has its
    /// own landing columns (`<stage>.impact_north_m`, ...).
    pub body_names: Vec<String>,
}

/// The values and failures of one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Draw {
    pub inputs: Vec<Value>,
    pub failed: Vec<bool>,
    /// Fraction of the burn at which an early burnout happens (None without one).
    pub burn_fraction: Option<f64>,
    /// The lower stages' early burnouts: (stage index, fraction of the burn).
    pub stage_burn_fractions: Vec<(usize, f64)>,
}

/// How a sample ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// The flight reached the ground (or the end time of a max-time case).
    Ok,
    /// The flight was still going at the maximum time.
    MaxTime,
    /// The vehicle never left the rail.
    StayedOnRail,
    /// The numerical solution failed (NaN, step size underflow).
    Failed,
    /// The sample's case is invalid (a drawn value out of its range) or could not be built.
    InvalidInput,
    /// The flight code panicked (a bug); the message is the reason.
    Panicked,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::MaxTime => "max_time",
            Status::StayedOnRail => "stayed_on_rail",
            Status::Failed => "failed",
            Status::InvalidInput => "invalid_input",
            Status::Panicked => "panicked",
        }
    }
}

/// One flown sample.
#[derive(Debug, Clone)]
pub struct SampleResult {
    pub index: u64,
    pub draw: Draw,
    pub status: Status,
    pub reason: String,
    pub summary: Option<Summary>,
    /// The dropped stages' summaries, in `Plan::body_names` order (None where
    /// the flight ended before a stage separated).
    pub bodies: Vec<Option<Summary>>,
}

/// A case from a JSON value tree, checked; relative paths resolve against `base_dir`.
pub fn case_from_value(value: Value, base_dir: &Path) -> SdpsResult<Case> {
    let mut case: Case = serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        SdpsError::Config(format!("{path}: {}", e.into_inner()))
    })?;
    case.base_dir = base_dir.to_path_buf();
    case.validate()?;
    Ok(case)
}

fn base_tree(case: &Case) -> Value {
    let mut base = serde_json::to_value(case).expect("a case serialises");
    base["montecarlo"] = Value::Null;
    base
}

impl Plan {
    /// A Monte Carlo plan from the case's `[montecarlo]` section (or an empty one),
    /// with `samples` and `seed` overriding it. Every key path, distribution and
    /// failure is checked here, and the case is built once with each input at its
    /// mean, so a mistake is reported before any flight runs.
    pub fn monte_carlo(case: &Case, samples: Option<u64>, seed: Option<u64>) -> SdpsResult<Plan> {
        let mut config = case.montecarlo.clone().unwrap_or(MonteCarloConfig {
            samples: 100,
            seed: 0,
            chunk_size: None,
            vary: Vec::new(),
            fail: Vec::new(),
        });
        if let Some(n) = samples {
            config.samples = n;
        }
        if let Some(s) = seed {
            config.seed = s;
        }
        if config.samples == 0 {
            return Err(SdpsError::invalid("montecarlo.samples", 0, "at least 1 sample"));
        }
        let base = base_tree(case);
        let mut keys = Vec::new();
        let mut dists = Vec::new();
        for (i, p) in config.vary.iter().enumerate() {
            let field = format!("montecarlo.vary[{i}]");
            let key = KeyPath::resolve(&p.key, &base).map_err(|e| prefix(&field, e))?;
            if keys.iter().any(|k: &KeyPath| k.text == key.text) {
                return Err(SdpsError::Config(format!("{field}.key = \"{}\": varied twice", p.key)));
            }
            let nominal = match key.get(&base) {
                Some(Value::Number(n)) => n.as_f64(),
                Some(Value::Null) | None => None,
                Some(other) => {
                    return Err(SdpsError::Config(format!(
                        "{field}.key = \"{}\": the case holds {other} there, not a number",
                        p.key
                    )))
                }
            };
            let dist = p.resolve(&field, nominal)?;
            // Build the case with this input at its centre: a key that takes no number,
            // or a centre outside the key's valid range, is reported now.
            let centre = match dist {
                Resolved::Normal { mean, .. } | Resolved::TruncatedNormal { mean, .. } => mean,
                Resolved::Uniform { low, high } => 0.5 * (low + high),
                Resolved::UniformDirection => 180.0,
            };
            trial(&base, &case.base_dir, &key, number(centre)).map_err(|e| prefix(&field, e))?;
            keys.push(key);
            dists.push(dist);
        }
        let parachutes: Vec<String> = case.recovery.parachutes.iter().map(|p| p.name.clone()).collect();
        let stage_parachutes: Vec<(String, Vec<String>)> = case
            .stages
            .iter()
            .map(|st| {
                (
                    st.name.clone(),
                    st.recovery.parachutes.iter().map(|p| p.name.clone()).collect(),
                )
            })
            .collect();
        let motor_labels: Vec<String> = crate::case::motor_labels(&case.motor, &case.motors)
            .into_iter()
            .map(|(_, label)| label)
            .collect();
        let mut failures = Vec::new();
        let mut failure_names = Vec::new();
        for (i, f) in config.fail.iter().enumerate() {
            let field = format!("montecarlo.fail[{i}]");
            let kind = f.resolve(&field, &parachutes, &stage_parachutes, &motor_labels)?;
            if matches!(kind, FailureKind::NoIgnition | FailureKind::EarlyBurnout { .. })
                && case.motor.kind == MotorKind::None
            {
                return Err(SdpsError::Config(format!(
                    "{field}.what = \"{}\": the case has no motor (motor.kind = \"none\")",
                    f.what
                )));
            }
            if let FailureKind::StageNoIgnition { stage } | FailureKind::StageEarlyBurnout { stage, .. } = kind {
                if case.stages[stage].motor.kind == MotorKind::None {
                    return Err(SdpsError::Config(format!(
                        "{field}.what = \"{}\": stage {} has no motor",
                        f.what, case.stages[stage].name
                    )));
                }
            }
            if failure_names.contains(&f.what) {
                return Err(SdpsError::Config(format!(
                    "{field}.what = \"{}\": listed twice",
                    f.what
                )));
            }
            failure_names.push(f.what.clone());
            failures.push((f.probability, kind));
        }
        Ok(Plan {
            base,
            base_dir: case.base_dir.clone(),
            keys,
            source: Source::Random {
                seed: config.seed,
                dists,
                failures,
            },
            samples: config.samples,
            failure_names,
            stop_at_max_time: case.simulation.stop == crate::case::StopCondition::MaxTime,
            body_names: crate::build::stages::dropped_body_names(case),
        })
    }

    /// A deterministic sweep: every combination of the values given per key
    /// (the last key varies fastest). Each value is tried on the case first.
    pub fn sweep(case: &Case, sets: &[(String, Vec<Value>)]) -> SdpsResult<Plan> {
        if sets.is_empty() {
            return Err(SdpsError::Config(
                "sweep: give at least one KEY=v1,v2,... to vary".into(),
            ));
        }
        let base = base_tree(case);
        let mut keys = Vec::new();
        let mut values = Vec::new();
        let mut samples: u64 = 1;
        for (text, vals) in sets {
            let key = KeyPath::resolve(text, &base)?;
            if keys.iter().any(|k: &KeyPath| k.text == key.text) {
                return Err(SdpsError::Config(format!("sweep: \"{text}\" is set twice")));
            }
            if vals.is_empty() {
                return Err(SdpsError::Config(format!("sweep: \"{text}\" has no values")));
            }
            for v in vals {
                trial(&base, &case.base_dir, &key, v.clone())
                    .map_err(|e| SdpsError::Config(format!("sweep: {text} = {v}: {e}")))?;
            }
            samples = samples.saturating_mul(vals.len() as u64);
            keys.push(key);
            values.push(vals.clone());
        }
        Ok(Plan {
            base,
            base_dir: case.base_dir.clone(),
            keys,
            source: Source::Grid { values },
            samples,
            failure_names: Vec::new(),
            stop_at_max_time: case.simulation.stop == crate::case::StopCondition::MaxTime,
            body_names: crate::build::stages::dropped_body_names(case),
        })
    }

    /// Number of samples.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// The key paths set per sample, in column order.
    pub fn input_names(&self) -> Vec<String> {
        self.keys.iter().map(|k| k.text.clone()).collect()
    }

    /// Whether the plan draws an early-burnout fraction.
    pub fn has_burn_fraction(&self) -> bool {
        matches!(&self.source, Source::Random { failures, .. }
            if failures.iter().any(|(_, k)| matches!(k, FailureKind::EarlyBurnout { .. })))
    }

    /// The values and failures of sample `index`: a pure function of (seed, index).
    /// Draw order: the inputs in the listed order, then for each failure one
    /// uniform (occurs when below the probability), plus one for the burnout
    /// fraction, drawn whether or not the failure occurs.
    pub fn draw(&self, index: u64) -> Draw {
        match &self.source {
            Source::Random { seed, dists, failures } => {
                let mut rng = sample_rng(*seed, index);
                let inputs = dists.iter().map(|d| number(draw(d, &mut rng))).collect();
                let mut failed = Vec::with_capacity(failures.len());
                let mut burn_fraction = None;
                let mut stage_burn_fractions = Vec::new();
                for (p, kind) in failures {
                    let occurs = uniform01(&mut rng) < *p;
                    match *kind {
                        FailureKind::EarlyBurnout {
                            min_fraction,
                            max_fraction,
                        } => {
                            let f = min_fraction + (max_fraction - min_fraction) * uniform01(&mut rng);
                            if occurs {
                                burn_fraction = Some(f);
                            }
                        }
                        FailureKind::StageEarlyBurnout {
                            stage,
                            min_fraction,
                            max_fraction,
                        } => {
                            let f = min_fraction + (max_fraction - min_fraction) * uniform01(&mut rng);
                            if occurs {
                                stage_burn_fractions.push((stage, f));
                            }
                        }
                        _ => {}
                    }
                    failed.push(occurs);
                }
                Draw {
                    inputs,
                    failed,
                    burn_fraction,
                    stage_burn_fractions,
                }
            }
            Source::Grid { values } => {
                let mut rest = index;
                let mut inputs = vec![Value::Null; values.len()];
                for (slot, vals) in inputs.iter_mut().zip(values.iter()).rev() {
                    let n = vals.len() as u64;
                    *slot = vals[(rest % n) as usize].clone();
                    rest /= n;
                }
                Draw {
                    inputs,
                    failed: Vec::new(),
                    burn_fraction: None,
                    stage_burn_fractions: Vec::new(),
                }
            }
        }
    }

    /// Builds and flies sample `index`. Never fails: problems are the result's status.
    pub fn run_sample(&self, index: u64) -> SampleResult {
        let draw = self.draw(index);
        let mut result = SampleResult {
            index,
            draw,
            status: Status::Ok,
            reason: String::new(),
            summary: None,
            bodies: Vec::new(),
        };
        let setup = match self.setup_for(&result.draw) {
            Ok(mut s) => {
                if let Source::Random { seed, .. } = &self.source {
                    for one in s.setups_mut() {
                        one.env.wind.redraw_turbulence(&mut turbulence_rng(*seed, index));
                    }
                }
                s
            }
            Err(e) => {
                result.status = Status::InvalidInput;
                result.reason = e.to_string();
                return result;
            }
        };
        let flown = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| setup.run(false)));
        match flown {
            Ok(flight) => {
                result.status = match &flight.end_reason {
                    EndReason::Impact => Status::Ok,
                    EndReason::MaxTime if self.stop_at_max_time => Status::Ok,
                    EndReason::MaxTime => Status::MaxTime,
                    EndReason::StayedOnRail | EndReason::FellBackOnRail => Status::StayedOnRail,
                    EndReason::Failed(_) => Status::Failed,
                };
                if result.status != Status::Ok {
                    result.reason = flight.end_reason.describe();
                }
                result.summary = Some(flight.summary);
                result.bodies = self
                    .body_names
                    .iter()
                    .map(|name| {
                        flight
                            .bodies
                            .iter()
                            .find(|b| &b.summary.name == name)
                            .map(|b| b.summary.clone())
                    })
                    .collect();
            }
            Err(payload) => {
                result.status = Status::Panicked;
                result.reason = payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "panic".into());
            }
        }
        result
    }

    /// The case of a draw: the base case with the draw's values set, checked.
    pub fn case_for(&self, draw: &Draw) -> SdpsResult<Case> {
        let mut tree = self.base.clone();
        for (key, v) in self.keys.iter().zip(&draw.inputs) {
            key.set(&mut tree, v.clone());
        }
        case_from_value(tree, &self.base_dir)
    }

    /// The flight setup of a draw: the case with the values set, built, with its failures.
    fn setup_for(&self, draw: &Draw) -> SdpsResult<SampleSetup> {
        let case = self.case_for(draw)?;
        let mut sample = SampleSetup::from_case(&case)?;
        if let Source::Random { failures, .. } = &self.source {
            let mut no_ignition = false;
            for ((_, kind), &occurs) in failures.iter().zip(&draw.failed) {
                match kind {
                    FailureKind::NoIgnition => no_ignition |= occurs,
                    FailureKind::EarlyBurnout { .. } => {}
                    // The case's [motor] and [recovery] are the upper stage's.
                    FailureKind::Parachute(i) => {
                        if occurs {
                            sample.upper_mut().parachutes[*i].works = false;
                        }
                    }
                    FailureKind::StageParachute { stage, index } => {
                        if let (true, SampleSetup::Staged(s)) = (occurs, &mut sample) {
                            s.dropped[*stage].parachutes[*index].works = false;
                        }
                    }
                    FailureKind::SetMotorNoIgnition { label } => {
                        if let (true, Some(id)) = (occurs, upper_motor_identity(&case, label)) {
                            sample.fail_motors(|m| *m == id, true, None);
                        }
                    }
                    // A lower stage's `motor`, in the stacks that fly it (and handed to the dropped stage).
                    FailureKind::StageNoIgnition { stage } => {
                        if occurs {
                            let name = case.stages[*stage].name.as_str();
                            sample.fail_motors(|(b, g, _)| b == name && g == "motor", true, None);
                        }
                    }
                    FailureKind::StageEarlyBurnout { .. } => {}
                }
            }
            for &(stage, fraction) in &draw.stage_burn_fractions {
                let name = case.stages[stage].name.as_str();
                sample.fail_motors(|(b, g, _)| b == name && g == "motor", false, Some(fraction));
            }
            // The upper stage's `motor`, wherever it flies (in a stack that carries it lit).
            sample.fail_motors(
                |(b, g, _)| b == UPPER_BODY && g == "motor",
                no_ignition,
                draw.burn_fraction,
            );
        }
        Ok(sample)
    }

    /// Flies the samples `indices` on `threads` threads (0: one per core), in index order.
    pub fn run(&self, indices: &[u64], threads: usize) -> SdpsResult<Vec<SampleResult>> {
        if let Some(&bad) = indices.iter().find(|&&i| i >= self.samples) {
            return Err(SdpsError::invalid(
                "sample index",
                bad,
                format!("an index below the number of samples, {}", self.samples),
            ));
        }
        if threads == 1 {
            return Ok(indices.iter().map(|&i| self.run_sample(i)).collect());
        }
        Ok(thread_pool(threads)?.install(|| indices.par_iter().map(|&i| self.run_sample(i)).collect()))
    }
}

/// The process's thread pool of `threads` threads (0: one per core), started
/// on first use and kept. A run is flown in chunks (50 samples by default from
/// Python), each a call of [`Plan::run`]: a pool per call started its threads
/// anew for every chunk, and with them the per-thread caches of the build
/// (`build::parts`), so every chunk paid a cold build on each thread. 5,000
/// samples of the bench's Monte Carlo case in chunks of 50 took 11.2 s (20.5
/// CPU s) on 2 threads that way, 7.5 s in chunks of 2,500. Idle pools' threads
/// sleep.
fn thread_pool(threads: usize) -> SdpsResult<std::sync::Arc<rayon::ThreadPool>> {
    use std::sync::{Arc, Mutex};
    static POOLS: Mutex<Vec<(usize, Arc<rayon::ThreadPool>)>> = Mutex::new(Vec::new());
    let mut pools = POOLS.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some((_, pool)) = pools.iter().find(|(n, _)| *n == threads) {
        return Ok(Arc::clone(pool));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SdpsError::Config(format!("threads = {threads}: cannot start the thread pool: {e}")))?;
    let pool = Arc::new(pool);
    pools.push((threads, Arc::clone(&pool)));
    Ok(pool)
}

/// The stream a sample's turbulence field is drawn from: the sample's own
/// stream (seed, index) from word 2^40 on, far past the few draws of its
/// inputs and failures, so the field is a pure function of (seed, index) and
/// adding turbulence to a case changes none of its other draws.
pub fn turbulence_rng(seed: u64, index: u64) -> rand_chacha::ChaCha8Rng {
    let mut rng = sample_rng(seed, index);
    rng.set_word_pos(1u128 << 40);
    rng
}

/// The models of one sample: one body, or a staged vehicle's phases and dropped stages.
enum SampleSetup {
    One(Box<FlightSetup>),
    Staged(Box<StagedSetup>),
}

impl SampleSetup {
    fn from_case(case: &Case) -> SdpsResult<Self> {
        Ok(if case.stages.is_empty() {
            SampleSetup::One(Box::new(FlightSetup::from_case(case)?))
        } else {
            SampleSetup::Staged(Box::new(crate::build::stages::staged_setup(case)?))
        })
    }

    /// The setup of the case's own [motor] and [recovery] (a staged vehicle's upper stage).
    fn upper_mut(&mut self) -> &mut FlightSetup {
        match self {
            SampleSetup::One(s) => s,
            SampleSetup::Staged(s) => s.phases.last_mut().expect("a staged setup has its upper stage"),
        }
    }

    /// Applies a motor failure to the motors `select` picks by identity, in
    /// every phase that flies them (a staged vehicle's stacks and upper stage).
    fn fail_motors(&mut self, select: impl Fn(&MotorIdentity) -> bool, no_ignition: bool, burn_fraction: Option<f64>) {
        if !no_ignition && burn_fraction.is_none() {
            return;
        }
        match self {
            SampleSetup::One(s) => apply_motor_failures(s, UPPER_BODY, &select, no_ignition, burn_fraction),
            SampleSetup::Staged(s) => {
                let bodies = s.bodies.clone();
                for (j, phase) in s.phases.iter_mut().enumerate() {
                    let body = bodies.get(j).map_or(UPPER_BODY, String::as_str);
                    apply_motor_failures(phase, body, &select, no_ignition, burn_fraction);
                }
            }
        }
    }

    fn setups_mut(&mut self) -> Vec<&mut FlightSetup> {
        match self {
            SampleSetup::One(s) => vec![s.as_mut()],
            SampleSetup::Staged(s) => s.phases.iter_mut().chain(s.dropped.iter_mut()).collect(),
        }
    }

    fn run(&self, record: bool) -> crate::flight::Flight {
        match self {
            SampleSetup::One(s) => s.run(record),
            SampleSetup::Staged(s) => s.run(record),
        }
    }
}

/// The identity of the upper stage's motor `label` (a copy of one of its entries).
fn upper_motor_identity(case: &Case, label: &str) -> Option<MotorIdentity> {
    let labels = crate::case::motor_labels(&case.motor, &case.motors);
    let at = labels.iter().position(|(_, l)| l == label)?;
    let group = labels[at].0.clone();
    let copy = labels[..at].iter().filter(|(g, _)| *g == group).count();
    Some((UPPER_BODY.to_string(), group, copy))
}

/// Applies the motor failures of a sample to the motors of `setup` (whose own
/// body is `body`) that `select` picks: a motor that does not ignite gives no
/// thrust and keeps its propellant; an early burnout ends the burn at
/// `fraction` of its duration. The hook for other motor models (the hybrid
/// motor) is here: they take the same two failures.
fn apply_motor_failures(
    setup: &mut FlightSetup,
    body: &str,
    select: &dyn Fn(&MotorIdentity) -> bool,
    no_ignition: bool,
    burn_fraction: Option<f64>,
) {
    let own_motor = (body.to_string(), "motor".to_string(), 0);
    match setup.motor.as_mut() {
        Some(Motor::Curve(m)) if select(&own_motor) => fail_curve(m, no_ignition, burn_fraction),
        Some(Motor::Hybrid(h)) if select(&own_motor) => h.apply_failures(no_ignition, burn_fraction),
        Some(Motor::Set(set)) => {
            let ids = set.identities(body);
            for (m, id) in set.motors.iter_mut().zip(&ids) {
                if select(id) {
                    fail_curve(&mut m.motor, no_ignition, burn_fraction);
                }
            }
            set.reschedule();
        }
        _ => {}
    }
}

fn fail_curve(m: &mut crate::flight::motor::CurveMotor, no_ignition: bool, burn_fraction: Option<f64>) {
    if no_ignition {
        m.thrust_scale = 0.0;
    }
    if let Some(f) = burn_fraction {
        m.cutoff_s = f * m.curve.end_time_s();
    }
}

/// Builds the case with one value set: the check of a key and a value before a run.
fn trial(base: &Value, base_dir: &Path, key: &KeyPath, value: Value) -> SdpsResult<()> {
    let mut tree = base.clone();
    key.set(&mut tree, value);
    let case = case_from_value(tree, base_dir)?;
    SampleSetup::from_case(&case).map(|_| ())
}

fn number(x: f64) -> Value {
    serde_json::Number::from_f64(x)
        .map(Value::Number)
        .unwrap_or(Value::Null)
}

fn prefix(field: &str, e: SdpsError) -> SdpsError {
    SdpsError::Config(format!("{field}: {e}"))
}
