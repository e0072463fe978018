//! Recorded outputs of the FMU, bit for bit: the cases, the run each case makes through an
//! FMI binding, and the comparison with `tests/fixtures/recorded_outputs.txt`.
//!
//! A restructuring of the code (the layout declaration, the shared formulas, the gait laws
//! as types, the math types) must not move a single bit of what the FMU returns. Every
//! case is run through Co-Simulation (every Real output every 0.25 s, with inputs changed
//! on the way) and through Model Exchange (derivatives and outputs along explicit Euler
//! steps, then directional derivatives seeded on a dense state direction, on one state
//! and on one input). FMI 2 (`tests/recorded_outputs.rs`) and FMI 3 (`tests/fmi3.rs`)
//! drive the same cases and compare with the same file, since both return the same bits.
//!
//! After a deliberate change of the model's numbers, rewrite the file with
//! `EELSWIMMER_RECORD_OUTPUTS=1 cargo test --release --test recorded_outputs` (the test then
//! fails once, saying so) and commit the diff with the reason.
#![allow(dead_code)]

use eelswimmer::fmu::exchange::{FIRST_DERIVATIVE, FIRST_STATE, STATES};
use eelswimmer::fmu::variables::{Causality, VarType, Variable, variables};
use std::fmt::Write as _;

pub const FIXTURE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/fixtures/recorded_outputs.txt"
);

/// Co-Simulation: communication step (s), steps, and every how many steps the outputs are
/// recorded.
pub const STEP: f64 = 0.05;
pub const STEPS: usize = 80;
pub const EVERY: usize = 5;
/// Model Exchange: explicit Euler steps of `EULER_STEP` s.
pub const EULER_STEP: f64 = 0.01;
pub const EULER_STEPS: usize = 10;

/// One case: start values (set before initialisation), and input changes (communication
/// step index, input, value) applied in Co-Simulation before that step.
pub struct Case {
    pub name: &'static str,
    pub start: &'static [(&'static str, f64)],
    pub changes: &'static [(usize, &'static str, f64)],
}

pub const CASES: &[Case] = &[
    Case {
        name: "planar",
        start: &[],
        changes: &[],
    },
    Case {
        name: "helix",
        start: &[
            ("gait.pitch_amplitude", 0.08),
            ("gait.pitch_phase", std::f64::consts::FRAC_PI_2),
        ],
        changes: &[],
    },
    Case {
        name: "manoeuvre",
        start: &[("solver.cells", 60.0)],
        changes: &[
            (20, "gait.turn_curvature", 0.6),
            (40, "gait.dive_curvature", 0.4),
            (50, "gait.frequency", 1.3),
            (60, "water.current_x", 0.1),
            (60, "water.current_z", -0.05),
        ],
    },
    Case {
        name: "law2",
        start: &[
            ("gait.law", 2.0),
            ("gait.pitch_curvature_amplitude", 2.0),
            ("gait.pitch_phase", 1.0),
        ],
        changes: &[(30, "gait.curvature_amplitude", 6.0)],
    },
    Case {
        name: "law3",
        start: &[
            ("gait.law", 3.0),
            ("gait.pitch_amplitude", 0.05),
            ("gait.envelope_c1", 0.5),
        ],
        changes: &[(30, "gait.envelope_c2", 1.5)],
    },
    Case {
        name: "law4",
        start: &[
            ("gait.law", 4.0),
            ("gait.curvature[1]", 0.5),
            ("gait.curvature[2]", -1.0),
            ("gait.curvature[3]", 2.0),
            ("gait.curvature[4]", -2.5),
            ("gait.curvature[5]", 3.0),
            ("gait.curvature[6]", -3.5),
            ("gait.curvature[7]", 4.0),
            ("gait.curvature[8]", -1.0),
            ("gait.dive_curvature", 0.2),
        ],
        changes: &[(40, "gait.curvature[4]", 1.5)],
    },
    Case {
        name: "ballast_rolled",
        start: &[
            ("solver.cells", 40.0),
            ("body.ballast_offset", 0.02),
            ("initial.roll", 0.3),
            ("initial.pitch", 0.1),
            ("initial.z", -1.0),
            ("initial.speed", 0.2),
            ("gait.pitch_amplitude", 0.03),
        ],
        changes: &[],
    },
];

/// What a binding (FMI 2 or FMI 3) offers the recording; every call asserts its status.
pub trait Binding {
    /// Instantiated for Co-Simulation, the start values set, initialised from 0.
    fn co_simulation(start: &[(&Variable, f64)]) -> Self;
    /// Instantiated for Model Exchange, the start values set, initialised from 0, in
    /// Continuous-Time Mode.
    fn model_exchange(start: &[(&Variable, f64)]) -> Self;
    fn set_real(&self, vr: u32, value: f64);
    fn do_step(&self, t: f64, h: f64);
    fn reals(&self, vrs: &[u32]) -> Vec<f64>;
    fn states(&self) -> Vec<f64>;
    fn derivatives(&self) -> Vec<f64>;
    fn set_time(&self, t: f64);
    fn set_states(&self, x: &[f64]);
    fn completed_integrator_step(&self);
    fn directional(&self, unknowns: &[u32], knowns: &[u32], seed: &[f64]) -> Vec<f64>;
}

pub fn variable(name: &str) -> &'static Variable {
    variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
}

pub fn real_outputs() -> Vec<u32> {
    variables()
        .iter()
        .filter(|v| v.causality == Causality::Output && v.var_type == VarType::Real)
        .map(|v| v.value_reference)
        .collect()
}

