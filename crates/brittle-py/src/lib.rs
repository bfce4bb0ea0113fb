//! `brittle._brittle`: the compiled half of the Python package `brittle`
//! (the other half, `python/brittle/__init__.py`, turns these results into
//! DataFrames and documents the API). Every call goes through the same
//! library functions as the command line: `Config::with_key` and
//! `Config::validate` for keys, `brittle::run::run` for a run folder,
//! `Plan::with_changes` and `brittle::sweep::sweep` for a sweep,
//! `brittle::analysis::analyze` for an analysis. The GIL is released while
//! the physics runs.
//!
//! Errors: a user's mistake is `ValueError` naming the key, a numerical
//! blow-up `brittle.BlowUp` (the CLI's exit status 3), another process
//! writing the same folder `brittle.Busy`, a file error `OSError`.

use brittle::analysis::EcEstimator;
use brittle::config::{Config, ConfigError};
use brittle::options::RunOptions;
use brittle::result::RunResult;
use brittle::run::{REPORT_EVERY, RunError};
use brittle::sim::Simulation;
use brittle::sweep::{Check, Outcome, Plan, PlanChanges};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::{PyBrokenPipeError, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::{Path, PathBuf};

create_exception!(
    _brittle,
    Error,
    PyRuntimeError,
    "The base of brittle's own errors (BlowUp, Busy); a bad argument is a ValueError, a file that cannot be written an OSError."
);
create_exception!(
    _brittle,
    BlowUp,
    Error,
    "The simulation blew up (a non-finite state, or more kinetic energy than E_0 allows): the command line's exit status 3."
);
create_exception!(
    _brittle,
    Busy,
    Error,
    "Another process is writing the same run folder now (its lock is held)."
);

/// A message of the library in Python's words: the command line's flags
/// (`--out`, `--energy-range`, …) become the keywords that carry them here
/// (`out`, `energy_range`), `--force` becomes `force=True`.
fn python_words(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(at) = rest.find("--") {
        let (before, flag) = rest.split_at(at);
        out.push_str(before);
        let name: String = flag[2..]
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '-')
            .collect();
        match name.as_str() {
            "" => out.push_str("--"),
            "force" => out.push_str("force=True"),
            _ => out.push_str(&name.replace('-', "_")),
        }
        rest = &flag[2 + name.len()..];
    }
    out.push_str(rest);
    out
}

fn usage(message: &str) -> PyErr {
    PyValueError::new_err(python_words(message))
}

fn config_error(e: ConfigError) -> PyErr {
    usage(&e.to_string())
}

/// Columns (a dict of equal-length arrays or lists) as the package's table:
/// `brittle._table`, a DataFrame with pandas, else a numpy structured array,
/// the kind `brittle.read_table` gives for a run folder's CSV files.
fn table<'py>(py: Python<'py>, columns: Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
    py.import("brittle")?.getattr("_table")?.call1((columns,))
}

fn run_error(e: RunError) -> PyErr {
    match e {
        RunError::Usage(e) => config_error(e),
        RunError::BlowUp(b) => BlowUp::new_err(b.to_string()),
        RunError::Busy(_) => Busy::new_err(python_words(&e.to_string())),
        RunError::Corrupt { .. } => PyValueError::new_err(e.to_string()),
        RunError::Io { .. } | RunError::Read { .. } => PyOSError::new_err(e.to_string()),
        RunError::Input(m) => usage(&m),
        RunError::RunsFailed { .. } => PyRuntimeError::new_err(e.to_string()),
        // The command line's closed stdout; nothing here prints to it.
        RunError::StdoutClosed => PyBrokenPipeError::new_err(e.to_string()),
    }
}

/// A whole-number argument `name` as an unsigned count: a negative one is a
/// `ValueError` naming it (pyo3's own conversion raises an OverflowError
/// that names nothing).
fn whole(name: &str, v: i64) -> PyResult<u64> {
    u64::try_from(v).map_err(|_| {
        usage(&format!(
            "invalid `{name}` = {v}: must be a whole number ≥ 0"
        ))
    })
}

/// A list of `what` from Python (a list, tuple or array), refused in the
/// user's words: a str (`radii="20"`) or a lone number is not a list (pyo3
/// alone says "Can't extract `str` to `Vec`"); a list whose items are not
/// `items`, as such.
fn list_of<T>(obj: &Bound<'_, PyAny>, what: &str, items: &str) -> PyResult<Vec<T>>
where
    for<'a, 'py> Vec<T>: FromPyObject<'a, 'py>,
{
    if obj.is_instance_of::<PyString>()
        || obj.is_instance_of::<PyFloat>()
        || obj.is_instance_of::<PyInt>()
    {
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "a list of {what}, not the {} {}",
            obj.get_type().name()?,
            obj.repr()?
        )));
    }
    obj.extract::<Vec<T>>()
        .map_err(|_| pyo3::exceptions::PyTypeError::new_err(format!("a list of {items}")))
}

