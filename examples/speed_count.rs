//! One run of the paper's initial gait (N = 100, default tolerances) for counting
//! instructions with callgrind, which, unlike a clock, gives the same count however
//! loaded the machine is (docs/speed-baseline.md):
//!
//! `valgrind --tool=callgrind --toggle-collect='*speed_count*simulate*' \
//!     target/release/examples/speed_count [simulated_s] [communication_step_s]`
//!
//! Without a communication step (or with 0), the whole span is one `advance_to`
//! call. `EEL_GAIT=helix` swims the 3-D gait of the speed target instead (yaw and
//! pitch waves of 0.08 m, the pitch wave a quarter period behind); `EEL_CELLS=n`
//! sets N (100 by default); `EEL_LAW=code` swims that gait law (1 by default) on
//! the same inputs, with K0 = 5 1/m under law 2, Carling's linear envelope under
//! law 3 and a fixed bend under law 4. It prints the right-hand sides evaluated, so
//! that the count divided by them and by N is the cost of one right-hand side per cell.
use eelswimmer::{GaitInputs, GaitLaw, Params, Swimmer};
use std::hint::black_box;

/// The part that is counted (collection is switched on inside this function only).
#[inline(never)]
fn simulate(swimmer: &mut Swimmer, span: f64, step: Option<f64>) {
    match step {
        None => swimmer.advance_to(span).expect("integrates"),
        Some(h) => {
            let steps = (span / h).round() as usize;
            for k in 1..=steps {
                swimmer.advance_to(k as f64 * h).expect("integrates");
            }
        }
    }
}

/// The initial gait, or the helix of `EEL_GAIT=helix`.
fn gait() -> GaitInputs {
    match std::env::var("EEL_GAIT").as_deref() {
        Ok("helix") => GaitInputs {
            pitch_amplitude: 0.08,
            pitch_phase: std::f64::consts::FRAC_PI_2,
            ..GaitInputs::default()
        },
        _ => GaitInputs::default(),
    }
}

/// The law of `EEL_LAW` and the inputs it needs to swim.
fn law(inputs: &mut GaitInputs) -> GaitLaw {
    let code = std::env::var("EEL_LAW").map_or(1, |c| c.parse().expect("EEL_LAW: a law's code"));
    let law = GaitLaw::from_code(code).expect("EEL_LAW: a law's code");
    match code {
        2 => inputs.curvature_amplitude = 5.0,
        3 => (inputs.envelope_c0, inputs.envelope_c1) = (0.03125, 1.0),
        4 => inputs.curvature = [0.0, 1.0, -2.0, 3.0, -3.0, 2.0, -1.0, 0.5],
        _ => {}
    }
    law
}

fn main() {
    let arg = |i: usize| {
        std::env::args()
            .nth(i)
            .map(|a| a.parse::<f64>().expect("a number of seconds"))
    };
    let span = arg(1).unwrap_or(20.0);
    let step = arg(2).filter(|&h| h > 0.0);
    let mut params = Params::default();
    if let Ok(n) = std::env::var("EEL_CELLS") {
        params.solver.cells = n.parse().expect("EEL_CELLS: a number of cells");
    }
    let mut inputs = gait();
    params.gait.law = law(&mut inputs);
    let mut swimmer = Swimmer::new(params, inputs).expect("valid");
    simulate(black_box(&mut swimmer), span, step);
    let o = swimmer.outputs();
    let integrator = swimmer.integrator();
    println!(
        "t = {} s, head.x = {:?} m, cycles = {}, right-hand sides = {} ({} steps, {} rejected)",
        swimmer.time(),
        o.head_x,
        o.cycle_count,
        integrator.evaluations,
        integrator.accepted_steps,
        integrator.rejected_steps
    );
}
