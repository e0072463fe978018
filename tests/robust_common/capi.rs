//! A small master for the robustness tests: one instance driven through the
//! exported `extern "C"` functions of the eelswimmer rlib (no dlopen), with a
//! logger that records every message. The C types and the logger shim are
//! those of the importer binding (crate `fmi-importer`).
#![allow(dead_code)]

use std::ffi::{CStr, c_char, c_int, c_void};
use std::sync::Mutex;

use eelswimmer::fmu::fmi2_exports as fmi;
use eelswimmer::fmu::variables::{self, Causality, VarType};
use fmi_importer::fmi2::{self as importer, fmi2Component, fmi2FMUstate, fmi2Status};

// Each test binary uses some of them.
#[allow(unused_imports)]
pub use fmi2Status::{
    fmi2Discard as DISCARD, fmi2Error as ERROR, fmi2OK as OK, fmi2Warning as WARNING,
};

/// One log message: status, category, text (unescaped).
#[derive(Clone, Debug)]
pub struct Record {
    pub status: c_int,
    pub category: String,
    pub text: String,
}

#[derive(Default)]
pub struct Log(Mutex<Vec<Record>>);

fn text(p: *const c_char) -> String {
    // SAFETY: the FMU passes NUL-terminated strings valid for the call.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// The logger with the fixed parameters only (see `fmi_importer::fmi2::variadic_logger`).
extern "C" fn record(
    env: *mut c_void,
    _name: *const c_char,
    status: fmi2Status,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: `env` is the instance's `Log`, which outlives it.
    let log = unsafe { &*(env as *const Log) };
    log.0.lock().unwrap().push(Record {
        status: status as c_int,
        category: text(category),
        text: importer::unescape(&text(message)),
    });
}

/// The value reference of a variable by name.
pub fn vr(name: &str) -> u32 {
    variables::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

/// Every Real output, in table order.
pub fn real_outputs() -> Vec<u32> {
    variables::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output && v.var_type == VarType::Real)
        .map(|v| v.value_reference)
        .collect()
}

pub struct Fmu {
    pub c: fmi2Component,
    pub log: Box<Log>,
    pub time: f64,
}

// SAFETY: an instance is used by one thread at a time (moved, never shared).
unsafe impl Send for Fmu {}

impl Fmu {
    /// Instantiated (not initialised), logging on.
    pub fn instantiate() -> Fmu {
        let log = Box::new(Log::default());
        let callbacks = importer::callbacks(Some(record), &*log as *const Log as *mut c_void);
        let guid = std::ffi::CString::new(variables::guid()).unwrap();
        // SAFETY: valid strings and callbacks; the log outlives the instance.
        let c = unsafe {
            fmi::fmi2Instantiate(
                c"robust".as_ptr(),
                1,
                guid.as_ptr(),
                c"file:///nonexistent".as_ptr(),
                &callbacks,
                0,
                1,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate failed");
        Fmu { c, log, time: 0.0 }
    }

    /// Instantiated with `reals` set (parameters and inputs), initialised at t = 0.
    pub fn initialised(reals: &[(&str, f64)]) -> Fmu {
        let fmu = Fmu::instantiate();
        // SAFETY: live instance.
        unsafe {
            assert_eq!(fmi::fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi::fmi2EnterInitializationMode(fmu.c), OK);
        }
        for &(name, value) in reals {
            assert_eq!(
                fmu.set(name, value),
                OK,
                "{name} = {value}: {:?}",
                fmu.records()
            );
        }
        // SAFETY: live instance.
        assert_eq!(unsafe { fmi::fmi2ExitInitializationMode(fmu.c) }, OK);
        fmu
    }

    pub fn set(&self, name: &str, value: f64) -> fmi2Status {
        let v = variables::variables()
            .iter()
            .find(|v| v.name == name)
            .unwrap();
        let r = [v.value_reference];
        // SAFETY: arrays of one element.
        unsafe {
            match v.var_type {
                VarType::Real => fmi::fmi2SetReal(self.c, r.as_ptr(), 1, &value),
                VarType::Integer => fmi::fmi2SetInteger(self.c, r.as_ptr(), 1, &(value as c_int)),
                VarType::Boolean => fmi::fmi2SetBoolean(self.c, r.as_ptr(), 1, &(value as c_int)),
                VarType::String => panic!("{name} is a String: a number cannot be set"),
            }
        }
    }

    pub fn step(&mut self, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        let s = unsafe { fmi::fmi2DoStep(self.c, self.time, h, 0) };
        self.time = self.last_successful_time();
        s
    }

    pub fn last_successful_time(&self) -> f64 {
        let mut t = f64::NAN;
        // SAFETY: a writable f64.
        let s = unsafe { fmi::fmi2GetRealStatus(self.c, 2, &mut t) };
        assert_eq!(s, OK);
        t
    }

    pub fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: arrays of vrs.len() elements.
        let s = unsafe { fmi::fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        assert_eq!(s, OK, "fmi2GetReal: {:?}", self.records());
        out
    }

    pub fn real(&self, name: &str) -> f64 {
        self.reals(&[vr(name)])[0]
    }

    /// Every Real output.
    pub fn outputs(&self) -> Vec<f64> {
        self.reals(&real_outputs())
    }

    pub fn get_state(&self, into: fmi2FMUstate) -> fmi2FMUstate {
        let mut handle = into;
        // SAFETY: a writable handle.
        assert_eq!(unsafe { fmi::fmi2GetFMUstate(self.c, &mut handle) }, OK);
        handle
    }

    pub fn set_state(&mut self, handle: fmi2FMUstate) {
        // SAFETY: a handle of this instance.
        assert_eq!(unsafe { fmi::fmi2SetFMUstate(self.c, handle) }, OK);
        self.time = self.last_successful_time();
    }

    pub fn free_state(&self, handle: fmi2FMUstate) {
        let mut h = handle;
        // SAFETY: a handle of this instance.
        assert_eq!(unsafe { fmi::fmi2FreeFMUstate(self.c, &mut h) }, OK);
    }

    pub fn records(&self) -> Vec<Record> {
        self.log.0.lock().unwrap().clone()
    }

    pub fn records_of(&self, category: &str) -> Vec<Record> {
        self.records()
            .into_iter()
            .filter(|r| r.category == category)
            .collect()
    }

    pub fn clear_log(&self) {
        self.log.0.lock().unwrap().clear();
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: freed once, here.
        unsafe { fmi::fmi2FreeInstance(self.c) };
    }
}
