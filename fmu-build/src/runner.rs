//! Loads a packaged FMU's shared library and drives it through the FMI 2.0 C API
//! like a co-simulation master: the check that what we ship actually runs.
use std::ffi::{CString, c_char, c_int, c_void};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::{Duration, Instant};

use eelswimmer::fmu::variables;
use fmi_importer::fmi2::{self, FMI2_CO_SIMULATION, FMI2_FALSE, FMI2_TRUE, Library, fmi2Status};

use crate::archive::{SO_ENTRY, read_entry};

type Component = fmi2::fmi2Component;

/// Prints FMU log messages to stderr (the logger shim of `fmi_importer`).
extern "C" fn print_log(
    _env: *mut c_void,
    instance: *const c_char,
    status: fmi2Status,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the FMU passes NUL-terminated strings that live for the call.
    let text = |p: *const c_char| unsafe { fmi2::text(p) };
    // The message is a printf format string: "%%" stands for "%".
    eprintln!(
        "[{} {} status {status:?}] {}",
        text(instance),
        text(category),
        text(message).replace("%%", "%")
    );
}

/// A temporary directory removed on drop.
pub(crate) struct TempDir(PathBuf);

impl TempDir {
    pub(crate) fn path(&self) -> &Path {
        &self.0
    }

    pub(crate) fn new() -> std::io::Result<Self> {
        static COUNTER: AtomicU32 = AtomicU32::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("eelswimmer-fmu-{}-{n}", std::process::id()));
        std::fs::create_dir_all(&dir)?;
        Ok(TempDir(dir))
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A loaded FMU: the extracted library, kept alive as long as its functions are used.
pub struct LoadedFmu {
    api: Library,
    resource_uri: CString,
    _dir: TempDir,
}

impl LoadedFmu {
    /// Extracts `binaries/linux64/EelSwimmer.so` of an .fmu into a temporary
    /// directory and loads it.
    pub fn open(fmu: &[u8]) -> Result<Self, String> {
        let so = read_entry(fmu, SO_ENTRY).map_err(|e| format!("{SO_ENTRY}: {e}"))?;
        let dir = TempDir::new().map_err(|e| format!("temporary directory: {e}"))?;
        let so_path = dir.0.join("EelSwimmer.so");
        std::fs::write(&so_path, so).map_err(|e| format!("{}: {e}", so_path.display()))?;
        // SAFETY: loading runs the library's initialisers; ours is the Rust cdylib
        // we just built, whose only initialisers are the Rust runtime's, and whose
        // symbols are generated from the table `Library` is generated from.
        let api = unsafe { Library::load(&so_path) }?;
        let resource_uri = CString::new(format!("file://{}/resources", dir.0.display()))
            .map_err(|e| e.to_string())?;
        Ok(LoadedFmu {
            api,
            resource_uri,
            _dir: dir,
        })
    }
}

/// What the default experiment ends with.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    pub stop_time: f64,
    pub steps: u64,
    pub head_x: f64,
    pub head_y: f64,
    /// cycle.mean_speed / body.length, body lengths per second.
    pub mean_speed_body_lengths: f64,
    pub mean_speed: f64,
    pub efficiency: f64,
    pub strouhal: f64,
    pub cycles: i64,
    pub wall_time: Duration,
}

fn variable(name: &str) -> &'static variables::Variable {
    variables::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{name} is a row of the variable table"))
}

fn check(status: fmi2Status, call: &str) -> Result<(), String> {
    if status == fmi2Status::fmi2OK {
        Ok(())
    } else {
        Err(format!("{call} returned status {status:?}"))
    }
}

/// Runs `fmu` from `start` to `stop` with communication points `start + k * step`
/// (computed, not accumulated, as fmpy does), default parameters and inputs.
pub fn run_experiment(
    fmu: &LoadedFmu,
    start: f64,
    stop: f64,
    step: f64,
) -> Result<Summary, String> {
    let wall = Instant::now();
    let result = with_instance(fmu, |api, c| drive(api, c, start, stop, step));
    result.map(|mut s| {
        s.wall_time = wall.elapsed();
        s
    })
}

