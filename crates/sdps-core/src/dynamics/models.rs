//! The interfaces through which the flight loop asks the physical models for
//! their contribution at each evaluation, and the simple implementations that
//! verification cases need. The real vehicle, aerodynamics and motor models
//! implement the same traits.
//!
//! All models are evaluated at trial points of the integrator too, so they must
//! be pure functions of their inputs (no hidden state that changes per call).

use nalgebra::{Matrix3, Vector3};

/// Mass properties at one instant, in body axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassSample {
    pub mass_kg: f64,
    /// Centre of mass relative to the nose tip, body axes (x forward, so a CG
    /// 2 m aft of the tip is (-2, 0, 0)), m.
    pub cg_body_m: Vector3<f64>,
    /// Inertia tensor about the centre of mass, body axes, kg m^2
    /// (tensor convention: off-diagonal entries are minus the products of inertia).
    pub inertia_kg_m2: Matrix3<f64>,
    /// Time derivative of the inertia tensor, kg m^2/s.
    pub inertia_rate_kg_m2_s: Matrix3<f64>,
}

impl MassSample {
    /// Station of the CG aft of the nose tip, m.
    pub fn cg_station_m(&self) -> f64 {
        -self.cg_body_m.x
    }
}

/// Provides the mass properties of the vehicle.
pub trait MassModel: Send + Sync {
    /// Mass properties at time `t_s` given the propulsion's integrated states
    /// and its current output (propellant remaining, grain port, ...).
    fn mass_at(&self, t_s: f64, propulsion_states: &[f64], propulsion: &PropulsionSample) -> MassSample;
}

/// Constant mass properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantMass(pub MassSample);

impl MassModel for ConstantMass {
    fn mass_at(&self, _t_s: f64, _states: &[f64], _propulsion: &PropulsionSample) -> MassSample {
        self.0
    }
}

/// Mass properties varying linearly in time from `start` at `t_start_s` to
/// `end` at `t_end_s`, constant outside. The inertia rate is the constant slope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearMass {
    pub start: MassSample,
    pub end: MassSample,
    pub t_start_s: f64,
    pub t_end_s: f64,
}

impl MassModel for LinearMass {
    fn mass_at(&self, t_s: f64, _states: &[f64], _propulsion: &PropulsionSample) -> MassSample {
        let span = self.t_end_s - self.t_start_s;
        if t_s <= self.t_start_s || span <= 0.0 {
            return MassSample {
                inertia_rate_kg_m2_s: Matrix3::zeros(),
                ..self.start
            };
        }
        if t_s >= self.t_end_s {
            return MassSample {
                inertia_rate_kg_m2_s: Matrix3::zeros(),
                ..self.end
            };
        }
        let f = (t_s - self.t_start_s) / span;
        MassSample {
            mass_kg: self.start.mass_kg + f * (self.end.mass_kg - self.start.mass_kg),
            cg_body_m: self.start.cg_body_m + f * (self.end.cg_body_m - self.start.cg_body_m),
            inertia_kg_m2: self.start.inertia_kg_m2 + f * (self.end.inertia_kg_m2 - self.start.inertia_kg_m2),
            inertia_rate_kg_m2_s: (self.end.inertia_kg_m2 - self.start.inertia_kg_m2) / span,
        }
    }
}

/// What the aerodynamics model is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroInput {
    pub mach: f64,
    /// Unit vector of the air-relative velocity in body axes,
    /// (cos a cos b, sin b, sin a cos b); (1, 0, 0) when the angles are suppressed.
    pub airflow_body: Vector3<f64>,
    pub airspeed_m_s: f64,
    pub dynamic_pressure_pa: f64,
    pub density_kg_m3: f64,
    pub viscosity_pa_s: f64,
    pub altitude_m: f64,
    /// Body rates (p, q, r) used by the damping derivatives, rad/s.
    pub omega_body_rad_s: Vector3<f64>,
    /// CG relative to the nose tip, body axes, m (moments are taken about it).
    pub cg_body_m: Vector3<f64>,
    /// 0 with the motor off, 1 at full thrust (plume effect on base drag).
    pub thrust_fraction: f64,
}

impl AeroInput {
    /// Angle of attack alpha = atan2(w, u) of the air-relative velocity in body
    /// axes, rad (the paper's definition, Eq. 2). Computed on demand: table
    /// models of axisymmetric vehicles need only the airflow direction.
    #[inline]
    pub fn alpha_rad(&self) -> f64 {
        self.airflow_body.z.atan2(self.airflow_body.x)
    }

