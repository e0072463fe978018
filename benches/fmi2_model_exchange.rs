//! The C API's costs that control and design loops multiply, in-process through the
//! exported functions, on the paper's planar gait and on the helix (pitch amplitude
//! 0.08 m, pitch phase pi/2), N = 100, mid-swim at t = 5 s:
//! - `rhs`: fmi2SetContinuousStates of a new state plus fmi2GetDerivatives (a new
//!   state refreshes the evaluation eagerly, so this is one right-hand side);
//! - `dd_state`, `dd_input`, `dd_dense`: one fmi2GetDirectionalDerivative of every
//!   derivative, seeded on one state (the head's forward velocity), on one input
//!   (gait.turn_curvature), and on every state at once (a Jacobian-vector product);
//! - `jacobian`: the 67 x 67 Jacobian of the derivatives, one call per state;
//! - `long_step`, `steps_10ms`, `steps_10ms_past`: Co-Simulation, one fmi2DoStep over
//!   10 s, 10 s in 10 ms steps, and the same with
//!   `solver.step_past_communication_points`.
//!
//! The ratio of a `dd_*` time to `rhs` is the directional derivative's cost in right-
//! hand sides; `examples/dd_count.rs` counts the same ratio in instructions.
use criterion::{Criterion, criterion_group, criterion_main};
use std::ffi::CString;
use std::hint::black_box;
use std::time::Duration;

use eelswimmer::fmu::exchange::{FIRST_DERIVATIVE, FIRST_STATE, STATES};
use eelswimmer::fmu::fmi2_exports as fmi;
use eelswimmer::fmu::variables::{guid, variables};
use fmi_importer::fmi2::{
    FMI2_CO_SIMULATION, FMI2_MODEL_EXCHANGE, fmi2Component, fmi2EventInfo, fmi2Status,
};

const OK: fmi2Status = fmi2Status::fmi2OK;

