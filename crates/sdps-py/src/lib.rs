//! PyO3 glue: thin wrappers around sdps-core for the Python package `sdps`.
//! No physics lives here; errors of the core become the exceptions of
//! `sdps.errors` (all `sdps.SdpsError`): invalid input -> `sdps.InputError`
//! (a `ValueError`), unreadable or malformed files -> `sdps.FileFormatError`
//! (a `ValueError`), a simulation that could not finish -> `sdps.SimulationError`
//! (a `RuntimeError`). Each carries `key`, `value`, `expected`, `path` and `line`
//! where the core knows them.

use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pyo3::PyTypeInfo;
use sdps_core::aero::{mach_points, AeroGeometry, MachPoint, Reference};
use sdps_core::env::earth::{ecef_to_ned, EarthShape, Geodetic};
use sdps_core::env::{Gravity, GravityModel, LaunchDayOffsets, StandardAtmosphere};
use sdps_core::montecarlo::{self, Column, Plan};

use sdps_core::build;
use sdps_core::case::Case;
use sdps_core::flight::history::{self, Phase};
use sdps_core::flight::{EndReason, FlightSetup};
use sdps_core::SdpsError;

/// The exception classes, defined in Python (`python/sdps/errors.py`).
mod errors {
    pyo3::import_exception!(sdps.errors, SdpsError);
    pyo3::import_exception!(sdps.errors, InputError);
    pyo3::import_exception!(sdps.errors, FileFormatError);
    pyo3::import_exception!(sdps.errors, SimulationError);
}
use errors::{FileFormatError, InputError, SimulationError};

/// What an exception of `sdps.errors` carries besides its message.
#[derive(Default)]
struct Details {
    key: Option<String>,
    value: Option<String>,
    expected: Option<String>,
    path: Option<String>,
    line: Option<usize>,
}

impl Details {
    /// Everything the core error knows.
    fn of(e: &SdpsError) -> Self {
        let mut details = Details {
            key: e.key(),
            line: e.line(),
            ..Details::default()
        };
        match e {
            SdpsError::InvalidValue { value, expected, .. } => {
                details.value = Some(value.clone());
                details.expected = Some(expected.clone());
            }
            SdpsError::File { path, .. } => details.path = Some(path.display().to_string()),
            SdpsError::Config(_) | SdpsError::Simulation(_) => {}
        }
        details
    }

    /// An invalid argument: its name, its value and what was expected.
    fn invalid(key: &str, value: impl ToString, expected: &str) -> Self {
        Details {
            key: Some(key.to_string()),
            value: Some(value.to_string()),
            expected: Some(expected.to_string()),
            ..Details::default()
        }
    }
}

/// An exception of class `T` (one of `sdps.errors`) with `message` and `details`.
fn new_err<T: PyTypeInfo>(message: String, details: Details) -> PyErr {
    Python::with_gil(|py| {
        let make = || -> PyResult<PyErr> {
            let kwargs = PyDict::new(py);
            kwargs.set_item("key", details.key)?;
            kwargs.set_item("value", details.value)?;
            kwargs.set_item("expected", details.expected)?;
            kwargs.set_item("path", details.path)?;
            kwargs.set_item("line", details.line)?;
            let exc = T::type_object(py).call((message,), Some(&kwargs))?;
            Ok(PyErr::from_value(exc))
        };
        make().unwrap_or_else(|e| e)
    })
}

/// The Python exception for a core error, with `details`.
fn raise(e: SdpsError, details: Details) -> PyErr {
    let message = e.to_string();
    match e {
        SdpsError::InvalidValue { .. } | SdpsError::Config(_) => new_err::<InputError>(message, details),
        SdpsError::File { .. } => new_err::<FileFormatError>(message, details),
        SdpsError::Simulation(_) => new_err::<SimulationError>(message, details),
    }
}

/// Maps a core error to the matching Python exception.
pub fn to_py_err(e: SdpsError) -> PyErr {
    let details = Details::of(&e);
    raise(e, details)
}

