//! Loads a packaged FMI 3.0 FMU's shared library and runs a [`Recording`]
//! through the FMI 3.0 C API, as [`crate::runner`] does through FMI 2.0: the
//! FMI 3 archive's reference results are recorded, and checked, with the
//! library that archive ships.
use std::ffi::{CString, c_char, c_void};

use eelswimmer::fmu::variables;
use fmi_importer::fmi3::{self, Library, fmi3Instance, fmi3Status};

use crate::archive::read_entry;
use crate::fmi3::SO_ENTRY;
use crate::runner::{Recorder, Recording, TempDir};

/// Prints FMU log messages to stderr.
extern "C" fn print_log(
    _env: *mut c_void,
    status: fmi3Status,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the FMU passes NUL-terminated strings that live for the call.
    let text = |p: *const c_char| unsafe { fmi3::text(p) };
    eprintln!(
        "[EelSwimmer {} status {status:?}] {}",
        text(category),
        text(message)
    );
}

/// A loaded FMI 3.0 FMU: the extracted library, kept alive as long as its
/// functions are used.
pub struct LoadedFmu3 {
    api: Library,
    resource_path: CString,
    _dir: TempDir,
}

impl LoadedFmu3 {
    /// Extracts `binaries/x86_64-linux/EelSwimmer.so` of an FMI 3 .fmu into a
    /// temporary directory and loads it.
    pub fn open(fmu: &[u8]) -> Result<Self, String> {
        let so = read_entry(fmu, SO_ENTRY).map_err(|e| format!("{SO_ENTRY}: {e}"))?;
        let dir = TempDir::new().map_err(|e| format!("temporary directory: {e}"))?;
        let so_path = dir.path().join("EelSwimmer.so");
        std::fs::write(&so_path, so).map_err(|e| format!("{}: {e}", so_path.display()))?;
        // SAFETY: loading runs the library's initialisers; ours is the Rust cdylib
        // we built, whose only initialisers are the Rust runtime's, and whose
        // symbols are generated from the table `Library` is generated from.
        let api = unsafe { Library::load(&so_path) }?;
        let resource_path = CString::new(format!("{}/resources/", dir.path().display()))
            .map_err(|e| e.to_string())?;
        Ok(LoadedFmu3 {
            api,
            resource_path,
            _dir: dir,
        })
    }

    /// Instantiates for co-simulation, hands the instance to `body` and frees
    /// it afterwards, whatever `body` returned.
    fn with_instance<T>(
        &self,
        body: impl FnOnce(&Library, fmi3Instance) -> Result<T, String>,
    ) -> Result<T, String> {
        let api = &self.api;
        let token = CString::new(variables::guid()).expect("the GUID has no NUL");
        // SAFETY: NUL-terminated strings and a callback that live until
        // fmi3FreeInstance below; no required intermediate variables.
        let c = unsafe {
            (api.fmi3InstantiateCoSimulation)(
                c"EelSwimmer".as_ptr(),
                token.as_ptr(),
                self.resource_path.as_ptr(),
                0,
                0,
                0,
                0,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                Some(print_log),
                None,
            )
        };
        if c.is_null() {
            return Err("fmi3InstantiateCoSimulation returned NULL".to_owned());
        }
        let result = body(api, c);
        // SAFETY: `c` came from fmi3InstantiateCoSimulation and is freed once.
        unsafe { (api.fmi3FreeInstance)(c) };
        result
    }
}

fn check(status: fmi3Status, call: &str) -> Result<(), String> {
    if status == fmi3Status::fmi3OK {
        Ok(())
    } else {
        Err(format!("{call} returned status {status:?}"))
    }
}

impl Recorder for LoadedFmu3 {
    fn record(&self, plan: &Recording) -> Result<Vec<Vec<f64>>, String> {
        self.with_instance(|api, c| drive_recording(api, c, plan))
    }
}

/// A recording through FMI 3.0: the FMI 2 runner's schedule
/// ([`Recording::after_initialisation`]) over FMI 3's calls.
fn drive_recording(
    api: &Library,
    c: fmi3Instance,
    plan: &Recording,
) -> Result<Vec<Vec<f64>>, String> {
    set_reals(api, c, &(plan.inputs)(plan.start))?;
    // SAFETY (every block below): `c` is a live instance; arrays of the lengths
    // passed, writable out-parameters.
    unsafe {
        check(
            (api.fmi3EnterInitializationMode)(c, 0, 0.0, plan.start, 1, plan.stop),
            "fmi3EnterInitializationMode",
        )?;
        check(
            (api.fmi3ExitInitializationMode)(c),
            "fmi3ExitInitializationMode",
        )?;
    }
    let rows = plan.after_initialisation(
        |inputs| set_reals(api, c, inputs),
        |t, h| {
            let (mut event, mut terminate, mut early, mut last) = (0, 0, 0, 0.0);
            // SAFETY: as above.
            check(
                unsafe {
                    (api.fmi3DoStep)(
                        c,
                        t,
                        h,
                        1,
                        &mut event,
                        &mut terminate,
                        &mut early,
                        &mut last,
                    )
                },
                &format!("fmi3DoStep at t = {t}"),
            )
        },
        |t| sample(api, c, t, plan.outputs),
    )?;
    // SAFETY: as above.
    check(unsafe { (api.fmi3Terminate)(c) }, "fmi3Terminate")?;
    Ok(rows)
}

fn set_reals(api: &Library, c: fmi3Instance, values: &[(u32, f64)]) -> Result<(), String> {
    if values.is_empty() {
        return Ok(());
    }
    let (vrs, reals): (Vec<u32>, Vec<f64>) = values.iter().copied().unzip();
    // SAFETY: `c` is a live instance; both arrays hold `vrs.len()` elements.
    check(
        unsafe { (api.fmi3SetFloat64)(c, vrs.as_ptr(), vrs.len(), reals.as_ptr(), reals.len()) },
        "fmi3SetFloat64",
    )
}

/// Time `t`, then the value of each output (integers as f64, exact).
fn sample(
    api: &Library,
    c: fmi3Instance,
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
                    let mut x = 0i32;
                    let s = (api.fmi3GetInt32)(c, vr.as_ptr(), 1, &mut x, 1);
                    row.push(x.into());
                    s
                }
                _ => {
                    let mut x = 0.0;
                    let s = (api.fmi3GetFloat64)(c, vr.as_ptr(), 1, &mut x, 1);
                    row.push(x);
                    s
                }
            }
        };
        check(status, &format!("reading {}", v.name))?;
    }
    Ok(row)
}