/// A list of numbers (int or float), for `from_py_with`.
fn numbers(obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    list_of(obj, "numbers", "numbers (int or float)")
}

/// A list of whole numbers, for `from_py_with`.
fn whole_numbers(obj: &Bound<'_, PyAny>) -> PyResult<Vec<i64>> {
    list_of(obj, "whole numbers", "whole numbers")
}

/// `threads` as the command line allows it (1 to 1024), not a panic later.
fn check_threads(threads: usize) -> PyResult<()> {
    RunOptions {
        threads,
        ..RunOptions::default()
    }
    .validate()
    .map_err(config_error)
}

/// A Python value as the TOML value a config.toml would hold; `None` for
/// `None` (the key back to its default).
fn toml_value(key: &str, v: &Bound<'_, PyAny>) -> PyResult<Option<toml::Value>> {
    let bad = || {
        PyValueError::new_err(format!(
            "invalid `{key}` = {}: must be a number, a string, a bool, or a list or dict of them",
            v.repr().map_or_else(|_| "?".into(), |r| r.to_string())
        ))
    };
    Ok(Some(if v.is_none() {
        return Ok(None);
    } else if let Ok(b) = v.cast::<PyBool>() {
        toml::Value::Boolean(b.is_true())
    } else if v.is_instance_of::<PyInt>() {
        toml::Value::Integer(v.extract::<i64>().map_err(|_| bad())?)
    } else if v.is_instance_of::<PyFloat>() {
        toml::Value::Float(v.extract::<f64>()?)
    } else if let Ok(s) = v.cast::<PyString>() {
        toml::Value::String(s.extract::<String>()?)
    } else if v.hasattr("__index__")? {
        // numpy's integers (np.int64 …): an integer by `__index__`.
        toml::Value::Integer(v.extract::<i64>().map_err(|_| bad())?)
    } else if v.hasattr("__float__")? {
        // numpy's floats other than float64 (float32 …).
        toml::Value::Float(v.extract::<f64>().map_err(|_| bad())?)
    } else if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for item in v.try_iter()? {
            items.push(toml_value(key, &item?)?.ok_or_else(bad)?);
        }
        toml::Value::Array(items)
    } else if let Ok(d) = v.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, item) in d.iter() {
            let k: String = k.extract().map_err(|_| bad())?;
            if let Some(item) = toml_value(&k, &item)? {
                table.insert(k, item);
            }
        }
        toml::Value::Table(table)
    } else {
        return Err(bad());
    }))
}

/// `cfg` with `keys` set one by one, as `--set KEY=VALUE` does.
fn with_keys(mut cfg: Config, keys: Option<&Bound<'_, PyDict>>) -> PyResult<Config> {
    if let Some(keys) = keys {
        for (k, v) in keys.iter() {
            let k: String = k.extract()?;
            let value = toml_value(&k, &v)?;
            cfg = cfg.with_key(&k, value).map_err(|e| {
                PyValueError::new_err(format!(
                    "invalid `{k}` = {}: {}",
                    v.repr().map_or_else(|_| "?".into(), |r| r.to_string()),
                    brittle::config::plain_words(e.message())
                ))
            })?;
        }
    }
    Ok(cfg)
}

fn json_loads<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// A configuration of a run, checked exactly as the command line checks
/// `--config` and `--set`. `Config.keys()` lists every key with its unit
/// (cgs), default and meaning; `Config.help("radius")` says one.
#[pyclass(name = "Config", module = "brittle", frozen, eq)]
#[derive(Clone, PartialEq)]
struct PyConfig {
    inner: Config,
}

#[pymethods]
impl PyConfig {
    /// `Config(radius=30.0, energy=2e8, ...)`: the defaults with these keys
    /// (cgs units; the keys of config.toml, MODEL.md). A key or value the
    /// command line would refuse raises `ValueError` naming the key.
    #[new]
    #[pyo3(signature = (**keys))]
    fn new(keys: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let inner = with_keys(Config::default(), keys)?;
        inner.validate().map_err(config_error)?;
        Ok(PyConfig { inner })
    }