/// Instantiates `fmu` (co-simulation, our callbacks), hands the instance to `body`
/// and frees it afterwards, whatever `body` returned.
fn with_instance<T>(
    fmu: &LoadedFmu,
    body: impl FnOnce(&Library, Component) -> Result<T, String>,
) -> Result<T, String> {
    let api = &fmu.api;
    let name = c"EelSwimmer";
    let guid = CString::new(variables::guid()).expect("the GUID has no NUL");
    let callbacks = fmi2::callbacks(Some(print_log), std::ptr::null_mut());
    // SAFETY: every pointer is a NUL-terminated string or the callbacks struct, all
    // alive until fmi2FreeInstance below (the FMU may keep the callbacks that long).
    let c = unsafe {
        (api.fmi2Instantiate)(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            fmu.resource_uri.as_ptr(),
            &callbacks,
            FMI2_FALSE,
            FMI2_FALSE,
        )
    };
    if c.is_null() {
        return Err("fmi2Instantiate returned NULL".to_owned());
    }
    let result = body(api, c);
    // SAFETY: `c` came from fmi2Instantiate and is freed exactly once.
    unsafe { (api.fmi2FreeInstance)(c) };
    result
}

/// An experiment whose outputs are recorded: the reference results of
/// fmi-ls-ref (`crate::evidence`) are made, and checked, with it.
pub struct Recording<'a> {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    /// The Real inputs (value reference, value) to set at time t: before
    /// initialisation for the start time, then before each step from t.
    pub inputs: &'a dyn Fn(f64) -> Vec<(u32, f64)>,
    /// The recorded outputs, Real or Integer.
    pub outputs: &'a [&'static variables::Variable],
    /// A row is recorded at the start and after every `every`-th step.
    pub every: u64,
}

/// Runs a [`Recording`]: rows of time then the outputs, in the order given.
pub fn record(fmu: &LoadedFmu, plan: &Recording) -> Result<Vec<Vec<f64>>, String> {
    with_instance(fmu, |api, c| drive_recording(api, c, plan))
}

/// A loaded FMU that runs a [`Recording`]: through FMI 2.0 ([`LoadedFmu`]) or
/// FMI 3.0 ([`crate::runner3::LoadedFmu3`]).
pub trait Recorder {
    fn record(&self, plan: &Recording) -> Result<Vec<Vec<f64>>, String>;
}

impl Recorder for LoadedFmu {
    fn record(&self, plan: &Recording) -> Result<Vec<Vec<f64>>, String> {
        record(self, plan)
    }
}

impl Recording<'_> {
    /// The recording's schedule after initialisation, the same through every FMI
    /// version: a row at the start, then for each communication step from t the inputs
    /// of t (the start's were set before initialisation) and the step to the next
    /// point, with a row after every `every`-th step and after the last.
    pub(crate) fn after_initialisation(
        &self,
        mut set_inputs: impl FnMut(&[(u32, f64)]) -> Result<(), String>,
        mut step: impl FnMut(f64, f64) -> Result<(), String>,
        mut sample: impl FnMut(f64) -> Result<Vec<f64>, String>,
    ) -> Result<Vec<Vec<f64>>, String> {
        let mut rows = vec![sample(self.start)?];
        let n = ((self.stop - self.start) / self.step).round() as u64;
        for k in 0..n {
            let t = self.start + k as f64 * self.step;
            let next = (self.start + (k + 1) as f64 * self.step).min(self.stop);
            if k > 0 {
                set_inputs(&(self.inputs)(t))?;
            }
            step(t, next - t)?;
            if (k + 1) % self.every == 0 || k + 1 == n {
                rows.push(sample(next)?);
            }
        }
        Ok(rows)
    }
}

