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
//! sets N (100 by default). It prints the right-hand sides evaluated, so that the
//! count divided by them and by N is the cost of one right-hand side per cell.
use eelswimmer::{GaitInputs, Params, Swimmer};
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
    let mut swimmer = Swimmer::new(params, gait()).expect("valid");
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
