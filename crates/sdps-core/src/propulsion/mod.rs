//! Propulsion: thrust-curve motors and the hybrid (paraffin or HTPB / N2O) motor model.
//!
//! Each part is a small model with declared inputs and outputs in SI units:
//!
//! | module | model |
//! |---|---|
//! | [`n2o`] | N2O saturation properties (ESDU 91022) |
//! | [`tank`] | self-pressurised N2O tank: two-phase equilibrium, then polytropic vapour blowdown |
//! | [`injector`] | SPI, HEM and Dyer two-phase injector models; gas orifice flow |
//! | [`grain`] | circular-port fuel grain, `rdot = a G_ox^n`, fuel presets |
//! | [`combustion`] | NASA CEA tables (c*, gamma, M, T_c) vs O/F and chamber pressure |
//! | [`nozzle`] | isentropic nozzle: exit Mach and pressure, thrust, separation flag |
//! | [`curve`] | thrust-curve motors: `.eng`, `.rse`, CSV, constant thrust; `.eng`/`.rse` writers |
//! | [`database`] | the motor database: a motor by its designation in folders with an `index.csv` |
//! | [`hybrid`] | the coupled motor with integrated states and quasi-steady chamber pressure |

pub mod combustion;
pub mod curve;
pub mod database;
pub mod grain;
pub mod hybrid;
pub mod injector;
pub mod n2o;
pub mod nozzle;
pub mod tank;

pub use combustion::{CombustionInput, CombustionOutput, CombustionTable};
pub use curve::{CurveSample, ThrustCurve};
pub use grain::{FuelPreset, GrainConfig, GrainInput, GrainOutput, RegressionLaw};
pub use hybrid::{HybridMotor, HybridMotorConfig, HybridOutput, HYBRID_STATE_COUNT};
pub use injector::{InjectorConfig, InjectorInput, InjectorModel, InjectorOutput, InjectorUpstream};
pub use n2o::SaturationProperties;
pub use nozzle::{NozzleConfig, NozzleInput, NozzleOutput};
pub use tank::{Tank, TankConfig, TankFill, TankOutput, TankPhase, TankState};