fn element_error(arg: &str, index: usize, n: usize, e: SdpsError) -> PyErr {
    // Name the argument (and the element, for arrays) the user passed.
    let mut details = Details::of(&e);
    let element = |text: &str| {
        if n > 1 {
            text.replacen(arg, &format!("{arg}[{index}]"), 1)
        } else {
            text.to_string()
        }
    };
    details.key = details.key.as_deref().map(element);
    new_err::<InputError>(element(&e.to_string()), details)
}

/// A 1-D array of floats returned to Python.
type Array1<'py> = Bound<'py, PyArray1<f64>>;
/// A 2-D array of floats (rows x columns) returned to Python.
type Array2<'py> = Bound<'py, PyArray2<f64>>;

/// US Standard Atmosphere 1976 at geometric altitudes (m MSL); returns a dict of arrays.
#[pyfunction]
#[pyo3(signature = (altitude_m, temperature_offset_k=0.0, sea_level_pressure_pa=None))]
fn atmosphere<'py>(
    py: Python<'py>,
    altitude_m: PyReadonlyArray1<'py, f64>,
    temperature_offset_k: f64,
    sea_level_pressure_pa: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let atm = StandardAtmosphere::with_offsets(&LaunchDayOffsets {
        temperature_offset_k,
        sea_level_pressure_pa,
    })
    .map_err(to_py_err)?;
    let z = altitude_m.as_slice()?;
    let n = z.len();
    let (mut t, mut p, mut rho, mut a, mut mu) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for (i, &zi) in z.iter().enumerate() {
        let s = atm.at(zi).map_err(|e| element_error("altitude_m", i, n, e))?;
        t.push(s.temperature_k);
        p.push(s.pressure_pa);
        rho.push(s.density_kg_m3);
        a.push(s.speed_of_sound_m_s);
        mu.push(s.viscosity_pa_s);
    }
    let d = PyDict::new(py);
    d.set_item("temperature_k", t.into_pyarray(py))?;
    d.set_item("pressure_pa", p.into_pyarray(py))?;
    d.set_item("density_kg_m3", rho.into_pyarray(py))?;
    d.set_item("speed_of_sound_m_s", a.into_pyarray(py))?;
    d.set_item("viscosity_pa_s", mu.into_pyarray(py))?;
    Ok(d)
}

fn checked_geodetic(lat: f64, lon: f64, alt: f64, i: usize, n: usize) -> PyResult<Geodetic> {
    Geodetic::checked(lat, lon, alt).map_err(|e| {
        let arg = match &e {
            SdpsError::InvalidValue { field, .. } => field.clone(),
            _ => String::new(),
        };
        element_error(&arg, i, n, e)
    })
}

/// Gravity at geodetic latitudes (deg) and altitudes (m): (magnitude, NED vectors N x 3).
/// The model's effective (plumb-line) gravity: gravitation plus the centrifugal term.
#[pyfunction]
#[pyo3(signature = (latitude_deg, altitude_m, model="normal", longitude_deg=None))]
fn gravity<'py>(
    py: Python<'py>,
    latitude_deg: PyReadonlyArray1<'py, f64>,
    altitude_m: PyReadonlyArray1<'py, f64>,
    model: &str,
    longitude_deg: Option<PyReadonlyArray1<'py, f64>>,
) -> PyResult<(Array1<'py>, Array2<'py>)> {
    let model = GravityModel::from_name(model).ok_or_else(|| {
        let expected = "one of 'normal', 'j2', 'spherical', 'constant'";
        new_err::<InputError>(
            format!("model = '{model}': expected {expected}"),
            Details::invalid("model", model, expected),
        )
    })?;
    let grav = Gravity::wgs84(model);
    let lat = latitude_deg.as_slice()?;
    let alt = altitude_m.as_slice()?;
    let lon_owned;
    let lon = match &longitude_deg {
        Some(l) => l.as_slice()?,
        None => {
            lon_owned = vec![0.0; lat.len()];
            &lon_owned
        }
    };
    if lat.len() != alt.len() || lon.len() != lat.len() {
        return Err(InputError::new_err(format!(
            "latitude_deg, altitude_m (and longitude_deg) must have the same length: got {}, {}, {}",
            lat.len(),
            alt.len(),
            lon.len()
        )));
    }
    let n = lat.len();
    let mut mag = Vec::with_capacity(n);
    let mut ned = Vec::with_capacity(3 * n);
    for i in 0..n {
        let geo = checked_geodetic(lat[i], lon[i], alt[i], i, n)?;
        let r = EarthShape::Wgs84.to_ecef(&geo);
        let g = ecef_to_ned(geo.latitude_deg, geo.longitude_deg) * grav.effective_ecef(&r, &geo);
        mag.push(g.norm());
        ned.extend_from_slice(&[g.x, g.y, g.z]);
    }
    let ned = numpy::ndarray::Array2::from_shape_vec((n, 3), ned).expect("shape n x 3");
    Ok((mag.into_pyarray(py), ned.into_pyarray(py)))
}

