//! The FMI 2 library's outputs, derivatives and directional derivatives against the
//! recorded ones, bit for bit (the cases and the file: `tests/recorded/mod.rs`).
mod common;
#[path = "recorded/mod.rs"]
mod recorded;

use common::*;
use eelswimmer::fmu::exchange::STATES;
use eelswimmer::fmu::variables::{VarType, Variable};
use fmi_importer::fmi2::fmi2EventInfo;
use recorded::Binding;

struct Fmi2(Instance);

fn instantiate(kind: std::ffi::c_int, start: &[(&Variable, f64)]) -> Instance {
    let log = Box::new(Log::default());
    let callbacks = callbacks_for(&log);
    let c = instantiate_raw(
        Some("recorded"),
        kind,
        Some(guid()),
        Some(&callbacks),
        false,
    );
    assert!(!c.is_null(), "fmi2Instantiate: {}", log.dump());
    let inst = Instance { c, log };
    assert_eq!(inst.setup(0.0, None), OK);
    for &(v, value) in start {
        let status = match v.var_type {
            VarType::Integer => inst.set_integer(&[v.value_reference], &[value as i32]),
            _ => inst.set_real(&[v.value_reference], &[value]),
        };
        assert_eq!(status, OK, "{} = {value}: {}", v.name, inst.log.dump());
    }
    assert_eq!(inst.enter_init(), OK, "{}", inst.log.dump());
    assert_eq!(inst.exit_init(), OK, "{}", inst.log.dump());
    inst
}

impl Binding for Fmi2 {
    fn co_simulation(start: &[(&Variable, f64)]) -> Self {
        Fmi2(instantiate(CO_SIMULATION, start))
    }

    fn model_exchange(start: &[(&Variable, f64)]) -> Self {
        let inst = instantiate(MODEL_EXCHANGE, start);
        let mut info = fmi2EventInfo::default();
        // SAFETY: a live instance; `info` is writable.
        assert_eq!(
            unsafe { (api().fmi2NewDiscreteStates)(inst.c, &mut info) },
            OK
        );
        // SAFETY: a live instance.
        assert_eq!(unsafe { (api().fmi2EnterContinuousTimeMode)(inst.c) }, OK);
        Fmi2(inst)
    }

    fn set_real(&self, vr: u32, value: f64) {
        assert_eq!(
            self.0.set_real(&[vr], &[value]),
            OK,
            "{}",
            self.0.log.dump()
        );
    }

    fn do_step(&self, t: f64, h: f64) {
        assert_eq!(
            self.0.do_step(t, h),
            OK,
            "step from {t}: {}",
            self.0.log.dump()
        );
    }

    fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        self.0.reals(vrs)
    }

    fn states(&self) -> Vec<f64> {
        let mut x = vec![0.0; STATES];
        // SAFETY: a live instance; STATES writable values.
        let s = unsafe { (api().fmi2GetContinuousStates)(self.0.c, x.as_mut_ptr(), STATES) };
        assert_eq!(s, OK, "{}", self.0.log.dump());
        x
    }

    fn derivatives(&self) -> Vec<f64> {
        let mut dx = vec![0.0; STATES];
        // SAFETY: a live instance; STATES writable values.
        let s = unsafe { (api().fmi2GetDerivatives)(self.0.c, dx.as_mut_ptr(), STATES) };
        assert_eq!(s, OK, "{}", self.0.log.dump());
        dx
    }

    fn set_time(&self, t: f64) {
        // SAFETY: a live instance.
        assert_eq!(unsafe { (api().fmi2SetTime)(self.0.c, t) }, OK);
    }

    fn set_states(&self, x: &[f64]) {
        // SAFETY: a live instance; x.len() readable values.
        let s = unsafe { (api().fmi2SetContinuousStates)(self.0.c, x.as_ptr(), x.len()) };
        assert_eq!(s, OK, "{}", self.0.log.dump());
    }

    fn completed_integrator_step(&self) {
        let (mut enter, mut terminate) = (0, 0);
        // SAFETY: a live instance; the flags are writable.
        let s =
            unsafe { (api().fmi2CompletedIntegratorStep)(self.0.c, 1, &mut enter, &mut terminate) };
        assert_eq!((s, enter, terminate), (OK, 0, 0), "{}", self.0.log.dump());
    }

    fn directional(&self, unknowns: &[u32], knowns: &[u32], seed: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; unknowns.len()];
        // SAFETY: a live instance; arrays of the lengths passed.
        let s = unsafe {
            (api().fmi2GetDirectionalDerivative)(
                self.0.c,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        assert_eq!(s, OK, "{}", self.0.log.dump());
        out
    }
}

#[test]
fn fmi2_outputs_are_bit_identical_to_the_recorded_ones() {
    recorded::check(&recorded::record::<Fmi2>(), "FMI 2");
}
