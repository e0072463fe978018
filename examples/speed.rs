//! Simulated seconds per wall second of the paper's initial gait at default
//! settings (N = 100, rel_tol 1e-6, max step 0.05 s), and of the 3-D helix gait
//! (yaw and pitch waves of 0.08 m, a quarter period apart), best of 5 runs of 100 s;
//! "10 ms, past" with `solver.step_past_communication_points`:
//! `cargo run --release --example speed [cells]`.
use eelswimmer::{GaitInputs, Params, Swimmer};
use std::time::Instant;

fn main() {
    let cells = std::env::args()
        .nth(1)
        .map_or(100, |a| a.parse().expect("a number of cells"));
    let mut params = Params::default();
    params.solver.cells = cells;
    let helix = GaitInputs {
        pitch_amplitude: 0.08,
        pitch_phase: std::f64::consts::FRAC_PI_2,
        ..GaitInputs::default()
    };
    let mut past = params.clone();
    past.solver.step_past_communication_points = true;
    for (gait_label, gait) in [("planar", GaitInputs::default()), ("helix", helix)] {
        for (label, interval) in [
            ("one call", 100.0),
            ("0.5 s steps", 0.5),
            ("10 ms steps", 0.01),
        ] {
            run(&params, gait, gait_label, label, interval);
        }
        run(&past, gait, gait_label, "10 ms, past", 0.01);
    }
}

fn run(params: &Params, gait: GaitInputs, gait_label: &str, label: &str, interval: f64) {
    let cells = params.solver.cells;
    {
        let best = (0..5)
            .map(|_| {
                let mut s = Swimmer::new(params.clone(), gait).expect("valid");
                let start = Instant::now();
                let steps = (100.0 / interval) as usize;
                for k in 1..=steps {
                    s.advance_to(k as f64 * interval).expect("integrates");
                }
                start.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min);
        println!(
            "{gait_label:6} N = {cells}, {label:12}: {:7.0} simulated s per wall s ({:.1} ms per 100 s)",
            100.0 / best,
            best * 1e3
        );
    }
}