/// WGS 84 geodetic (deg, deg, m) to ECEF (N x 3, m).
#[pyfunction]
fn geodetic_to_ecef<'py>(
    py: Python<'py>,
    latitude_deg: PyReadonlyArray1<'py, f64>,
    longitude_deg: PyReadonlyArray1<'py, f64>,
    altitude_m: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (lat, lon, alt) = (
        latitude_deg.as_slice()?,
        longitude_deg.as_slice()?,
        altitude_m.as_slice()?,
    );
    if lat.len() != lon.len() || lat.len() != alt.len() {
        return Err(InputError::new_err(
            "latitude_deg, longitude_deg and altitude_m must have the same length",
        ));
    }
    let n = lat.len();
    let mut out = Vec::with_capacity(3 * n);
    for i in 0..n {
        let r = EarthShape::Wgs84.to_ecef(&checked_geodetic(lat[i], lon[i], alt[i], i, n)?);
        out.extend_from_slice(&[r.x, r.y, r.z]);
    }
    let out = numpy::ndarray::Array2::from_shape_vec((n, 3), out).expect("shape n x 3");
    Ok(out.into_pyarray(py))
}

/// ECEF (m) to WGS 84 geodetic: (latitude_deg, longitude_deg, altitude_m) arrays.
#[pyfunction]
fn ecef_to_geodetic<'py>(
    py: Python<'py>,
    x_m: PyReadonlyArray1<'py, f64>,
    y_m: PyReadonlyArray1<'py, f64>,
    z_m: PyReadonlyArray1<'py, f64>,
) -> PyResult<(Array1<'py>, Array1<'py>, Array1<'py>)> {
    let (x, y, z) = (x_m.as_slice()?, y_m.as_slice()?, z_m.as_slice()?);
    if x.len() != y.len() || x.len() != z.len() {
        return Err(InputError::new_err("x_m, y_m and z_m must have the same length"));
    }
    let n = x.len();
    let (mut lat, mut lon, mut alt) = (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
    for i in 0..n {
        for (name, v) in [("x_m", x[i]), ("y_m", y[i]), ("z_m", z[i])] {
            if !v.is_finite() {
                let field = if n > 1 {
                    format!("{name}[{i}]")
                } else {
                    name.to_string()
                };
                let expected = "a finite ECEF coordinate in m";
                return Err(new_err::<InputError>(
                    format!("{field} = {v}: expected {expected}"),
                    Details::invalid(&field, v, expected),
                ));
            }
        }
        let g = EarthShape::Wgs84.to_geodetic(&nalgebra::Vector3::new(x[i], y[i], z[i]));
        lat.push(g.latitude_deg);
        lon.push(g.longitude_deg);
        alt.push(g.altitude_m);
    }
    Ok((lat.into_pyarray(py), lon.into_pyarray(py), alt.into_pyarray(py)))
}

/// A checked case, ready to fly.
#[pyclass(name = "Case", module = "sdps._core", frozen)]
struct PyCase {
    inner: Case,
}

#[pymethods]
impl PyCase {
    /// The case's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The case as JSON (the same schema as the TOML file).
    fn to_json(&self) -> String {
        serde_json::to_string_pretty(&self.inner).expect("a case serialises")
    }

    /// The folder that relative file paths of the case refer to.
    #[getter]
    fn base_dir(&self) -> String {
        self.inner.base_dir.display().to_string()
    }

    fn __repr__(&self) -> String {
        format!("Case({:?})", self.inner.name)
    }
}

/// Reads and checks a case file (TOML, or JSON by extension).
#[pyfunction]
fn load_case_file(path: &str) -> PyResult<PyCase> {
    let inner = Case::from_path(std::path::Path::new(path)).map_err(|e| {
        // A mistake in the case names the case file.
        let mut details = Details::of(&e);
        details.path.get_or_insert_with(|| path.to_string());
        raise(e, details)
    })?;
    Ok(PyCase { inner })
}

/// Parses and checks a case given as JSON text; `base_dir` resolves relative paths.
#[pyfunction]
fn load_case_json(text: &str, base_dir: &str) -> PyResult<PyCase> {
    let inner = Case::from_json_str(text, std::path::Path::new(base_dir)).map_err(to_py_err)?;
    Ok(PyCase { inner })
}

/// The JSON Schema of the case file.
#[pyfunction]
fn case_schema() -> String {
    Case::json_schema()
}

/// Flies a case. Returns a dict: `columns` (names, in order), `history` (a
/// float array of columns x rows, each column contiguous, owning the Rust
/// buffer), `summary` and `events` (JSON text), `end_reason`, `phases`
/// (names by code), `failed`, and `bodies`: a staged flight's dropped stages,
/// each a dict of the same keys.
#[pyfunction]
#[pyo3(signature = (case, record=true))]
fn simulate<'py>(py: Python<'py>, case: &PyCase, record: bool) -> PyResult<Bound<'py, PyDict>> {
    let flight = if case.inner.stages.is_empty() {
        let setup = FlightSetup::from_case(&case.inner).map_err(to_py_err)?;
        py.allow_threads(|| setup.run(record))
    } else {
        let staged = sdps_core::build::stages::staged_setup(&case.inner).map_err(to_py_err)?;
        py.allow_threads(|| staged.run(record))
    };
    flight_dict(py, flight)
}