    /// A configuration from TOML text (a config.toml). Text that does not
    /// name `integrator` or `bonded_overlap` takes today's defaults (Verlet,
    /// the bed) with a `UserWarning` (a run made before the switches was
    /// Gear's, or the clip's, as `brittle run --config` notes); with
    /// `written`, the text is a run folder's or checkpoint's, and no key
    /// there means its choice then (Gear, the clip), silently.
    #[staticmethod]
    #[pyo3(signature = (text, written = false))]
    fn from_toml(py: Python<'_>, text: &str, written: bool) -> PyResult<Self> {
        let read = if written {
            Config::from_written_toml(text)
        } else {
            Config::from_toml(text)
        };
        let inner =
            read.map_err(|e| PyValueError::new_err(brittle::config::plain_words(&e.to_string())))?;
        inner.validate().map_err(config_error)?;
        let missing = brittle::config::undated_keys(text);
        if let Some(note) = brittle::config::dated_keys_note(&missing, |k, v| format!("{k}={v}"))
            && !written
        {
            let warning = py.get_type::<pyo3::exceptions::PyUserWarning>();
            let note = std::ffi::CString::new(format!("this configuration: {note}"))
                .expect("a note without NUL");
            PyErr::warn(py, &warning, &note, 1)?;
        }
        Ok(PyConfig { inner })
    }

    /// Every key of a configuration, in the README's order: a dict from the
    /// key to its `unit` (cgs; empty for a word or a count), `default` and
    /// `meaning`, as README.md's table gives them.
    #[staticmethod]
    fn keys<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        for d in brittle::keys::key_docs() {
            let row = PyDict::new(py);
            row.set_item("unit", d.unit)?;
            row.set_item("default", d.default)?;
            row.set_item("meaning", d.meaning)?;
            out.set_item(d.key, row)?;
        }
        Ok(out)
    }

    /// One key's unit, default and meaning as a line of text; an unknown key
    /// raises `ValueError` naming it.
    #[staticmethod]
    fn help(key: &str) -> PyResult<String> {
        brittle::keys::key_docs()
            .into_iter()
            .find(|d| d.key == key)
            .map(|d| {
                let unit = if d.unit.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", d.unit)
                };
                format!("{}{unit}, default {}: {}", d.key, d.default, d.meaning)
            })
            .ok_or_else(|| {
                PyValueError::new_err(format!("invalid key `{key}`: must be one of Config.keys()"))
            })
    }

    /// A copy with these keys changed (`None`: back to the default).
    #[pyo3(signature = (**keys))]
    fn replace(&self, keys: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let inner = with_keys(self.inner.clone(), keys)?;
        inner.validate().map_err(config_error)?;
        Ok(PyConfig { inner })
    }

    /// The resolved configuration as a config.toml.
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// Every key and its value; the optional keys left unset (`duration`,
    /// `impact_speed`, `width`, `time_step_safety`, a disc's `specimen`, …)
    /// are `None`, each key's default.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text =
            serde_json::to_string(&self.inner).map_err(|e| PyValueError::new_err(e.to_string()))?;
        let d = json_loads(py, &text)?;
        // The keys a configuration leaves unwritten when unset (`duration`,
        // `width`, a disc's `specimen`, …): every key the README documents
        // is listed, these as None.
        for doc in brittle::keys::key_docs() {
            if !d.contains(&doc.key)? {
                d.set_item(&doc.key, py.None())?;
            }
        }
        Ok(d)
    }

    /// Pickled as its config.toml (for multiprocessing): `Config.from_toml`
    /// gives it back, equal.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let from_toml = py.get_type::<PyConfig>().getattr("from_toml")?;
        Ok((from_toml, (self.inner.to_toml(),)))
    }

    fn __getitem__<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        let d = self.to_dict(py)?;
        d.get_item(key)
    }

    fn __repr__(&self) -> String {
        let d = Config::default();
        let changed: Vec<String> = toml::Table::try_from(&self.inner)
            .expect("a Config always serialises")
            .into_iter()
            .filter(|(k, v)| {
                toml::Table::try_from(&d)
                    .ok()
                    .and_then(|t| t.get(k).cloned())
                    .as_ref()
                    != Some(v)
            })
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        format!("Config({})", changed.join(", "))
    }
}