fn drive_recording(api: &Library, c: Component, plan: &Recording) -> Result<Vec<Vec<f64>>, String> {
    set_reals(api, c, &(plan.inputs)(plan.start))?;
    initialise(api, c, plan.start, plan.stop)?;
    let rows = plan.after_initialisation(
        |inputs| set_reals(api, c, inputs),
        |t, h| {
            // SAFETY: `c` is a live instance from fmi2Instantiate.
            check(
                unsafe { (api.fmi2DoStep)(c, t, h, FMI2_TRUE) },
                &format!("fmi2DoStep at t = {t}"),
            )
        },
        |t| sample(api, c, t, plan.outputs),
    )?;
    // SAFETY: `c` is a live instance from fmi2Instantiate.
    check(unsafe { (api.fmi2Terminate)(c) }, "fmi2Terminate")?;
    Ok(rows)
}

fn set_reals(api: &Library, c: Component, values: &[(u32, f64)]) -> Result<(), String> {
    if values.is_empty() {
        return Ok(());
    }
    let (vrs, reals): (Vec<u32>, Vec<f64>) = values.iter().copied().unzip();
    // SAFETY: `c` is a live instance; both arrays hold `vrs.len()` elements.
    check(
        unsafe { (api.fmi2SetReal)(c, vrs.as_ptr(), vrs.len(), reals.as_ptr()) },
        "fmi2SetReal",
    )
}

fn initialise(api: &Library, c: Component, start: f64, stop: f64) -> Result<(), String> {
    // SAFETY (all three calls): `c` is a live instance from fmi2Instantiate.
    unsafe {
        check(
            (api.fmi2SetupExperiment)(c, FMI2_FALSE, 0.0, start, FMI2_TRUE, stop),
            "fmi2SetupExperiment",
        )?;
        check(
            (api.fmi2EnterInitializationMode)(c),
            "fmi2EnterInitializationMode",
        )?;
        check(
            (api.fmi2ExitInitializationMode)(c),
            "fmi2ExitInitializationMode",
        )
    }
}

/// Time `t`, then the value of each output (integers as f64, exact).
fn sample(
    api: &Library,
    c: Component,
    t: f64,
    outputs: &[&'static variables::Variable],
) -> Result<Vec<f64>, String> {
    let mut row = Vec::with_capacity(outputs.len() + 1);
    row.push(t);
    for v in outputs {
        let vr = [v.value_reference];
        // SAFETY: `c` is a live instance; one value reference, one value.
        let status = unsafe {
            match v.var_type {
                variables::VarType::Integer => {
                    let mut x: c_int = 0;
                    let s = (api.fmi2GetInteger)(c, vr.as_ptr(), 1, &mut x);
                    row.push(x.into());
                    s
                }
                _ => {
                    let mut x = 0.0;
                    let s = (api.fmi2GetReal)(c, vr.as_ptr(), 1, &mut x);
                    row.push(x);
                    s
                }
            }
        };
        check(status, &format!("reading {}", v.name))?;
    }
    Ok(row)
}

fn drive(api: &Library, c: Component, start: f64, stop: f64, step: f64) -> Result<Summary, String> {
    let names = [
        "head.x",
        "head.y",
        "cycle.mean_speed",
        "cycle.efficiency",
        "cycle.strouhal",
        "body.length",
        "cycle.count",
    ];
    let outputs: Vec<&'static variables::Variable> = names.iter().map(|n| variable(n)).collect();
    let plan = Recording {
        start,
        stop,
        step,
        inputs: &|_| Vec::new(),
        outputs: &outputs,
        every: u64::MAX,
    };
    let rows = drive_recording(api, c, &plan)?;
    let last = rows.last().expect("the start row at least");
    let value = |name: &str| last[1 + names.iter().position(|n| *n == name).expect("named above")];
    Ok(Summary {
        stop_time: stop,
        steps: ((stop - start) / step).round() as u64,
        head_x: value("head.x"),
        head_y: value("head.y"),
        mean_speed: value("cycle.mean_speed"),
        mean_speed_body_lengths: value("cycle.mean_speed") / value("body.length"),
        efficiency: value("cycle.efficiency"),
        strouhal: value("cycle.strouhal"),
        cycles: value("cycle.count") as i64,
        wall_time: Duration::ZERO,
    })
}

/// The .fmu at `path`, loaded.
pub fn open_file(path: &Path) -> Result<LoadedFmu, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    LoadedFmu::open(&bytes)
}