fn flight_dict(py: Python<'_>, flight: sdps_core::flight::Flight) -> PyResult<Bound<'_, PyDict>> {
    let sdps_core::flight::Flight {
        history,
        events,
        summary,
        end_reason,
        bodies,
        ..
    } = flight;
    let d = PyDict::new(py);
    d.set_item("columns", history::COLUMNS.to_vec())?;
    // The columns, laid end to end once, move into one numpy array (columns x
    // rows, each column contiguous) that owns the buffer: no per-row work.
    let (buffer, rows) = history.into_buffer();
    let columns = numpy::ndarray::Array2::from_shape_vec((history::WIDTH, rows), buffer).expect("columns x rows");
    d.set_item("history", columns.into_pyarray(py))?;
    d.set_item("summary", serde_json::to_string(&summary).expect("summary serialises"))?;
    d.set_item("events", serde_json::to_string(&events).expect("events serialise"))?;
    d.set_item("end_reason", end_reason.describe())?;
    d.set_item(
        "phases",
        [Phase::Rail, Phase::Powered, Phase::Coast, Phase::UnderCanopy]
            .map(Phase::name)
            .to_vec(),
    )?;
    d.set_item("failed", matches!(end_reason, EndReason::Failed(_)))?;
    let bodies = bodies
        .into_iter()
        .map(|b| flight_dict(py, b))
        .collect::<PyResult<Vec<_>>>()?;
    d.set_item("bodies", bodies)?;
    Ok(d)
}

/// A checked Monte Carlo or sweep plan on a case (see `sdps.montecarlo`).
#[pyclass(name = "Plan", module = "sdps._core", frozen)]
struct PyPlan {
    inner: Plan,
}

#[pymethods]
impl PyPlan {
    /// Number of samples.
    #[getter]
    fn samples(&self) -> u64 {
        self.inner.samples()
    }

    /// The key paths set per sample.
    #[getter]
    fn input_names(&self) -> Vec<String> {
        self.inner.input_names()
    }

    /// Flies the samples `indices` on `threads` threads (0: one per core), with the
    /// GIL released. Returns (column names, dict name -> numpy array or list of str).
    #[pyo3(signature = (indices, threads=0))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        indices: Vec<u64>,
        threads: usize,
    ) -> PyResult<(Vec<String>, Bound<'py, PyDict>)> {
        let results = py
            .allow_threads(|| self.inner.run(&indices, threads))
            .map_err(to_py_err)?;
        let cols = montecarlo::table(&self.inner, &results);
        let d = PyDict::new(py);
        let mut names = Vec::with_capacity(cols.len());
        for (name, col) in cols {
            match col {
                Column::F64(v) => d.set_item(&name, v.into_pyarray(py))?,
                Column::I64(v) => d.set_item(&name, v.into_pyarray(py))?,
                Column::Bool(v) => d.set_item(&name, v.into_pyarray(py))?,
                Column::Str(v) => d.set_item(&name, v)?,
            }
            names.push(name);
        }
        Ok((names, d))
    }
}

