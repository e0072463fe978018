//! The FMI 2 library's outputs, derivatives and directional derivatives against the
//! recorded ones, bit for bit (the cases and the file: `tests/recorded/mod.rs`).
mod common;
#[path = "recorded/mod.rs"]
mod recorded;

use common::*;
use eelswimmer::fmu::exchange::STATES;
use eelswimmer::fmu::variables::Variable;
use recorded::Binding;

struct Fmi2(Instance);

impl Binding for Fmi2 {
    fn co_simulation(start: &[(&Variable, f64)]) -> Self {
        Fmi2(Instance::initialised_with(CO_SIMULATION, start))
    }

    fn model_exchange(start: &[(&Variable, f64)]) -> Self {
        Fmi2(Instance::continuous_time_with(start))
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
        let (s, out) = self.0.directional_derivative(unknowns, knowns, seed);
        assert_eq!(s, OK, "{}", self.0.log.dump());
        out
    }
}

#[test]
fn fmi2_outputs_are_bit_identical_to_the_recorded_ones() {
    recorded::check(&recorded::record::<Fmi2>(), "FMI 2");
}
