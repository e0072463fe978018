//! Gait laws 3 and 4 through the packaged FMU's FMI 2.0 C API: the law codes, law 3's
//! envelope refused when singular (with the three names and values, nothing changed),
//! law 4's control-point inputs bending the swimmer.
mod common;

use common::*;

const ENVELOPE: [&str; 3] = ["gait.envelope_c0", "gait.envelope_c1", "gait.envelope_c2"];

fn envelope_vrs() -> Vec<Vr> {
    ENVELOPE.iter().map(|n| vr(n)).collect()
}

fn with_law(law: i32) -> Instance {
    let inst = Instance::new();
    assert_eq!(inst.set_integer(&[vr("gait.law")], &[law]), OK);
    assert_eq!(inst.setup(0.0, None), OK);
    inst
}

#[test]
fn the_law_codes_are_one_to_four_and_others_are_refused_by_name() {
    let inst = Instance::new();
    assert_eq!(inst.enter_init(), OK);
    let law = vr("gait.law");
    for code in [1, 2, 3, 4] {
        assert_eq!(inst.set_integer(&[law], &[code]), OK, "{code}");
        assert_eq!(inst.get_integer(&[law]), (OK, vec![code]));
    }
    for bad in [0, 5, -1] {
        inst.log.clear();
        assert_eq!(inst.set_integer(&[law], &[bad]), ERROR, "{bad}");
        assert!(
            inst.log.contains("gait.law") && inst.log.contains(&bad.to_string()),
            "{}",
            inst.log.dump()
        );
        assert_eq!(inst.get_integer(&[law]), (OK, vec![4]));
    }
}

#[test]
fn a_singular_envelope_is_refused_while_running_naming_the_three_values() {
    let inst = with_law(3);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK, "{}", inst.log.dump());
    assert_eq!(inst.do_step(0.0, 0.1), OK);
    let vrs = envelope_vrs();
    for bad in [[1.0, -1.0, 0.0], [0.0, 0.0, 0.0], [-1.0, 0.0, 0.0]] {
        inst.log.clear();
        assert_eq!(inst.set_real(&vrs, &bad), ERROR, "{bad:?}");
        let text = inst.log.dump();
        for (name, value) in ENVELOPE.iter().zip(bad) {
            assert!(text.contains(&format!("{name} = {value}")), "{text}");
        }
        assert_eq!(inst.reals(&vrs), [1.0, 0.0, 0.0], "nothing changed");
    }
    // Carling's linear envelope, in one call: accepted, and the swimmer steps on.
    assert_eq!(inst.set_real(&vrs, &[0.03125, 1.0, 0.0]), OK);
    for k in 1..10 {
        assert_eq!(inst.do_step(0.1 * k as f64, 0.1), OK, "{}", inst.log.dump());
    }
    let x = inst.reals(&[vr("head.x")])[0];
    assert!(x.is_finite() && x > 0.0, "{x}");
}

#[test]
fn during_setup_the_envelope_is_checked_as_a_whole_at_the_end_of_initialisation() {
    let vrs = envelope_vrs();
    // One coefficient at a time may pass through a zero sum before initialisation ends.
    let inst = with_law(3);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.set_real(&vrs[..1], &[0.0]), OK);
    assert_eq!(inst.set_real(&vrs[1..2], &[1.0]), OK);
    assert_eq!(inst.exit_init(), OK, "{}", inst.log.dump());
    // But a zero sum at the end of initialisation is refused with the three values.
    let inst = with_law(3);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.set_real(&vrs, &[2.0, -2.0, 0.0]), OK);
    assert_eq!(inst.exit_init(), ERROR);
    let text = inst.log.dump();
    assert!(
        text.contains("gait.envelope_c0 = 2") && text.contains("gait.envelope_c1 = -2"),
        "{text}"
    );
}

#[test]
fn law_four_takes_its_curvatures_from_the_eight_control_point_inputs() {
    let points: Vec<Vr> = (1..=8)
        .map(|i| vr(&format!("gait.curvature[{i}]")))
        .collect();
    assert_eq!(points, (116..=123).collect::<Vec<Vr>>());
    let inst = with_law(4);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK);
    // Straight at the start, whatever the other gait inputs: law 4 ignores A.
    for k in 0..10 {
        assert_eq!(inst.do_step(0.1 * k as f64, 0.1), OK);
    }
    let heading = vr("head.heading");
    assert_eq!(inst.reals(&[heading]), [0.0]);
    // A uniform bend turns the swimmer.
    assert_eq!(inst.set_real(&points, &[2.0; 8]), OK);
    for k in 10..20 {
        assert_eq!(inst.do_step(0.1 * k as f64, 0.1), OK);
    }
    assert!(inst.reals(&[heading])[0].abs() > 1e-3);
    // Out of range: refused by name, nothing changed.
    inst.log.clear();
    assert_eq!(inst.set_real(&points[2..3], &[60.0]), ERROR);
    assert!(
        inst.log.contains("gait.curvature[3]") && inst.log.contains("60"),
        "{}",
        inst.log.dump()
    );
    assert_eq!(inst.reals(&points), [2.0; 8]);
}