/// Run `config` to its end and write its folder to `out` (as `brittle run
/// --out OUT`); the summary as JSON text.
#[pyfunction]
#[pyo3(signature = (config, out, force = false, threads = 1, lean = false, vtk = false, checkpoint_every = None))]
#[allow(clippy::too_many_arguments)] // the keywords of `brittle.run`
fn run(
    py: Python<'_>,
    config: &PyConfig,
    out: PathBuf,
    force: bool,
    threads: i64,
    lean: bool,
    vtk: bool,
    checkpoint_every: Option<f64>,
) -> PyResult<String> {
    let threads = whole("threads", threads)? as usize;
    let opts = RunOptions {
        threads,
        lean,
        vtk,
        checkpoint_every,
        ..RunOptions::default()
    };
    let cfg = config.inner.clone();
    let summary = py
        .detach(|| brittle::run::run(&cfg, &opts, &out, force, &mut |_| {}))
        .map_err(run_error)?;
    serde_json::to_string(&summary).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// A simulation stepped from Python.
#[pyclass(name = "Simulation", module = "brittle")]
struct PySimulation {
    sim: Simulation,
    /// Wall-clock seconds spent in `step` (the summary's `wall_seconds`).
    wall_seconds: f64,
}

fn array1<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

#[pymethods]
impl PySimulation {
    /// Build the disc, its beams and its loading (`threads`: workers of the
    /// step; the results are the same bits for any number).
    #[new]
    #[pyo3(signature = (config, threads = 1))]
    fn new(py: Python<'_>, config: &PyConfig, threads: i64) -> PyResult<Self> {
        let threads = whole("threads", threads)? as usize;
        check_threads(threads)?;
        let cfg = config.inner.clone();
        let mut sim = py.detach(|| Simulation::new(&cfg)).map_err(config_error)?;
        sim.set_threads(threads);
        Ok(PySimulation {
            sim,
            wall_seconds: 0.0,
        })
    }

    /// Take `n` steps (fewer if the run ends: the stop rule of MODEL §1.10,
    /// or `duration`; `to_end`: until then); the GIL is released meanwhile.
    /// The state is checked for a blow-up every 500 steps and at the end,
    /// as `brittle run` does (`BlowUp`).
    /// Returns the steps taken.
    #[pyo3(signature = (n = 1, to_end = false))]
    fn step(&mut self, py: Python<'_>, n: i64, to_end: bool) -> PyResult<u64> {
        let n = whole("n", n)?;
        let mut taken = 0;
        // In pieces that end where `brittle run` checks the state (every
        // REPORT_EVERY steps), taking the GIL back between them for Ctrl-C.
        while (to_end || taken < n) && !self.sim.finished() {
            let sim = &mut self.sim;
            let start = std::time::Instant::now();
            let piece = py
                .detach(|| {
                    sim.in_pool(|sim| {
                        let mut k = 0;
                        loop {
                            sim.step();
                            k += 1;
                            // As `brittle run`: every REPORT_EVERY steps, and at the end.
                            let due = sim.steps().is_multiple_of(REPORT_EVERY) || sim.finished();
                            if due {
                                sim.check_health()?;
                            }
                            if due || (!to_end && taken + k == n) {
                                return Ok(k);
                            }
                        }
                    })
                })
                .map_err(|e: brittle::sim::BlowUp| BlowUp::new_err(e.to_string()))?;
            taken += piece;
            self.wall_seconds += start.elapsed().as_secs_f64();
            py.check_signals()?;
        }
        Ok(taken)
    }

    /// Write the run folder of the simulation as it is now to `out`, as
    /// `brittle run --out` does at a run's end (summary.json, fragments.csv,
    /// polygons.csv, beams.csv, the crack picture and paths; only the lean
    /// files with `lean`): refused if `out` exists unless `force`, written
    /// under a temporary name and renamed. Returns the folder read back, a
    /// `brittle.Run`.
    #[pyo3(signature = (out, force = false, lean = false))]
    fn write<'py>(
        &self,
        py: Python<'py>,
        out: PathBuf,
        force: bool,
        lean: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let opts = RunOptions {
            lean,
            ..RunOptions::default()
        };
        let (sim, wall) = (&self.sim, self.wall_seconds);
        py.detach(|| brittle::run::write_simulation(sim, &opts, &out, force, wall))
            .map_err(run_error)?;
        py.import("brittle")?.getattr("Run")?.call1((out,))
    }

    /// The summary of the simulation as it is now, as summary.json holds it
    /// (a dict), without writing a folder: its fragments, cracks and crack
    /// paths found as `write` finds them.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (sim, wall) = (&self.sim, self.wall_seconds);
        let found = py.detach(|| RunResult::of(sim, &RunOptions::default(), 0, wall));
        let text = serde_json::to_string(&found.summary)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        py.import("json")?.call_method1("loads", (text,))
    }

    fn __repr__(&self) -> String {
        let s = &self.sim;
        format!(
            "Simulation(R = {} cm, E_0 = {:e} erg, {} polygons, {} of {} beams broken, t = {:.4e} s after {} steps{})",
            s.cfg().radius,
            s.loading().energy,
            s.n_polygons(),
            s.breaks().len(),
            s.beams().len(),
            s.time(),
            s.steps(),
            if s.finished() { ", finished" } else { "" }
        )
    }

    /// What `brittle run` warns of before it starts (a time step above the
    /// safe one, …), one line each.
    fn warnings(&self) -> Vec<String> {
        self.sim.warnings()
    }

    /// Whether the run is over (its stop rule or `duration`).
    #[getter]
    fn finished(&self) -> bool {
        self.sim.finished()
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.sim.time()
    }

    /// Steps taken.
    #[getter]
    fn steps(&self) -> u64 {
        self.sim.steps()
    }

    /// The time step Δt (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.sim.time_step()
    }

    /// E_0, the energy the loading gave (erg).
    #[getter]
    fn initial_energy(&self) -> f64 {
        self.sim.initial_energy()
    }

    /// The energy put in so far (erg): E_0, plus a platen test's work.
    #[getter]
    fn input_energy(&self) -> f64 {
        self.sim.input_energy()
    }

    /// Number of polygons.
    #[getter]
    fn n_polygons(&self) -> usize {
        self.sim.n_polygons()
    }

    /// Number of beams (intact or broken).
    #[getter]
    fn n_beams(&self) -> usize {
        self.sim.beams().len()
    }

    /// Polygon masses (g), shape (n,).
    fn masses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.sim.bodies().mass.clone())
    }

    /// Centre x, y (cm) and rotation φ (rad) of every polygon, shape (n, 3):
    /// a copy of the state now.
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let n = self.sim.n_polygons();
        Ok(array1(py, self.sim.gear().r[0].clone())
            .reshape([n, 3])?
            .into_any())
    }

    /// v_x, v_y (cm/s) and ω (rad/s) of every polygon, shape (n, 3): a copy.
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let n = self.sim.n_polygons();
        Ok(array1(py, self.sim.gear().r[1].clone())
            .reshape([n, 3])?
            .into_any())
    }

    /// Give every polygon a new velocity (`v`: shape (n, 3), v_x, v_y cm/s
    /// and ω rad/s), as a loading of your own would: E_0 grows by the change
    /// of kinetic energy, so `energy_balance()["error"]` stays near 0; the
    /// higher Gear derivatives are reset, as at a start.
    fn set_velocities(&mut self, v: Vec<Vec<f64>>) -> PyResult<()> {
        if v.iter().any(|row| row.len() != 3) {
            return Err(PyValueError::new_err(
                "invalid `velocities`: must have shape (n, 3): v_x, v_y (cm/s), ω (rad/s) per polygon",
            ));
        }
        let flat: Vec<f64> = v.into_iter().flatten().collect();
        self.sim.set_velocities(&flat).map_err(config_error)
    }

    /// The polygons i, j of every beam, shape (m, 2).
    fn beam_ends<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let b = self.sim.beams();
        let ends: Vec<u64> = (0..b.len())
            .flat_map(|k| [b.i[k] as u64, b.j[k] as u64])
            .collect();
        Ok(PyArray1::from_vec(py, ends)
            .reshape([b.len(), 2])?
            .into_any())
    }

    /// Whether each beam is broken, shape (m,).
    fn broken<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_vec(py, self.sim.beams().intact.iter().map(|&i| !i).collect())
    }

    /// The break log, in order of breaking, as a table (`brittle.read_table`'s
    /// kind: a DataFrame with pandas, else a numpy structured array): `beam`
    /// (id, uint64), `time` (s), `strain` (1), `theta` (the end angle of
    /// larger magnitude, rad), `mode` (`"stretching"` or `"bending"`) and
    /// `energy` (the beam's elastic energy released, erg), as beams.csv's
    /// `*_break` columns hold them.
    fn breaks<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let b = self.sim.breaks();
        let d = PyDict::new(py);
        let col = |f: &dyn Fn(&brittle::sim::BreakEvent) -> f64| -> Vec<f64> {
            b.iter().map(f).collect()
        };
        d.set_item(
            "beam",
            PyArray1::from_vec(py, b.iter().map(|e| e.beam as u64).collect()),
        )?;
        d.set_item("time", array1(py, col(&|e| e.time)))?;
        d.set_item("strain", array1(py, col(&|e| e.strain)))?;
        d.set_item("theta", array1(py, col(&|e| e.theta)))?;
        let mode = |e: &brittle::sim::BreakEvent| match e.mode {
            brittle::beam::BreakMode::Stretching => "stretching",
            brittle::beam::BreakMode::Bending => "bending",
        };
        d.set_item("mode", b.iter().map(mode).collect::<Vec<_>>())?;
        d.set_item("energy", array1(py, col(&|e| e.energy)))?;
        table(py, d)
    }

    /// The fragments now (connected components of intact beams), as a table
    /// of `Run.fragments`'s kind (a DataFrame with pandas, else a numpy
    /// structured array) with fragments.csv's columns: `id`, `n_polygons`,
    /// `mass` g, `x`, `y` cm, `vx`, `vy` cm/s, `kinetic_energy`,
    /// `internal_kinetic_energy` erg; `disc`, 0 or 1, for a collision.
    fn fragments<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (frags, _) = self.sim.fragments();
        let d = PyDict::new(py);
        let col = |f: &dyn Fn(&brittle::fragments::Fragment) -> f64| -> Vec<f64> {
            frags.iter().map(f).collect()
        };
        d.set_item(
            "id",
            PyArray1::from_vec(py, (0..frags.len() as u64).collect()),
        )?;
        d.set_item(
            "n_polygons",
            PyArray1::from_vec(py, frags.iter().map(|f| f.polygons.len() as u64).collect()),
        )?;
        d.set_item("mass", array1(py, col(&|f| f.mass)))?;
        d.set_item("x", array1(py, col(&|f| f.x.x)))?;
        d.set_item("y", array1(py, col(&|f| f.x.y)))?;
        d.set_item("vx", array1(py, col(&|f| f.v.x)))?;
        d.set_item("vy", array1(py, col(&|f| f.v.y)))?;
        d.set_item("kinetic_energy", array1(py, col(&|f| f.kinetic_energy)))?;
        d.set_item(
            "internal_kinetic_energy",
            array1(py, col(&|f| f.internal_kinetic_energy)),
        )?;
        // A collision's fragments.csv has `disc` (0 or 1): so does this.
        if let Some(split) = self.sim.loading().parameters.second_disc_from {
            let disc: Vec<u8> = frags
                .iter()
                .map(|f| u8::from(f.polygons[0] >= split))
                .collect();
            d.set_item("disc", PyArray1::from_vec(py, disc))?;
        }
        table(py, d)
    }

    /// The fragment (its `id` in `fragments()`) of every polygon now
    /// (uint64, n), as polygons.csv's `fragment` column.
    fn fragment_of<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        let (_, of) = self.sim.fragments();
        PyArray1::from_vec(py, of.iter().map(|&k| k as u64).collect())
    }

    /// The energy balance now (erg): kinetic (and its rotational part), beam
    /// and contact elastic, cracking E_d, damping (with its friction part),
    /// and `error`, their sum minus E_0.
    fn energy_balance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let e = self.sim.energy_balance();
        let d = PyDict::new(py);
        for (k, v) in [
            ("kinetic", e.kinetic),
            ("kinetic_rotational", e.kinetic_rotational),
            ("beam_elastic", e.beam_elastic),
            ("contact_elastic", e.contact_elastic),
            ("cracking", e.cracking),
            ("damping", e.damping),
            ("friction", e.friction),
            ("error", e.error),
            ("initial", self.sim.initial_energy()),
        ] {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// Seconds of wall time per stage of the steps taken (predict,
    /// neighbours, beams, contacts, gather, correct, breaks, ledger).
    fn stage_seconds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = serde_json::to_string(&self.sim.stage_seconds())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        json_loads(py, &text)
    }
}