fn vr(name: &str) -> u32 {
    variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

/// (name, inputs set before initialisation).
const GAITS: [(&str, &[(&str, f64)]); 2] = [
    ("planar", &[]),
    (
        "helix",
        &[
            ("gait.pitch_amplitude", 0.08),
            ("gait.pitch_phase", std::f64::consts::FRAC_PI_2),
        ],
    ),
];

/// An initialised instance of `kind` with `inputs` set, and with
/// `solver.step_past_communication_points` if `step_past`; freed by [`free`].
fn initialised(kind: std::ffi::c_int, inputs: &[(&str, f64)], step_past: bool) -> fmi2Component {
    let guid = CString::new(guid()).unwrap();
    // SAFETY: valid strings; NULL callbacks are accepted (a silent instance); every
    // later call gets this live instance and arrays of the lengths passed.
    unsafe {
        let c = fmi::fmi2Instantiate(
            c"bench".as_ptr(),
            kind,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(fmi::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        for &(name, value) in inputs {
            assert_eq!(fmi::fmi2SetReal(c, &vr(name), 1, &value), OK);
        }
        let past = vr("solver.step_past_communication_points");
        assert_eq!(fmi::fmi2SetBoolean(c, &past, 1, &i32::from(step_past)), OK);
        assert_eq!(fmi::fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi::fmi2ExitInitializationMode(c), OK);
        c
    }
}

fn free(c: fmi2Component) {
    // SAFETY: freed once, not used afterwards.
    unsafe { fmi::fmi2FreeInstance(c) };
}

/// The state that a Co-Simulation run of the gait reaches at t = 5 s.
fn mid_swim_state(inputs: &[(&str, f64)]) -> Vec<f64> {
    let cs = initialised(FMI2_CO_SIMULATION, inputs, false);
    let states: Vec<u32> = (0..STATES as u32).map(|i| FIRST_STATE + i).collect();
    let mut x = vec![0.0; STATES];
    // SAFETY: a live instance; arrays of the lengths passed.
    unsafe {
        assert_eq!(fmi::fmi2DoStep(cs, 0.0, 5.0, 1), OK);
        assert_eq!(
            fmi::fmi2GetReal(cs, states.as_ptr(), STATES, x.as_mut_ptr()),
            OK
        );
    }
    free(cs);
    x
}

/// A Model Exchange instance in Continuous-Time Mode at `x` (time 5 s).
fn model_exchange_at(inputs: &[(&str, f64)], x: &[f64]) -> fmi2Component {
    let me = initialised(FMI2_MODEL_EXCHANGE, inputs, false);
    let mut info = fmi2EventInfo::default();
    // SAFETY: a live instance; `info` is writable, `x` holds STATES values.
    unsafe {
        assert_eq!(fmi::fmi2NewDiscreteStates(me, &mut info), OK);
        assert_eq!(fmi::fmi2EnterContinuousTimeMode(me), OK);
        assert_eq!(fmi::fmi2SetTime(me, 5.0), OK);
        assert_eq!(fmi::fmi2SetContinuousStates(me, x.as_ptr(), STATES), OK);
    }
    me
}

fn directional(me: fmi2Component, unknowns: &[u32], knowns: &[u32], seed: &[f64], out: &mut [f64]) {
    // SAFETY: a live instance; `unknowns` and `out`, `knowns` and `seed` of equal lengths.
    let s = unsafe {
        fmi::fmi2GetDirectionalDerivative(
            me,
            unknowns.as_ptr(),
            unknowns.len(),
            knowns.as_ptr(),
            knowns.len(),
            seed.as_ptr(),
            out.as_mut_ptr(),
        )
    };
    assert_eq!(s, OK);
}

fn model_exchange(c: &mut Criterion) {
    let states: Vec<u32> = (0..STATES as u32).map(|i| FIRST_STATE + i).collect();
    let derivatives: Vec<u32> = (0..STATES as u32).map(|i| FIRST_DERIVATIVE + i).collect();
    let forward_velocity = FIRST_STATE + eelswimmer::model::dynamics::state::VELOCITY as u32;
    let turn = vr("gait.turn_curvature");
    for (gait, inputs) in GAITS {
        let mut group = c.benchmark_group(format!("model_exchange_{gait}"));
        group.measurement_time(Duration::from_secs(4));
        let x0 = mid_swim_state(inputs);
        let me = model_exchange_at(inputs, &x0);
        let mut dx = vec![0.0; STATES];
        let mut nudged = x0.clone();
        let mut k = 0u32;
        group.bench_function("rhs", |b| {
            b.iter(|| {
                k = k.wrapping_add(1);
                nudged[0] = x0[0] + f64::from(k % 1024) * 1e-9;
                // SAFETY: a live instance; STATES values read and written.
                unsafe {
                    assert_eq!(
                        fmi::fmi2SetContinuousStates(me, nudged.as_ptr(), STATES),
                        OK
                    );
                    assert_eq!(fmi::fmi2GetDerivatives(me, dx.as_mut_ptr(), STATES), OK);
                }
                black_box(dx[0])
            })
        });
        let dense = vec![1.0; STATES];
        for (name, knowns, seed) in [
            ("dd_state", vec![forward_velocity], vec![1.0]),
            ("dd_input", vec![turn], vec![1.0]),
            ("dd_dense", states.clone(), dense),
        ] {
            group.bench_function(name, |b| {
                b.iter(|| {
                    directional(me, &derivatives, &knowns, &seed, &mut dx);
                    black_box(dx[0])
                })
            });
        }
        let mut column = vec![0.0; STATES];
        group.sample_size(20);
        group.bench_function("jacobian", |b| {
            b.iter(|| {
                for known in &states {
                    directional(
                        me,
                        &derivatives,
                        std::slice::from_ref(known),
                        &[1.0],
                        &mut column,
                    );
                }
                black_box(column[0])
            })
        });
        free(me);
        group.finish();
    }
}

fn co_simulation(c: &mut Criterion) {
    for (gait, inputs) in GAITS {
        let mut group = c.benchmark_group(format!("co_simulation_{gait}"));
        group
            .sample_size(10)
            .measurement_time(Duration::from_secs(10));
        for (name, step, past) in [
            ("long_step_10s", 10.0, false),
            ("steps_10ms_10s", 0.01, false),
            ("steps_10ms_past_10s", 0.01, true),
        ] {
            group.bench_function(name, |b| {
                b.iter(|| {
                    let cs = initialised(FMI2_CO_SIMULATION, inputs, past);
                    let steps = (10.0 / step) as usize;
                    for i in 0..steps {
                        // SAFETY: a live instance, driven by this thread only.
                        let s = unsafe { fmi::fmi2DoStep(cs, i as f64 * step, step, 1) };
                        assert_eq!(s, OK);
                    }
                    free(cs);
                })
            });
        }
        group.finish();
    }
}

criterion_group!(benches, model_exchange, co_simulation);
criterion_main!(benches);