/// A Monte Carlo plan from the case's `[montecarlo]` section; `samples` and
/// `seed` override it. Every key path and distribution is checked here.
#[pyfunction]
#[pyo3(signature = (case, samples=None, seed=None))]
fn monte_carlo_plan(case: &PyCase, samples: Option<u64>, seed: Option<u64>) -> PyResult<PyPlan> {
    let inner = Plan::monte_carlo(&case.inner, samples, seed).map_err(to_py_err)?;
    Ok(PyPlan { inner })
}

/// A sweep plan: `sets_json` is a JSON list of [key, [values...]] (the product is flown).
#[pyfunction]
fn sweep_plan(case: &PyCase, sets_json: &str) -> PyResult<PyPlan> {
    let sets: Vec<(String, Vec<serde_json::Value>)> = serde_json::from_str(sets_json)
        .map_err(|e| InputError::new_err(format!("sweep sets: expected [[key, [values]]...]: {e}")))?;
    let inner = Plan::sweep(&case.inner, &sets).map_err(to_py_err)?;
    Ok(PyPlan { inner })
}

/// The vehicle's mass budget as JSON text: each component's mass and CG, the
/// totals at ignition and at burnout (mass, CG, inertia about the CG, static
/// margin) and the side-view outline of every component.
#[pyfunction]
fn vehicle_report(case: &PyCase) -> PyResult<String> {
    let report = sdps_core::reports::vehicle_report::vehicle_report(&case.inner).map_err(to_py_err)?;
    Ok(serde_json::to_string(&report).expect("a report serialises"))
}

/// One column of the per-Mach estimate: its name and how to read it off a point.
type PointColumn = (&'static str, fn(&MachPoint) -> f64);

/// The columns of the per-Mach estimate, in order.
const POINT_COLUMNS: [PointColumn; 17] = [
    ("mach", |p| p.mach),
    ("cd_power_off", |p| p.drag.power_off()),
    ("cd_power_on", |p| p.drag.power_on()),
    ("cd_friction", |p| p.drag.friction),
    ("cd_nose_pressure", |p| p.drag.nose_pressure),
    ("cd_transition_pressure", |p| p.drag.transition_pressure),
    ("cd_fin_pressure", |p| p.drag.fin_pressure),
    ("cd_base_power_off", |p| p.drag.base_power_off),
    ("cd_protuberance", |p| p.drag.protuberance),
    ("cd_overridden", |p| p.drag.overridden),
    ("cn_alpha_per_rad", |p| p.cn_alpha_per_rad),
    ("cn_alpha_fins_per_rad", |p| p.cn_alpha_fins_per_rad),
    ("cp_station_m", |p| p.cp_station_m),
    ("clp", |p| p.clp),
    ("cmq", |p| p.cmq),
    ("cn_q", |p| p.cn_q),
    ("cl_forcing", |p| p.cl_forcing),
];

/// Each component's share at each Mach number: `name`, `mach`, `cd_power_off`,
/// `cn_alpha_per_rad` (long format, one row per component and Mach number).
fn shares_dict<'py>(py: Python<'py>, points: &[MachPoint]) -> PyResult<Bound<'py, PyDict>> {
    let rows: Vec<(&MachPoint, &sdps_core::aero::estimate::ComponentShare)> = points
        .iter()
        .flat_map(|p| p.components.iter().map(move |c| (p, c)))
        .collect();
    let d = PyDict::new(py);
    d.set_item(
        "name",
        rows.iter().map(|(_, c)| c.name.clone()).collect::<Vec<String>>(),
    )?;
    d.set_item(
        "mach",
        rows.iter().map(|(p, _)| p.mach).collect::<Vec<f64>>().into_pyarray(py),
    )?;
    d.set_item(
        "cd_power_off",
        rows.iter()
            .map(|(_, c)| c.cd_power_off)
            .collect::<Vec<f64>>()
            .into_pyarray(py),
    )?;
    d.set_item(
        "cn_alpha_per_rad",
        rows.iter()
            .map(|(_, c)| c.cn_alpha_per_rad)
            .collect::<Vec<f64>>()
            .into_pyarray(py),
    )?;
    Ok(d)
}