/// `brittle sweep` (see `brittle.sweep`): the outcome of every run as
/// (name, outcome, error or None), or with `status` the state of the
/// folder per radius.
#[pyfunction]
#[pyo3(signature = (out, *, preset = None, plan = None, config = None, set = None, radii = vec![], energies = vec![], energy_range = None, speeds = vec![], strain_rates = vec![], seeds = None, seed_list = vec![], scale_energy_with_mass = false, reference_radius = None, jobs = None, threads = 1, lean = false, checkpoint_every = None, allow_mixed_builds = false, status = false, progress = false, locate = false, locate_width = None, locate_max_runs = None, locate_estimator = None))]
#[allow(clippy::too_many_arguments)] // the flags of `brittle sweep`
fn sweep<'py>(
    py: Python<'py>,
    out: PathBuf,
    preset: Option<String>,
    plan: Option<PathBuf>,
    config: Option<PyConfig>,
    set: Option<&Bound<'py, PyDict>>,
    #[pyo3(from_py_with = numbers)] radii: Vec<f64>,
    #[pyo3(from_py_with = numbers)] energies: Vec<f64>,
    energy_range: Option<String>,
    #[pyo3(from_py_with = numbers)] speeds: Vec<f64>,
    #[pyo3(from_py_with = numbers)] strain_rates: Vec<f64>,
    seeds: Option<i64>,
    #[pyo3(from_py_with = whole_numbers)] seed_list: Vec<i64>,
    scale_energy_with_mass: bool,
    reference_radius: Option<f64>,
    jobs: Option<i64>,
    threads: i64,
    lean: bool,
    checkpoint_every: Option<f64>,
    allow_mixed_builds: bool,
    status: bool,
    progress: bool,
    locate: bool,
    locate_width: Option<f64>,
    locate_max_runs: Option<i64>,
    locate_estimator: Option<String>,
) -> PyResult<Bound<'py, PyList>> {
    let locate_estimator = locate_estimator
        .map(|e| estimator("locate_estimator", &e))
        .transpose()?;
    let locate_max_runs = locate_max_runs
        .map(|n| whole("locate_max_runs", n))
        .transpose()?
        .map(|n| n as usize);
    let seeds = seeds.map(|n| whole("seeds", n)).transpose()?;
    let seed_list = seed_list
        .into_iter()
        .map(|n| whole("seed_list", n))
        .collect::<PyResult<Vec<u64>>>()?;
    let jobs = jobs
        .map(|n| whole("jobs", n))
        .transpose()?
        .map(|n| n as usize);
    let threads = whole("threads", threads)? as usize;
    let usage = |m: String| usage(&m);
    let mut p = Plan::from_source(plan.as_deref(), preset.as_deref()).map_err(run_error)?;
    if let Some(c) = config {
        p.config = c.inner;
    }
    p.config = with_keys(p.config, set)?;
    let p = p
        .with_changes(&PlanChanges {
            radii,
            energies,
            energy_range,
            speeds,
            strain_rates,
            seed_count: seeds,
            seeds: seed_list,
            scale_energy_with_mass,
            reference_radius,
            locate,
            locate_width,
            locate_max_runs,
            locate_estimator,
        })
        .map_err(run_error)?;
    let workers =
        jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if workers == 0 {
        return Err(usage("invalid `jobs` = 0: must be at least 1".into()));
    }
    check_threads(threads)?;
    let run_opts = RunOptions {
        threads,
        lean,
        checkpoint_every,
        ..RunOptions::default()
    };
    run_opts.validate().map_err(config_error)?;
    for w in p.cut_short_warnings() {
        eprintln!("warning: {w}");
    }
    let report = |job: &brittle::sweep::Job, outcome: &Outcome, done: usize, total: usize| {
        if progress {
            eprintln!("[{done}/{total}] {} {}", job.name(), outcome_name(outcome));
        }
    };
    if let Some(locate) = &p.locate {
        if status {
            return locate_status(py, &p, locate, &out);
        }
        let located = py
            .detach(|| {
                brittle::sweep::locate_sweep(
                    &p,
                    &out,
                    workers,
                    &run_opts,
                    None,
                    allow_mixed_builds,
                    &report,
                    &|_| {},
                )
            })
            .map_err(run_error)?;
        return outcome_list(py, located.outcomes.iter().map(|(j, o)| (j, o)));
    }
    let job_list = p.jobs();
    if status {
        return sweep_status(py, &job_list, &out);
    }
    let outcomes = py
        .detach(|| {
            brittle::sweep::sweep(
                &p,
                &job_list,
                &out,
                workers,
                &run_opts,
                allow_mixed_builds,
                &report,
            )
        })
        .map_err(run_error)?;
    outcome_list(py, job_list.iter().zip(&outcomes))
}

