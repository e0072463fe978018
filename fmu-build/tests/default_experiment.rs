//! The runner fmu-build uses after packaging: drives the packaged FMU through the C
//! API and reports what the model itself computes.
use eelswimmer::Swimmer;
use fmu_build::runner::{LoadedFmu, run_experiment};

#[test]
fn default_experiment_through_the_fmu_reports_what_the_model_computes() {
    let so = fmu_build::cdylib::build_release_cdylib().expect("release build of the library");
    let fmu = fmu_build::fmu_bytes(&std::fs::read(so).unwrap()).unwrap();
    let loaded = LoadedFmu::open(&fmu).unwrap();
    let (start, stop, step) = (0.0, 4.0, 0.01);
    let summary = run_experiment(&loaded, start, stop, step).unwrap();

    let mut swimmer = Swimmer::paper_initial();
    for k in 1..=400 {
        swimmer.advance_to(k as f64 * step).unwrap();
    }
    let o = swimmer.outputs();
    // The FMU ends each step at t_k + h rather than t_(k+1): equal up to rounding.
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
    assert_eq!(summary.steps, 400);
    assert!(
        close(summary.head_x, o.head_x),
        "{} vs {}",
        summary.head_x,
        o.head_x
    );
    assert!(close(summary.head_y, o.head_y));
    assert!(close(summary.mean_speed, o.cycle_mean_speed));
    assert!(close(summary.efficiency, o.cycle_efficiency));
    assert!(close(summary.strouhal, o.cycle_strouhal));
    assert_eq!(summary.cycles, o.cycle_count as i64);
    assert!(summary.cycles >= 3 && summary.head_x > 0.5);
    // body.length = 1 m: body lengths per second equal metres per second.
    assert_eq!(summary.mean_speed_body_lengths, summary.mean_speed);
}