/// Per-Mach estimate as a dict of arrays.
fn points_dict<'py>(py: Python<'py>, points: &[MachPoint]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, f) in POINT_COLUMNS {
        d.set_item(name, points.iter().map(f).collect::<Vec<f64>>().into_pyarray(py))?;
    }
    Ok(d)
}

/// The aerodynamics estimated from a case's components (or `[aerodynamics.geometry]`):
/// a dict with `table_csv` (the table in the sdps format), `points` (per-Mach arrays at
/// zero incidence), `components` (each component's share), `damping_reference_m` (the
/// station the table's rate derivatives are about) and `notes`.
#[pyfunction]
fn estimate_aero<'py>(py: Python<'py>, case: &PyCase) -> PyResult<Bound<'py, PyDict>> {
    let est = build::estimated_aerodynamics(&case.inner).map_err(to_py_err)?;
    let reference_m = build::dry_cg_station_m(&case.inner).map_err(to_py_err)?;
    let d = PyDict::new(py);
    let comments = vec![
        format!(
            "Aerodynamics of '{}' estimated from aerodynamics.geometry by sdps aero",
            case.inner.name
        ),
        "Barrowman / Niskanen (2009) component build-up; see docs/models/aerodynamics.md".to_string(),
        format!(
            "reference area {} m^2; Reynolds number at {} m",
            build::reference_area_m2(&case.inner),
            case.inner.aerodynamics.estimate_altitude_m
        ),
        format!(
            "cmq, cnr, cn_q, cy_r about the dry CG at {reference_m} m: fly this table with \
             [aerodynamics] damping_reference_m = {reference_m}"
        ),
    ];
    d.set_item("table_csv", est.table.to_csv_string(&comments))?;
    d.set_item("points", points_dict(py, &est.points)?)?;
    d.set_item("components", shares_dict(py, &est.points)?)?;
    d.set_item("damping_reference_m", reference_m)?;
    d.set_item("notes", est.table.notes.clone())?;
    Ok(d)
}

/// The per-Mach estimate of a geometry given as JSON (the `[aerodynamics.geometry]` schema).
#[pyfunction]
#[pyo3(signature = (geometry_json, reference_area_m2, reference_diameter_m, cg_station_m, mach, altitude_m=0.0))]
fn estimate_aero_geometry<'py>(
    py: Python<'py>,
    geometry_json: &str,
    reference_area_m2: f64,
    reference_diameter_m: f64,
    cg_station_m: f64,
    mach: Vec<f64>,
    altitude_m: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let geometry: AeroGeometry =
        serde_json::from_str(geometry_json).map_err(|e| InputError::new_err(format!("aerodynamics geometry: {e}")))?;
    let reference = Reference {
        area_m2: reference_area_m2,
        diameter_m: reference_diameter_m,
        cg_station_m,
    };
    let points = mach_points(&geometry, &reference, &mach, altitude_m).map_err(to_py_err)?;
    points_dict(py, &points)
}