/// `sweep(status=True)` of a locate sweep: each radius's location (its
/// dict as `brittle sweep --locate --status` reads it) with the names of
/// the runs it will run next (`pending`).
fn locate_status<'py>(
    py: Python<'py>,
    p: &Plan,
    locate: &brittle::sweep::locate::Locate,
    out: &std::path::Path,
) -> PyResult<Bound<'py, PyList>> {
    let result = PyList::empty(py);
    for l in brittle::sweep::locate::locations(p, locate, out) {
        let d = json_loads(py, &serde_json::to_string(&l).expect("serialises"))?;
        let pending: Vec<String> = l.pending.iter().map(|j| j.name()).collect();
        d.set_item("pending", pending)?;
        result.append(d)?;
    }
    Ok(result)
}

/// `sweep(status=True)`: per radius, the runs planned and finished, their
/// wall time and the estimate of what is left (s), the damaged folders.
fn sweep_status<'py>(
    py: Python<'py>,
    jobs: &[brittle::sweep::Job],
    out: &std::path::Path,
) -> PyResult<Bound<'py, PyList>> {
    let result = PyList::empty(py);
    for s in brittle::sweep::status(jobs, out, Check::Whole) {
        let d = PyDict::new(py);
        d.set_item("radius", s.radius)?;
        d.set_item("planned", s.planned)?;
        d.set_item("finished", s.finished)?;
        d.set_item("wall_seconds", s.wall_seconds)?;
        d.set_item("seconds_left", s.seconds_left)?;
        d.set_item("damaged", s.damaged)?;
        result.append(d)?;
    }
    Ok(result)
}