    /// Sideslip beta = asin(v / V), rad.
    #[inline]
    pub fn beta_rad(&self) -> f64 {
        self.airflow_body.y.clamp(-1.0, 1.0).asin()
    }
}

/// What the aerodynamics model returns.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AeroSample {
    /// Aerodynamic force, body axes, N.
    pub force_body_n: Vector3<f64>,
    /// Aerodynamic moment about the CG, body axes, N m.
    pub moment_body_n_m: Vector3<f64>,
    /// Coefficients (the paper's set) for output.
    pub cd: f64,
    pub cl: f64,
    pub cy: f64,
    /// Centre of pressure station aft of the nose tip, m, when the model knows it.
    pub cp_station_m: Option<f64>,
    /// True when a table lookup was clamped at its edge.
    pub out_of_table: bool,
}

/// Provides aerodynamic forces and moments.
pub trait AeroModel: Send + Sync {
    fn evaluate(&self, input: &AeroInput) -> AeroSample;
}

/// No aerodynamic force or moment (the descent under canopy, whose drag the
/// descent equations add themselves).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NoAero;

impl AeroModel for NoAero {
    fn evaluate(&self, _input: &AeroInput) -> AeroSample {
        AeroSample::default()
    }
}

/// Body-axis force from the paper's wind-axis coefficients (Eq. 2):
/// X = -CD cos(a) cos(b) - CY sin(b) cos(a) + CL sin(a), Y = -CD sin(b) + CY cos(b),
/// Z = -CD cos(b) sin(a) - CY sin(a) sin(b) - CL cos(a), times q S.
#[inline]
pub fn body_force_from_coefficients(q_s: f64, cd: f64, cl: f64, cy: f64, alpha: f64, beta: f64) -> Vector3<f64> {
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    q_s * Vector3::new(
        -cd * ca * cb - cy * sb * ca + cl * sa,
        -cd * sb + cy * cb,
        -cd * cb * sa - cy * sa * sb - cl * ca,
    )
}

/// Constant aerodynamic coefficients with linear lift and rate damping; moments
/// about the CG from a fixed centre of pressure. Enough for the NASA check
/// cases and for a first flight when no table exists.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantAero {
    pub reference_area_m2: f64,
    /// Reference lengths for roll, pitch and yaw moments, m (a rocket uses its
    /// diameter for all three; NASA's brick uses span, chord, span).
    pub reference_length_m: Vector3<f64>,
    pub cd: f64,
    /// Lift slope dCL/dalpha and side-force slope dCY/dbeta, per rad.
    pub cl_alpha_per_rad: f64,
    pub cy_beta_per_rad: f64,
    /// Centre of pressure station aft of the nose tip, m; the normal and side
    /// forces act there (None: they act at the CG).
    pub cp_station_m: Option<f64>,
    /// Damping derivatives Clp, Cmq, Cnr per rad (coefficients of p L / 2V).
    pub clp: f64,
    pub cmq: f64,
    pub cnr: f64,
}

impl ConstantAero {
    /// Only drag, no moments.
    pub fn drag_only(reference_area_m2: f64, cd: f64) -> Self {
        ConstantAero {
            reference_area_m2,
            reference_length_m: Vector3::new(1.0, 1.0, 1.0),
            cd,
            cl_alpha_per_rad: 0.0,
            cy_beta_per_rad: 0.0,
            cp_station_m: None,
            clp: 0.0,
            cmq: 0.0,
            cnr: 0.0,
        }
    }
}

/// Rate-damping moments about body axes: M_i = q S L_i C_i (w_i L_i / 2V),
/// written as (rho V S L_i^2 C_i w_i) / 4 so that it is finite (zero) at V = 0.
#[inline]
pub fn damping_moment(
    density_kg_m3: f64,
    airspeed_m_s: f64,
    area_m2: f64,
    length_m: &Vector3<f64>,
    derivs: &Vector3<f64>,
    omega: &Vector3<f64>,
) -> Vector3<f64> {
    let k = 0.25 * density_kg_m3 * airspeed_m_s * area_m2;
    Vector3::new(
        k * length_m.x * length_m.x * derivs.x * omega.x,
        k * length_m.y * length_m.y * derivs.y * omega.y,
        k * length_m.z * length_m.z * derivs.z * omega.z,
    )
}