/// Static fire of a case's motor at `ambient_pressure_pa` (default: the
/// atmosphere at the launch elevation). Returns a dict: `columns`, `data`
/// (rows x columns), `summary` and `events` (JSON text), `eng` and `rse`
/// (the thrust curve as file text), `warnings` (list), `kind`.
#[pyfunction]
#[pyo3(signature = (case, ambient_pressure_pa=None))]
fn static_fire<'py>(py: Python<'py>, case: &PyCase, ambient_pressure_pa: Option<f64>) -> PyResult<Bound<'py, PyDict>> {
    use sdps_core::reports::static_fire;
    let fire = py
        .allow_threads(|| static_fire::fire_case(&case.inner, ambient_pressure_pa))
        .map_err(to_py_err)?;
    let rows = fire.rows.len();
    let width = static_fire::COLUMNS.len();
    let flat: Vec<f64> = fire.rows.iter().flat_map(|r| r.iter().copied()).collect();
    let data = numpy::ndarray::Array2::from_shape_vec((rows, width), flat).expect("rows x width");
    let d = PyDict::new(py);
    d.set_item("columns", static_fire::COLUMNS.to_vec())?;
    d.set_item("data", data.into_pyarray(py))?;
    d.set_item(
        "summary",
        serde_json::to_string(&fire.summary).expect("summary serialises"),
    )?;
    let events: Vec<_> = fire
        .events
        .iter()
        .map(|(n, t)| serde_json::json!({"name": n, "time_s": t}))
        .collect();
    d.set_item("events", serde_json::to_string(&events).expect("events serialise"))?;
    d.set_item("eng", fire.curve.to_eng())?;
    d.set_item("rse", fire.curve.to_rse())?;
    d.set_item("warnings", fire.warnings)?;
    d.set_item(
        "kind",
        serde_json::to_value(case.inner.motor.kind)
            .ok()
            .and_then(|v| v.as_str().map(String::from)),
    )?;
    Ok(d)
}

/// The motors of a thrust-curve file (.eng, .rse or CSV) as the core reads
/// them: a list of dicts with `name`, `manufacturer`, `diameter_m`,
/// `length_m`, `delays`, `total_mass_kg`, `propellant_mass_kg`,
/// `end_time_s` (the last point), `burn_time_s`, `total_impulse_ns`,
/// `peak_thrust_n` and `points` (time s, thrust N).
#[pyfunction]
fn curve_file<'py>(py: Python<'py>, path: &str) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let curves = sdps_core::propulsion::curve::load_file(std::path::Path::new(path)).map_err(to_py_err)?;
    curves
        .iter()
        .map(|c| {
            let d = PyDict::new(py);
            d.set_item("name", &c.name)?;
            d.set_item("manufacturer", &c.manufacturer)?;
            d.set_item("diameter_m", c.diameter_m)?;
            d.set_item("length_m", c.length_m)?;
            d.set_item("delays", &c.delays)?;
            d.set_item("total_mass_kg", c.total_mass_kg)?;
            d.set_item("propellant_mass_kg", c.propellant_mass_kg)?;
            d.set_item("end_time_s", c.end_time_s())?;
            d.set_item("burn_time_s", c.burn_time_s())?;
            d.set_item("total_impulse_ns", c.total_impulse_ns())?;
            d.set_item("peak_thrust_n", c.peak_thrust_n())?;
            d.set_item("points", c.points())?;
            Ok(d)
        })
        .collect()
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyCase>()?;
    m.add_function(wrap_pyfunction!(load_case_file, m)?)?;
    m.add_function(wrap_pyfunction!(load_case_json, m)?)?;
    m.add_function(wrap_pyfunction!(case_schema, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_class::<PyPlan>()?;
    m.add_function(wrap_pyfunction!(monte_carlo_plan, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_plan, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_report, m)?)?;
    m.add_function(wrap_pyfunction!(estimate_aero, m)?)?;
    m.add_function(wrap_pyfunction!(estimate_aero_geometry, m)?)?;
    m.add_function(wrap_pyfunction!(static_fire, m)?)?;
    m.add_function(wrap_pyfunction!(curve_file, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("SdpsError", m.py().get_type::<errors::SdpsError>())?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("FileFormatError", m.py().get_type::<FileFormatError>())?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add_function(wrap_pyfunction!(atmosphere, m)?)?;
    m.add_function(wrap_pyfunction!(gravity, m)?)?;
    m.add_function(wrap_pyfunction!(geodetic_to_ecef, m)?)?;
    m.add_function(wrap_pyfunction!(ecef_to_geodetic, m)?)?;
    Ok(())
}
