//! Speed of the model alone (the targets in docs/speed-baseline.md), the
//! cost of one right-hand-side evaluation against N, and that of one directional
//! derivative (the target: at most 3 right-hand sides; examples/dd_count.rs counts the
//! same in instructions).
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

use eelswimmer::model::dynamics::{Dynamics, state};
use eelswimmer::model::gait::N_FILTERS;
use eelswimmer::model::swimmer::{Tangent, TangentOf};
use eelswimmer::{GaitInputs, Params, Swimmer};

/// Ten simulated seconds of the paper's initial gait, at 10 ms communication points.
fn ten_seconds(c: &mut Criterion) {
    let mut group = c.benchmark_group("simulate_10s");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(8));
    for cells in [50, 100, 200, 400] {
        let mut params = Params::default();
        params.solver.cells = cells;
        group.bench_with_input(BenchmarkId::new("cells", cells), &params, |b, p| {
            b.iter(|| {
                let mut s = Swimmer::new(p.clone(), GaitInputs::default()).unwrap();
                for k in 1..=1000 {
                    s.advance_to(k as f64 * 0.01).unwrap();
                }
                black_box(s.outputs().head_x)
            })
        });
    }
    group.finish();
}

/// One evaluation of the state derivative with loads and powers, mid-swim.
fn right_hand_side(c: &mut Criterion) {
    let mut group = c.benchmark_group("rhs");
    group
        .sample_size(50)
        .measurement_time(Duration::from_secs(4));
    for cells in [25, 50, 100, 200, 400, 800] {
        let mut params = Params::default();
        params.solver.cells = cells;
        let mut s = Swimmer::new(params.clone(), GaitInputs::default()).unwrap();
        s.advance_to(5.0).unwrap();
        let y = *s.state();
        let targets = GaitInputs::default().to_array();
        let mut dynamics = Dynamics::new(&params);
        let mut dy = [0.0; state::LEN];
        group.throughput(Throughput::Elements(cells as u64));
        group.bench_function(BenchmarkId::new("cells", cells), |b| {
            b.iter(|| black_box(dynamics.evaluate(black_box(&y), &targets, &mut dy)).power_fluid)
        });
    }
    group.finish();
}

/// One plain right-hand side against one directional derivative (a dual evaluation)
/// seeded on every state, and on the head's velocity alone (the shape then stays
/// over f64), mid-swim at N = 100.
fn directional_derivative(c: &mut Criterion) {
    let mut group = c.benchmark_group("directional");
    group
        .sample_size(50)
        .measurement_time(Duration::from_secs(4));
    let params = Params::default();
    let mut s = Swimmer::new(params.clone(), GaitInputs::default()).unwrap();
    s.advance_to(5.0).unwrap();
    let (y, u) = (*s.state(), GaitInputs::default().to_array());
    let mut dynamics = Dynamics::new(&params);
    let mut dy = [0.0; state::LEN];
    group.bench_function("plain_rhs", |b| {
        b.iter(|| black_box(dynamics.evaluate(black_box(&y), &u, &mut dy)).power_fluid)
    });
    let mut tangent = Tangent::new(&params);
    let mut head_velocity = [0.0; state::LEN];
    head_velocity[state::VELOCITY] = 1.0;
    for (name, seed) in [
        ("every_state", [1.0; state::LEN]),
        ("head_velocity", head_velocity),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                let t = tangent.directional(
                    black_box(&y),
                    &u,
                    &seed,
                    &[0.0; N_FILTERS],
                    TangentOf::DerivativesAndOutputs,
                );
                black_box(t.evaluation.power_fluid)
            })
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    ten_seconds,
    right_hand_side,
    directional_derivative
);
criterion_main!(benches);