fn line(out: &mut String, case: &str, kind: &str, k: usize, values: &[f64]) {
    let hex: Vec<String> = values
        .iter()
        .map(|v| format!("{:016x}", v.to_bits()))
        .collect();
    writeln!(out, "{case} {kind} {k} {}", hex.join(",")).unwrap();
}

fn starts(case: &Case) -> Vec<(&'static Variable, f64)> {
    case.start
        .iter()
        .map(|&(name, v)| (variable(name), v))
        .collect()
}

/// Every line of one case's recording.
pub fn record_case<B: Binding>(case: &Case) -> String {
    let mut out = String::new();
    let outputs = real_outputs();
    let cs = B::co_simulation(&starts(case));
    line(&mut out, case.name, "cs", 0, &cs.reals(&outputs));
    for k in 0..STEPS {
        for &(_, name, value) in case.changes.iter().filter(|c| c.0 == k) {
            cs.set_real(variable(name).value_reference, value);
        }
        cs.do_step(k as f64 * STEP, STEP);
        if (k + 1) % EVERY == 0 {
            line(&mut out, case.name, "cs", k + 1, &cs.reals(&outputs));
        }
    }
    drop(cs);

    let me = B::model_exchange(&starts(case));
    for k in 0..=EULER_STEPS {
        let dx = me.derivatives();
        line(&mut out, case.name, "me.dx", k, &dx);
        line(&mut out, case.name, "me.y", k, &me.reals(&outputs));
        if k < EULER_STEPS {
            let x: Vec<f64> = me
                .states()
                .iter()
                .zip(&dx)
                .map(|(x, d)| x + EULER_STEP * d)
                .collect();
            me.set_time((k + 1) as f64 * EULER_STEP);
            me.set_states(&x);
            me.completed_integrator_step();
        }
    }
    let states: Vec<u32> = (0..STATES as u32).map(|i| FIRST_STATE + i).collect();
    let derivatives: Vec<u32> = (0..STATES as u32).map(|i| FIRST_DERIVATIVE + i).collect();
    let unknowns: Vec<u32> = derivatives.iter().chain(&outputs).copied().collect();
    let dense: Vec<f64> = (0..STATES).map(|i| ((i + 1) as f64).sin()).collect();
    line(
        &mut out,
        case.name,
        "me.jvp_dense",
        0,
        &me.directional(&unknowns, &states, &dense),
    );
    line(
        &mut out,
        case.name,
        "me.jvp_state",
        0,
        &me.directional(&unknowns, &states[10..11], &[1.0]),
    );
    let turn = variable("gait.turn_curvature").value_reference;
    line(
        &mut out,
        case.name,
        "me.jvp_input",
        0,
        &me.directional(&unknowns, &[turn], &[1.0]),
    );
    out
}

/// The recording of every case.
pub fn record<B: Binding>() -> String {
    CASES.iter().map(record_case::<B>).collect()
}

/// Names the values of a line, for the failure message.
fn value_name(kind: &str, index: usize) -> String {
    let outputs = real_outputs();
    let name_of = |vr: u32| {
        variables()
            .iter()
            .find(|v| v.value_reference == vr)
            .map_or("?", |v| v.name)
    };
    match kind {
        "me.dx" => format!("derivative {index}"),
        "cs" | "me.y" => name_of(outputs[index]).to_string(),
        _ if index < STATES => format!("d derivative {index}"),
        _ => format!("d {}", name_of(outputs[index - STATES])),
    }
}

/// Compares a new recording with the fixture (or rewrites the fixture when asked).
pub fn check(now: &str, binding: &str) {
    if std::env::var_os("EELSWIMMER_RECORD_OUTPUTS").is_some() {
        std::fs::write(FIXTURE, now).unwrap();
        panic!(
            "rewrote {FIXTURE}: review and commit it, then run without EELSWIMMER_RECORD_OUTPUTS"
        );
    }
    let recorded = std::fs::read_to_string(FIXTURE).unwrap_or_else(|e| panic!("{FIXTURE}: {e}"));
    let (old, new): (Vec<&str>, Vec<&str>) = (recorded.lines().collect(), now.lines().collect());
    assert_eq!(
        old.len(),
        new.len(),
        "{binding}: line count against {FIXTURE}"
    );
    let mut differences = Vec::new();
    for (o, n) in old.iter().zip(&new) {
        if o == n {
            continue;
        }
        let (ow, nw): (Vec<&str>, Vec<&str>) = (o.split(' ').collect(), n.split(' ').collect());
        assert_eq!(ow[..3], nw[..3], "{binding}: the lines' order changed");
        let decode = |h: &str| f64::from_bits(u64::from_str_radix(h, 16).unwrap());
        let (ov, nv): (Vec<&str>, Vec<&str>) =
            (ow[3].split(',').collect(), nw[3].split(',').collect());
        assert_eq!(
            ov.len(),
            nv.len(),
            "{binding}: {} {} {}: value count",
            ow[0],
            ow[1],
            ow[2]
        );
        for (i, (a, b)) in ov.iter().zip(&nv).enumerate().filter(|(_, (a, b))| a != b) {
            differences.push(format!(
                "{} {} {}: {} recorded {:e}, now {:e}",
                ow[0],
                ow[1],
                ow[2],
                value_name(ow[1], i),
                decode(a),
                decode(b)
            ));
        }
    }
    assert!(
        differences.is_empty(),
        "{binding}: {} values differ from {FIXTURE} (first 20):\n{}",
        differences.len(),
        differences
            .iter()
            .take(20)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
}