/// Rate forces at the CG from the pitch- and yaw-rate derivatives (per unit
/// omega L / 2V): F_z = -q S CN_q (q L_pitch / 2V), F_y = q S CY_r (r L_yaw / 2V),
/// written as rho V S L C omega / 4 so that they are finite (zero) at V = 0.
/// With CN_q > 0 (lifting surfaces aft of the CG) a nose-up rate, which moves
/// the tail down through the air, raises the tail's incidence and pushes it up
/// (-z); a nose-right yaw rate swings the tail to port and it is pushed to
/// starboard (+y). Etkin & Reid, *Dynamics of Flight*, 1996, §5.9 (their
/// C_Zq = -CN_q, C_Yr = CY_r).
#[inline]
pub fn rate_force(
    density_kg_m3: f64,
    airspeed_m_s: f64,
    area_m2: f64,
    length_m: &Vector3<f64>,
    cn_q: f64,
    cy_r: f64,
    omega: &Vector3<f64>,
) -> Vector3<f64> {
    let k = 0.25 * density_kg_m3 * airspeed_m_s * area_m2;
    Vector3::new(0.0, k * length_m.z * cy_r * omega.z, -k * length_m.y * cn_q * omega.y)
}

impl AeroModel for ConstantAero {
    fn evaluate(&self, input: &AeroInput) -> AeroSample {
        let q_s = input.dynamic_pressure_pa * self.reference_area_m2;
        let (alpha, beta) = (input.alpha_rad(), input.beta_rad());
        let cl = self.cl_alpha_per_rad * alpha;
        // CY is positive to starboard; a positive sideslip (wind from starboard) pushes to port.
        let cy = -self.cy_beta_per_rad * beta;
        let force = body_force_from_coefficients(q_s, self.cd, cl, cy, alpha, beta);
        let mut moment = damping_moment(
            input.density_kg_m3,
            input.airspeed_m_s,
            self.reference_area_m2,
            &self.reference_length_m,
            &Vector3::new(self.clp, self.cmq, self.cnr),
            &input.omega_body_rad_s,
        );
        if let Some(cp) = self.cp_station_m {
            let arm = Vector3::new(-cp, 0.0, 0.0) - input.cg_body_m;
            moment += arm.cross(&force);
        }
        AeroSample {
            force_body_n: force,
            moment_body_n_m: moment,
            cd: self.cd,
            cl,
            cy,
            cp_station_m: self.cp_station_m,
            out_of_table: false,
        }
    }
}

/// What the propulsion model returns at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PropulsionSample {
    /// Thrust vector in body axes, N.
    pub thrust_body_n: Vector3<f64>,
    /// Point where the thrust acts (nozzle exit centre) relative to the nose tip, body axes, m.
    pub nozzle_exit_body_m: Vector3<f64>,
    /// Mass leaving through the nozzle, kg/s (>= 0).
    pub mass_flow_kg_s: f64,
    /// Propellant mass still on board, kg.
    pub propellant_mass_kg: f64,
    /// 0 (off) .. 1 (nominal thrust), for the aerodynamic plume coupling.
    pub thrust_fraction: f64,
    /// True while the motor burns.
    pub burning: bool,
    /// Where the propellant is, for a mass model that tracks it part by part
    /// (see [`PropellantState`]). `None`: the mass model derives it from
    /// `propellant_mass_kg` (a thrust-curve motor).
    pub propellant: Option<PropellantState>,
    /// A set of motors (a cluster, or motors lit at different times): what
    /// one thrust vector at one point cannot carry. `None` for one motor.
    pub cluster: Option<ClusterTerms>,
}

/// Most motors a stage's motor set may hold (the size of [`ClusterTerms`]'s arrays).
pub const MAX_SET_MOTORS: usize = 12;

/// The terms of a set of motors at different points: motor i at r_i (body
/// axes, from the nose tip) with thrust F_i and mass flow ṁ_i. With
/// `nozzle_exit_body_m` the flow-weighted centre r̄ = Σṁ_i r_i / Σṁ_i (the
/// motors' mean position while none flows) and d_i = r_i − r̄, the moment of
/// the thrusts about the CG c is exactly (r̄ − c) × ΣF_i +
/// `thrust_moment_about_exit_n_m`, and the jet damping moment
/// −Σṁ_i (r_i − c) × (ω × (r_i − c)) is exactly −ṁ (r̄ − c) × (ω × (r̄ − c))
/// − `jet_damping_spread_kg_m2_s` ω, because Σṁ_i d_i = 0 (the parallel-axis
/// split of the flow's second moment).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClusterTerms {
    /// Σ d_i × F_i, N m.
    pub thrust_moment_about_exit_n_m: Vector3<f64>,
    /// Σ ṁ_i (|d_i|² E − d_i d_iᵀ), kg m²/s.
    pub jet_damping_spread_kg_m2_s: Matrix3<f64>,
    /// Propellant left in each motor, kg (in the set's order; the rest 0).
    pub propellant_kg: [f64; MAX_SET_MOTORS],
    /// Mass flow of each motor, kg/s.
    pub mass_flow_kg_s: [f64; MAX_SET_MOTORS],
}