/// A sweep's outcomes as `(name, outcome, error or None)` tuples.
fn outcome_list<'py, 'a>(
    py: Python<'py>,
    outcomes: impl Iterator<Item = (&'a brittle::sweep::Job, &'a Outcome)>,
) -> PyResult<Bound<'py, PyList>> {
    let result = PyList::empty(py);
    for (job, o) in outcomes {
        let error = match o {
            Outcome::Failed(e) => Some(e.to_string()),
            _ => None,
        };
        result.append((job.name(), outcome_name(o), error))?;
    }
    Ok(result)
}

fn outcome_name(o: &Outcome) -> &'static str {
    match o {
        Outcome::Ran => "ran",
        Outcome::Resumed(_) => "resumed",
        Outcome::Redone(_) => "redone",
        Outcome::Skipped => "already finished",
        Outcome::Busy => "running in another process",
        Outcome::Failed(RunError::BlowUp(_)) => "blew up",
        Outcome::Failed(_) => "failed",
    }
}

/// An estimator of E_c by its name, for the keyword `key`.
fn estimator(key: &str, name: &str) -> PyResult<EcEstimator> {
    match name {
        "parabola" => Ok(EcEstimator::Parabola),
        "top-centre" => Ok(EcEstimator::TopCentre),
        "fit" => Ok(EcEstimator::Fit),
        _ => Err(PyValueError::new_err(format!(
            "invalid `{key}` = {name}: must be \"parabola\", \"top-centre\" or \"fit\""
        ))),
    }
}

