//! Speed of the model alone (issue: at least 1000 simulated seconds per wall
//! second on one core for the paper's initial gait at N = 100, rel_tol 1e-6),
//! and the cost of one right-hand-side evaluation against N.
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

use eelswimmer::model::dynamics::{Dynamics, state};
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

criterion_group!(benches, ten_seconds, right_hand_side);
criterion_main!(benches);
