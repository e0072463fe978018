//! Getters and setters through the variable table: bad input is refused with
//! fmi2Error, a log line naming the variable and the value, and nothing changed.
mod common;

use common::*;
use eelswimmer::fmu::variables::{self, Access};
use eelswimmer::{GaitInputs, Params, Swimmer};
use std::ptr::{null, null_mut};

fn in_init() -> Instance {
    let inst = Instance::new();
    assert_eq!(inst.enter_init(), OK);
    inst
}

#[test]
fn unknown_value_references_are_refused_and_change_nothing() {
    let inst = in_init();
    let length = vr("body.length");
    assert_eq!(inst.set_real(&[length, 9999], &[2.0, 1.0]), ERROR);
    assert!(inst.log.contains("9999"), "{}", inst.log.dump());
    assert_eq!(inst.reals(&[length]), [1.0]);
    assert_eq!(inst.get_real(&[length, 9999]).0, ERROR);
    // A value reference of another type is unknown as a Real.
    assert_eq!(inst.set_real(&[vr("solver.cells")], &[50.0]), ERROR);
    assert_eq!(inst.get_integer(&[vr("solver.cells")]), (OK, vec![100]));
    assert_eq!(inst.get_integer(&[length]).0, ERROR);
}

#[test]
fn nan_infinity_and_out_of_range_values_are_refused_naming_variable_and_value() {
    let amplitude = vr("gait.amplitude");
    let alpha = vr("gait.alpha");
    for inst in [in_init(), Instance::initialized(None)] {
        for (bad, shown) in [
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
            (0.7, "0.7"),
            (-0.51, "-0.51"),
        ] {
            inst.log.clear();
            // A good value first: it must not be applied either.
            assert_eq!(
                inst.set_real(&[alpha, amplitude], &[5.0, bad]),
                ERROR,
                "{bad}"
            );
            let text = inst.log.dump();
            assert!(
                text.contains("gait.amplitude") && text.contains(shown),
                "{text}"
            );
            assert_eq!(inst.reals(&[alpha, amplitude]), [3.0, 0.08]);
        }
        assert_eq!(inst.set_real(&[vr("gait.wavelength")], &[0.0]), ERROR);
        assert_eq!(inst.reals(&[vr("gait.wavelength")]), [1.0]);
    }
}

#[test]
fn null_arrays_with_nonzero_counts_are_refused() {
    let inst = in_init();
    let v = [vr("body.length")];
    let x = [2.0];
    let mut out = [0.0];
    // SAFETY: the NULL pointers are the point; the others are valid for one element.
    unsafe {
        let a = api();
        assert_eq!((a.fmi2SetReal)(inst.c, null(), 1, x.as_ptr()), ERROR);
        assert_eq!((a.fmi2SetReal)(inst.c, v.as_ptr(), 1, null()), ERROR);
        assert_eq!((a.fmi2GetReal)(inst.c, null(), 1, out.as_mut_ptr()), ERROR);
        assert_eq!((a.fmi2GetReal)(inst.c, v.as_ptr(), 1, null_mut()), ERROR);
        assert_eq!((a.fmi2SetInteger)(inst.c, null(), 1, [8].as_ptr()), ERROR);
        assert_eq!(
            (a.fmi2GetInteger)(inst.c, [vr("solver.cells")].as_ptr(), 1, null_mut()),
            ERROR
        );
        assert_eq!(
            (a.fmi2SetBoolean)(inst.c, [vr("hydro.tail_force")].as_ptr(), 1, null()),
            ERROR
        );
        assert_eq!((a.fmi2GetBoolean)(inst.c, null(), 1, null_mut()), ERROR);
        assert_eq!((a.fmi2GetString)(inst.c, null(), 1, null_mut()), ERROR);
        assert_eq!((a.fmi2SetString)(inst.c, null(), 1, null()), ERROR);
        // Nothing to do: NULL arrays are fine.
        assert_eq!((a.fmi2SetReal)(inst.c, null(), 0, null()), OK);
        assert_eq!((a.fmi2GetReal)(inst.c, null(), 0, null_mut()), OK);
    }
    assert!(inst.log.contains("NULL"), "{}", inst.log.dump());
    assert_eq!(inst.reals(&v), [1.0]);
}