/// `brittle analyze DIR [--observed-at K] [--radii R,...] [--bootstrap
/// seeds|runs]`: writes DIR/analysis/ (or DIR/analysis-at-K/, each with
/// `-R10-R20` for a choice of radii and `-by-runs` for `bootstrap = "runs"`)
/// and returns the path of its summary.json.
#[pyfunction]
#[pyo3(signature = (dir, ec = "parabola", observed_at = None, radii = None, bootstrap = "seeds"))]
fn analyze(
    py: Python<'_>,
    dir: PathBuf,
    ec: &str,
    observed_at: Option<f64>,
    radii: Option<Vec<f64>>,
    bootstrap: &str,
) -> PyResult<PathBuf> {
    let resampling = match bootstrap {
        "seeds" => brittle::analysis::Resampling::Seeds,
        "runs" => brittle::analysis::Resampling::Runs,
        _ => {
            return Err(PyValueError::new_err(format!(
                "invalid `bootstrap` = {bootstrap}: must be \"seeds\" or \"runs\""
            )));
        }
    };
    let opts = brittle::analysis::AnalyzeOptions {
        ec_from: estimator("ec", ec)?,
        observed_at,
        radii: radii.unwrap_or_default(),
        resampling,
    };
    let d: &Path = &dir;
    let (_, out) = py
        .detach(|| brittle::analysis::analyze(d, &opts))
        .map_err(run_error)?;
    Ok(out.join("summary.json"))
}

/// `brittle material`: the lattice of `config` as an elastic material over
/// seeds 1..=`seeds` (material.json's content as a dict); with `strengths`,
/// also the three platen tests' strengths (`brittle material --strengths`,
/// its `strengths` list).
#[pyfunction]
#[pyo3(signature = (config, seeds = 10, strengths = false))]
fn material<'py>(
    py: Python<'py>,
    config: &PyConfig,
    seeds: u64,
    strengths: bool,
) -> PyResult<Bound<'py, PyAny>> {
    if seeds == 0 {
        return Err(PyValueError::new_err(
            "invalid `seeds` = 0: must be at least 1 seed",
        ));
    }
    let list: Vec<u64> = (1..=seeds).collect();
    let cfg = config.inner.clone();
    let (m, measured) = py
        .detach(|| -> Result<_, RunError> {
            let m = brittle::material::measure(&cfg, &list)?;
            let tests: &[brittle::material::StrengthTest] = if strengths {
                &brittle::material::StrengthTest::ALL
            } else {
                &[]
            };
            let measured = tests
                .iter()
                .map(|&t| brittle::material::strength(&cfg, &list, t, &|| {}))
                .collect::<Result<Vec<_>, _>>()?;
            Ok((m, measured))
        })
        .map_err(run_error)?;
    let mut value = serde_json::to_value(&m).map_err(|e| PyValueError::new_err(e.to_string()))?;
    if strengths {
        value["strengths"] =
            serde_json::to_value(&measured).map_err(|e| PyValueError::new_err(e.to_string()))?;
    }
    py.import("json")?
        .call_method1("loads", (value.to_string(),))
}

/// The compiled module.
#[pymodule]
fn _brittle(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyConfig>()?;
    m.add_class::<PySimulation>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(analyze, m)?)?;
    m.add_function(wrap_pyfunction!(material, m)?)?;
    m.add("Error", m.py().get_type::<Error>())?;
    m.add("BlowUp", m.py().get_type::<BlowUp>())?;
    m.add("Busy", m.py().get_type::<Busy>())?;
    m.add("VERSION", brittle::VERSION)?;
    Ok(())
}
