//! The cost of a directional derivative in right-hand sides (the target: at most 3),
//! counted in instructions by callgrind so that the machine's load does not matter
//! (docs/speed-baseline.md):
//!
//! ```text
//! cargo build --release --example dd_count
//! valgrind --tool=callgrind --callgrind-out-file=dd.out target/release/examples/dd_count
//! callgrind_annotate --inclusive=yes dd.out | grep dd_count::
//! ```
//!
//! Each counted function runs [`REPS`] evaluations at the same state of the helix gait
//! (both bending planes, N = 100; mid-swim at t = 5 s, or at the straight start with
//! `dd_count 0`; the paper's planar gait with `EEL_GAIT=planar`): plain right-hand sides, and dual
//! evaluations (`Tangent::directional`) seeded on every state at once, on one head
//! state (V0_x), on one shape state (the phase), on one input (the yaw amplitude), and
//! on each state alone in turn (a linearisation's columns).
//! The ratio is the inclusive count of a dual function over that of `plain`.
use std::hint::black_box;

use eelswimmer::model::dynamics::{Dynamics, State, state};
use eelswimmer::model::gait::{self, N_FILTERS};
use eelswimmer::model::swimmer::{Tangent, TangentOf};
use eelswimmer::{GaitInputs, Params, Swimmer};

/// Evaluations per counted function: three per state, so that one Jacobian column
/// per state, three times over ([`dual_each_state_alone`]), is as many evaluations.
const REPS: usize = 3 * state::LEN;

struct Point {
    params: Params,
    y: State,
    u: [f64; N_FILTERS],
}

#[inline(never)]
fn plain(p: &Point) {
    let mut dynamics = Dynamics::<f64>::new(&p.params);
    let mut dy = [0.0; state::LEN];
    for _ in 0..REPS {
        black_box(dynamics.evaluate(black_box(&p.y), &p.u, &mut dy));
    }
}

fn dual(p: &Point, seed_y: &State, seed_u: &[f64; N_FILTERS]) {
    let mut tangent = Tangent::new(&p.params);
    for _ in 0..REPS {
        black_box(tangent.directional(
            black_box(&p.y),
            &p.u,
            seed_y,
            seed_u,
            TangentOf::DerivativesAndOutputs,
        ));
    }
}

#[inline(never)]
fn dual_every_state(p: &Point) {
    dual(p, &[1.0; state::LEN], &[0.0; N_FILTERS]);
}

#[inline(never)]
fn dual_head_velocity(p: &Point) {
    let mut seed = [0.0; state::LEN];
    seed[state::VELOCITY] = 1.0;
    dual(p, &seed, &[0.0; N_FILTERS]);
}

#[inline(never)]
fn dual_phase(p: &Point) {
    let mut seed = [0.0; state::LEN];
    seed[state::PHASE] = 1.0;
    dual(p, &seed, &[0.0; N_FILTERS]);
}

/// A linearisation's columns: each state seeded alone, three times over. At a planar
/// state the in-plane columns keep the body in its plane (`dynamics::in_plane`).
#[inline(never)]
fn dual_each_state_alone(p: &Point) {
    let mut tangent = Tangent::new(&p.params);
    for i in 0..state::LEN {
        let mut seed = [0.0; state::LEN];
        seed[i] = 1.0;
        for _ in 0..REPS / state::LEN {
            black_box(tangent.directional(
                black_box(&p.y),
                &p.u,
                &seed,
                &[0.0; N_FILTERS],
                TangentOf::DerivativesAndOutputs,
            ));
        }
    }
}

#[inline(never)]
fn dual_amplitude_input(p: &Point) {
    let mut seed = [0.0; N_FILTERS];
    seed[gait::AMPLITUDE] = 1.0;
    dual(p, &[0.0; state::LEN], &seed);
}

fn main() {
    let params = Params::default();
    let inputs = match std::env::var("EEL_GAIT").as_deref() {
        Ok("planar") => GaitInputs::default(),
        _ => GaitInputs {
            pitch_amplitude: 0.08,
            pitch_phase: std::f64::consts::FRAC_PI_2,
            ..GaitInputs::default()
        },
    };
    let time = std::env::args()
        .nth(1)
        .map_or(5.0, |a| a.parse().expect("a time, s"));
    let mut swimmer = Swimmer::new(params.clone(), inputs).expect("valid");
    swimmer.advance_to(time).expect("integrates");
    let p = Point {
        params,
        y: *swimmer.state(),
        u: inputs.to_array(),
    };
    plain(&p);
    dual_every_state(&p);
    dual_head_velocity(&p);
    dual_phase(&p);
    dual_amplitude_input(&p);
    dual_each_state_alone(&p);
    println!("{REPS} evaluations per function at t = {time} s");
}
