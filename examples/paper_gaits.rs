//! The two gaits of the paper's table 1 on the default body, swum until the
//! cycle mean speed changes by less than 0.1 % between cycles (docs/model.md §8),
//! then 40 more cycles: `cargo run --release --example paper_gaits`.
use eelswimmer::model::StabilityCriterion;
use eelswimmer::{GaitInputs, Params, Swimmer};

fn stabilised(gait: GaitInputs) -> (f64, Swimmer) {
    let mut s = Swimmer::new(Params::default(), gait).expect("valid gait");
    let swim = s
        .swim_until_stable(&StabilityCriterion::default())
        .expect("integrates");
    assert!(swim.stable, "not stabilised after {} cycles", swim.cycles);
    let stable_at = s.time();
    s.advance_by(40.0 / gait.frequency).expect("integrates");
    (stable_at, s)
}

fn main() {
    let gaits = [
        (
            "initial (0.08, 3, 1.0, 0.75)",
            GaitInputs::default(),
            (0.62, 0.68, f64::NAN), /* the paper gives no St for it */
        ),
        (
            "optimised (0.06, 3.4, 0.52, 0.65)",
            GaitInputs::paper_optimised(),
            (0.47, 0.77, 0.4),
        ),
    ];
    println!(
        "gait                               | stable at | speed L/s (paper) | eta_f (paper) | St (paper)"
    );
    for (name, gait, paper) in gaits {
        let (stable_at, s) = stabilised(gait);
        let c = s.last_cycle().expect("cycles completed");
        let length = s.params().body.length;
        println!(
            "{name:34} | {stable_at:7.2} s | {:.3} ({:.2})      | {:.3} ({:.2})  | {:.3} ({:.1})",
            c.mean_speed / length,
            paper.0,
            c.efficiency,
            paper.1,
            c.strouhal,
            paper.2
        );
    }
}