#[test]
fn fixed_parameters_are_refused_after_initialisation_naming_the_variable() {
    let inst = Instance::initialized(None);
    assert_eq!(inst.set_real(&[vr("body.length")], &[2.0]), ERROR);
    assert!(
        inst.log.contains("body.length") && inst.log.contains("fixed"),
        "{}",
        inst.log.dump()
    );
    assert_eq!(inst.set_integer(&[vr("gait.law")], &[2]), ERROR);
    assert!(inst.log.contains("gait.law"));
    assert_eq!(inst.set_boolean(&[vr("hydro.tail_force")], &[0]), ERROR);
    assert!(inst.log.contains("hydro.tail_force"));
    // Mixed with a tunable and an input: none of the three is applied.
    let vrs = [vr("hydro.cd2"), vr("gait.amplitude"), vr("solver.max_step")];
    assert_eq!(inst.set_real(&vrs, &[3.0, 0.1, 0.01]), ERROR);
    assert_eq!(inst.reals(&vrs), [1.98, 0.08, 0.05]);
    assert_eq!(inst.reals(&[vr("body.length")]), [1.0]);
    assert_eq!(inst.get_integer(&[vr("gait.law")]), (OK, vec![1]));
    assert_eq!(inst.get_boolean(&[vr("hydro.tail_force")]), (OK, vec![1]));
}

#[test]
fn outputs_cannot_be_set() {
    for inst in [Instance::new(), Instance::initialized(None)] {
        assert_eq!(inst.set_real(&[vr("head.x")], &[1.0]), ERROR);
        assert!(inst.log.contains("head.x"), "{}", inst.log.dump());
    }
}

#[test]
fn tunables_and_inputs_set_at_a_communication_point_take_effect() {
    let changed = Instance::initialized(None);
    let plain = Instance::initialized(None);
    let vrs = [
        vr("hydro.cd2"),
        vr("gait.time_constant"),
        vr("gait.amplitude"),
    ];
    assert_eq!(changed.set_real(&vrs, &[3.0, 0.2, 0.1]), OK);
    assert_eq!(changed.reals(&vrs), [3.0, 0.2, 0.1]);
    for k in 0..50 {
        let t = k as f64 * 0.02;
        assert_eq!(changed.do_step(t, 0.02), OK);
        assert_eq!(plain.do_step(t, 0.02), OK);
    }
    let outs = real_outputs();
    assert_ne!(bits(&changed.reals(&outs)), bits(&plain.reals(&outs)));
    // The same change on the model library gives the same numbers.
    let mut swimmer = Swimmer::paper_initial();
    let mut tunables = swimmer.params().tunables();
    tunables.cd2 = 3.0;
    tunables.time_constant = 0.2;
    swimmer.set_tunables(tunables).unwrap();
    swimmer
        .set_inputs(GaitInputs {
            amplitude: 0.1,
            ..GaitInputs::default()
        })
        .unwrap();
    let mut t = 0.0;
    for _ in 0..50 {
        t += 0.02;
        swimmer.advance_to(t).unwrap();
    }
    assert_eq!(
        changed.reals(&[vr("head.x")])[0].to_bits(),
        swimmer.outputs().head_x.to_bits()
    );
}

#[test]
fn inputs_and_parameters_may_be_set_before_initialisation() {
    let inst = Instance::new();
    assert_eq!(
        inst.set_real(&[vr("gait.frequency"), vr("initial.x")], &[1.0, 0.5]),
        OK
    );
    assert_eq!(
        inst.set_integer(&[vr("solver.cells"), vr("gait.law")], &[50, 2]),
        OK
    );
    assert_eq!(inst.set_boolean(&[vr("hydro.tail_force")], &[0]), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(
        inst.reals(&[vr("gait.frequency"), vr("initial.x")]),
        [1.0, 0.5]
    );
    assert_eq!(
        inst.get_integer(&[vr("solver.cells"), vr("gait.law")]),
        (OK, vec![50, 2])
    );
    assert_eq!(inst.get_boolean(&[vr("hydro.tail_force")]), (OK, vec![0]));
    // Out of the declared ranges: refused, unchanged.
    assert_eq!(inst.set_integer(&[vr("solver.cells")], &[3]), ERROR);
    assert_eq!(inst.set_integer(&[vr("gait.law")], &[5]), ERROR);
    assert_eq!(
        inst.get_integer(&[vr("solver.cells"), vr("gait.law")]),
        (OK, vec![50, 2])
    );
    assert_eq!(inst.exit_init(), OK);
    // The swimmer was built from them: the nose starts at initial.x.
    assert_eq!(inst.reals(&[vr("head.x")]), [0.5]);
}

#[test]
fn outputs_in_initialization_mode_are_the_initial_state_of_the_model() {
    let inst = in_init();
    let outs = real_outputs();
    let model = Swimmer::new(Params::default(), GaitInputs::default()).unwrap();
    let expected: Vec<f64> = variables::variables()
        .iter()
        .filter(|v| outs.contains(&v.value_reference))
        .map(|v| match v.access {
            Access::Output { get, .. } => get(model.outputs()),
            _ => unreachable!(),
        })
        .collect();
    assert_eq!(bits(&inst.reals(&outs)), bits(&expected));
}

#[test]
fn every_parameter_and_input_reads_back_its_start_value() {
    in_init().assert_start_values("in initialisation mode");
}