impl Default for ClusterTerms {
    fn default() -> Self {
        ClusterTerms {
            thrust_moment_about_exit_n_m: Vector3::zeros(),
            jet_damping_spread_kg_m2_s: Matrix3::zeros(),
            propellant_kg: [0.0; MAX_SET_MOTORS],
            mass_flow_kg_s: [0.0; MAX_SET_MOTORS],
        }
    }
}

/// The state of the propellant parts as the motor sees it: the interface
/// through which a motor model that integrates its own tank and grain (the
/// hybrid motor) drives the vehicle's oxidizer tank and fuel grain components
/// (`vehicle.components` with shape `oxidizer_tank` and `fuel_grain`; see
/// `vehicle::VehicleMass`). Geometry stays with the vehicle: the
/// motor reports only masses, the liquid density and the port radius, and
/// their time derivatives, from which the mass model gets mass, CG, inertia
/// and the inertia rate analytically.
///
/// - Oxidizer: the liquid is settled aft under thrust, the vapour fills the
///   rest of the tank. `oxidizer_liquid_kg` + `oxidizer_vapour_kg` is the
///   oxidizer on board; the rates are d/dt of each (negative while draining;
///   the vapour mass grows while liquid evaporates into the growing ullage).
/// - Fuel: the radius `port_radius_m` of the circular port of each of the
///   grain's segments (a grain of N ports is N equal segments, each with its
///   own port of radius r and outer radius R: see [`crate::propulsion::grain`]);
///   the mass model lumps the N segments on the axis, N ρ π (R² − r²) L.
///
/// A thrust-curve motor leaves [`PropulsionSample::propellant`] as `None` and
/// the mass model drains oxidizer and fuel in proportion to the impulse.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PropellantState {
    /// Liquid oxidizer in the tank, kg.
    pub oxidizer_liquid_kg: f64,
    /// Oxidizer vapour in the ullage, kg.
    pub oxidizer_vapour_kg: f64,
    /// Density of the liquid, kg/m^3 (sets the height of the liquid column).
    pub liquid_density_kg_m3: f64,
    /// Fuel grain port radius, m.
    pub port_radius_m: f64,
    /// d/dt of `oxidizer_liquid_kg`, kg/s.
    pub oxidizer_liquid_rate_kg_s: f64,
    /// d/dt of `oxidizer_vapour_kg`, kg/s.
    pub oxidizer_vapour_rate_kg_s: f64,
    /// d/dt of `liquid_density_kg_m3` (a cooling blowdown tank), kg/(m^3 s).
    pub liquid_density_rate_kg_m3_s: f64,
    /// d/dt of `port_radius_m` (the regression rate), m/s.
    pub port_radius_rate_m_s: f64,
}

/// Provides thrust; may integrate states of its own.
pub trait Propulsion: Send + Sync {
    /// Number of states this model integrates.
    fn state_count(&self) -> usize {
        0
    }
    /// Initial values of those states.
    fn initial_states(&self, _out: &mut [f64]) {}
    /// Thrust and mass flow at time `t_s`; writes the state derivatives into `d_states`.
    fn evaluate(&self, t_s: f64, states: &[f64], ambient_pressure_pa: f64, d_states: &mut [f64]) -> PropulsionSample;
    /// A model failure during `evaluate` (which cannot return an error: it then
    /// reports zero thrust and records the first failure here), for the flight
    /// loop to end the flight with.
    fn fault(&self) -> Option<String> {
        None
    }
}

/// No propulsion at all.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NoThrust;

impl Propulsion for NoThrust {
    fn evaluate(&self, _t_s: f64, _states: &[f64], _p_a: f64, _d: &mut [f64]) -> PropulsionSample {
        PropulsionSample::default()
    }
}
