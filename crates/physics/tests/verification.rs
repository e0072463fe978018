//! The verification cases of docs/model.md §10, plus turning and
//! head-ward waves. Each asserts numbers with its tolerance justified inline.

/// The planar suite runs unchanged on the 3-D model: it reads the horizontal
/// components (and the e3 components of angular quantities) of its 3-D diagnostics.
type Vec2 = [f64; 2];

fn planar(v: [f64; 3]) -> Vec2 {
    [v[0], v[1]]
}

fn dot(a: Vec2, b: Vec2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn sub(a: Vec2, b: Vec2) -> Vec2 {
    [a[0] - b[0], a[1] - b[1]]
}

/// e3 x a.
fn perp(a: Vec2) -> Vec2 {
    [-a[1], a[0]]
}
use eel_physics::{CycleMetrics, StabilityCriterion};
use eel_physics::{GaitInputs, Params, Swimmer};

/// Swims until the cycle mean speed changes by less than 0.1 % between
/// consecutive cycles (docs/model.md §8), at most `max_cycles`.
fn swim_until_stable(params: Params, gait: GaitInputs, max_cycles: u64) -> (Swimmer, CycleMetrics) {
    let mut s = Swimmer::new(params, gait).unwrap();
    let criterion = StabilityCriterion {
        max_cycles,
        ..StabilityCriterion::default()
    };
    let swim = s.swim_until_stable(&criterion).unwrap();
    assert!(swim.stable, "not stabilised after {max_cycles} cycles");
    (s, swim.last)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn rest_body_never_moves() {
    let mut s = Swimmer::new(Params::default(), GaitInputs::at_rest()).unwrap();
    for k in 1..=100 {
        s.advance_to(k as f64 * 0.1).unwrap();
        let o = s.outputs();
        // Exactly zero: nothing but zeros enters the dynamics.
        assert_eq!(
            (o.head_x, o.head_y, o.heading, o.head_vx, o.head_vy),
            (0.0, 0.0, 0.0, 0.0, 0.0)
        );
        assert_eq!(
            (o.power_fluid, o.power_actuation, o.yaw_rate),
            (0.0, 0.0, 0.0)
        );
    }
}

#[test]
fn glide_matches_an_independent_solution_of_the_drag_ode() {
    let mut params = Params::default();
    params.initial.speed = 1.0;
    let mut s = Swimmer::new(params, GaitInputs::at_rest()).unwrap();
    // (m_body + M_a1) du/dt = -F_r(u) by classical RK4 with a step small enough
    // that its own error (~dt^4) is far below the 1e-6 being tested.
    let mass = s.body_mass() + s.head_added_mass();
    let accel = |u: f64| -s.towed_drag(u) / mass;
    let dt = 1e-4;
    let mut u = 1.0;
    let mut reference = vec![1.0];
    for _ in 0..50 {
        for _ in 0..1000 {
            let k1 = accel(u);
            let k2 = accel(u + 0.5 * dt * k1);
            let k3 = accel(u + 0.5 * dt * k2);
            let k4 = accel(u + dt * k3);
            u += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        reference.push(u);
    }
    let mut worst: f64 = 0.0;
    for (k, &expected) in reference.iter().enumerate().skip(1) {
        s.advance_to(k as f64 * 0.1).unwrap();
        worst = worst.max(rel(s.outputs().forward_speed, expected));
    }
    assert!(
        reference[50] < 0.9,
        "the body must have slowed: {}",
        reference[50]
    );
    assert!(worst < 1e-6, "glide speed differs by {worst:e}");
}

#[test]
fn mirrored_gait_mirrors_the_trajectory() {
    let gait = GaitInputs {
        turn_curvature: 0.3,
        ..GaitInputs::default()
    };
    let mirrored = GaitInputs {
        amplitude: -gait.amplitude,
        turn_curvature: -gait.turn_curvature,
        ..gait
    };
    let mut a = Swimmer::new(Params::default(), gait).unwrap();
    let mut b = Swimmer::new(Params::default(), mirrored).unwrap();
    let mut worst: f64 = 0.0;
    for k in 1..=100 {
        a.advance_to(k as f64 * 0.1).unwrap();
        b.advance_to(k as f64 * 0.1).unwrap();
        let (oa, ob) = (a.outputs(), b.outputs());
        for d in [
            oa.head_x - ob.head_x,
            oa.head_y + ob.head_y,
            oa.heading + ob.heading,
            oa.tail_y + ob.tail_y,
        ] {
            worst = worst.max(d.abs());
        }
    }
    // Round-off only: the one asymmetry is sin(-pi) = -1.2e-16 in the initial frame.
    assert!(a.outputs().heading.abs() > 1.0, "the gait must turn");
    assert!(worst < 1e-9, "mirror mismatch {worst:e}");
}

fn conservative_params() -> Params {
    let mut p = Params::default();
    p.hydro.tail_force = false;
    p.hydro.cd2 = 0.0;
    p.hydro.cp = 0.0;
    p.hydro.cf_laminar = 0.0;
    p.hydro.cf_turbulent = 0.0;
    p.hydro.k_axial = 0.0;
    p.solver.rel_tol = 1e-10;
    p.solver.abs_tol = 1e-13;
    // Launch it with a forward speed, offset from the origin, so both impulses are non-zero.
    p.initial.speed = 0.5;
    p.initial.y = 0.3;
    p
}

/// Largest drift over 10 s of linear and angular impulse, relative to their initial sizes.
fn impulse_drift(params: Params) -> (f64, f64) {
    let mut s = Swimmer::new(params, GaitInputs::default()).unwrap();
    let (p0, l0) = s.impulse();
    let (mut dp, mut dl): (f64, f64) = (0.0, 0.0);
    for k in 1..=500 {
        s.advance_to(k as f64 * 0.02).unwrap();
        let (p, l) = s.impulse();
        let diff = sub(planar(p), planar(p0));
        dp = dp.max(dot(diff, diff).sqrt());
        dl = dl.max((l[2] - l0[2]).abs());
    }
    (dp / dot(planar(p0), planar(p0)).sqrt(), dl / l0[2].abs())
}

#[test]
fn impulse_is_conserved_without_dissipation_tail_force_or_axial_added_mass() {
    let (dp, dl) = impulse_drift(conservative_params());
    // Integrator tolerance 1e-10: drift measured 7e-11 (linear), 4e-10 (angular).
    assert!(dp < 3e-9 && dl < 3e-9, "linear {dp:e}, angular {dl:e}");
}

#[test]
fn axial_added_mass_of_the_head_breaks_impulse_conservation() {
    // F_rH is not the rate of change of a momentum (docs/model.md §10, case 4).
    let mut p = conservative_params();
    p.hydro.k_axial = 0.32;
    let (dp, _) = impulse_drift(p);
    assert!(dp > 1e-4, "linear drift {dp:e}");
}

#[test]
fn actuation_power_balances_kinetic_energy_rate_and_fluid_power() {
    for cells in [40, 100] {
        let mut p = Params::default();
        p.solver.cells = cells;
        let mut s = Swimmer::new(p, GaitInputs::default()).unwrap();
        let (mut worst, mut scale): (f64, f64) = (0.0, 0.0);
        for k in 1..=400 {
            s.advance_to(k as f64 * 0.025).unwrap();
            let (o, d) = (s.outputs(), s.diagnostics());
            worst = worst
                .max((d.internal_power - d.evaluation.kinetic_energy_rate - o.power_fluid).abs());
            scale = scale.max(o.power_actuation.abs());
        }
        // The sweep's C(X) is the exact generalised force of the discrete shape, so the
        // balance holds to round-off at any N (measured ~4e-15), better than the
        // second-order bound docs/model.md §7 allows.
        assert!(
            worst < 1e-10 * scale,
            "N = {cells}: residual {worst:e} of {scale:e}"
        );
    }
}

#[test]
fn cycle_means_of_actuation_and_fluid_power_agree_once_stable() {
    // 80 periods: well past the 0.1 % criterion, so the cycle's change of kinetic
    // energy (their exact difference) has all but vanished.
    let mut s = Swimmer::paper_initial();
    s.advance_to(60.3).unwrap();
    let c = *s.last_cycle().unwrap();
    assert!(
        rel(c.mean_actuation_power, c.mean_power) < 1e-3,
        "{} vs {}",
        c.mean_actuation_power,
        c.mean_power
    );
}

#[test]
fn the_sweep_returns_the_nose_loads_and_no_moment_at_the_nose() {
    let mut s = Swimmer::paper_initial();
    for k in 1..=50 {
        s.advance_to(k as f64 * 0.1).unwrap();
        let d = s.diagnostics();
        let n_err = sub(
            planar(d.internal_force_at_nose),
            planar(d.evaluation.nose_force.to_array()),
        );
        let scale = s
            .outputs()
            .bending
            .iter()
            .fold(0.0f64, |m, c| m.max(c.abs()));
        assert!(
            dot(n_err, n_err).sqrt() < 1e-12,
            "N(0) - (F_rH + F_vH) = {n_err:?}"
        );
        assert!(
            d.moment_at_nose[2].abs() < 1e-12 * scale.max(1.0),
            "C(0) = {}",
            d.moment_at_nose[2]
        );
    }
}

#[test]
fn results_converge_in_the_number_of_cells() {
    let metrics = |cells| {
        let mut p = Params::default();
        p.solver.cells = cells;
        swim_until_stable(p, GaitInputs::default(), 200).1
    };
    let (c100, c200, c800) = (metrics(100), metrics(200), metrics(800));
    // docs/model.md §9: N = 100 within 0.5 % of N = 800.
    assert!(
        rel(c100.mean_speed, c800.mean_speed) < 5e-3,
        "{} vs {}",
        c100.mean_speed,
        c800.mean_speed
    );
    assert!(
        rel(c100.efficiency, c800.efficiency) < 5e-3,
        "{} vs {}",
        c100.efficiency,
        c800.efficiency
    );
    assert!(rel(c200.mean_speed, c800.mean_speed) < rel(c100.mean_speed, c800.mean_speed));
}

#[test]
fn results_converge_in_the_integrator_tolerance() {
    let metrics = |rel_tol: f64, max_step: f64| {
        let mut p = Params::default();
        p.solver.rel_tol = rel_tol;
        p.solver.abs_tol = rel_tol * 1e-3;
        p.solver.max_step = max_step;
        let mut s = Swimmer::new(p, GaitInputs::default()).unwrap();
        // Not a multiple of the period: which cycle is last must not hinge on round-off.
        s.advance_to(30.3).unwrap();
        *s.last_cycle().unwrap()
    };
    let reference = metrics(1e-11, 0.05);
    let mut errors = Vec::new();
    for rel_tol in [1e-4, 1e-6, 1e-8] {
        // max_step large enough that the tolerance, not the cap, sets the step.
        let c = metrics(rel_tol, 1.0);
        errors.push(
            rel(c.mean_speed, reference.mean_speed).max(rel(c.efficiency, reference.efficiency)),
        );
    }
    // Below 1e-5 the error of the cycle metrics is no longer monotone in the
    // tolerance: it sits at the 1e-7 to 1e-5 level with the sign changing (measured
    // with DOPRI5's PI step control: 3.1e-4 at 1e-4, 8.4e-6 at 1e-5, 5.8e-6 at 1e-6,
    // 2.9e-6 at 1e-7, 5.5e-7 at 1e-8; the elementary controller gave 4.0e-4, 2.1e-5,
    // 5.2e-7, 3.0e-6, 1.1e-6), so the test asks for the large drop from 1e-4 and for
    // both tighter tolerances to stay within that level.
    assert!(
        errors[0] > 30.0 * errors[1] && errors[0] > 30.0 * errors[2],
        "{errors:?}"
    );
    assert!(errors[1] < 1e-5 && errors[2] < 1e-5, "{errors:?}");
    let default = metrics(1e-6, 0.05);
    // The defaults (1e-6, max step 0.05 s) are within 1e-4 of the converged answer on a
    // still-accelerating swimmer (measured 2e-5).
    assert!(rel(default.mean_speed, reference.mean_speed) < 1e-4);
}

#[test]
fn paper_table_one_trends_hold() {
    let (_, initial) = swim_until_stable(Params::default(), GaitInputs::default(), 200);
    let (_, optimised) = swim_until_stable(Params::default(), GaitInputs::paper_optimised(), 200);
    // Body length 1 m, so m/s = L/s.
    assert!(
        optimised.mean_speed < initial.mean_speed,
        "slower: {optimised:?} vs {initial:?}"
    );
    assert!(optimised.efficiency > initial.efficiency, "more efficient");
    for c in [initial, optimised] {
        assert!(
            (0.3..=1.0).contains(&c.mean_speed),
            "speed {}",
            c.mean_speed
        );
        assert!((0.2..=0.5).contains(&c.strouhal), "St {}", c.strouhal);
    }
}

#[test]
fn positive_turn_curvature_turns_clockwise_at_a_steady_rate() {
    let gait = GaitInputs {
        turn_curvature: 0.5,
        ..GaitInputs::default()
    };
    let mut s = Swimmer::new(Params::default(), gait).unwrap();
    let period = 0.75;
    s.advance_to(20.0 * period).unwrap();
    let mut turns = Vec::new();
    for k in 21..=30 {
        let before = s.outputs().heading;
        s.advance_to(k as f64 * period).unwrap();
        turns.push(s.outputs().heading - before);
    }
    let mean = turns.iter().sum::<f64>() / turns.len() as f64;
    // Convention (docs/model.md): K_turn > 0 is a curvature about +e3, which bends the
    // tail to the nose's right; the swimmer then turns clockwise: the heading decreases.
    assert!(mean < -0.1, "heading change per cycle {mean}");
    for t in &turns {
        assert!(rel(*t, mean) < 0.02, "unsteady turn: {turns:?}");
    }
}

#[test]
fn a_headward_wave_swims_far_slower_than_a_tailward_one() {
    let (_, forward) = swim_until_stable(Params::default(), GaitInputs::default(), 200);
    let backward_gait = GaitInputs {
        frequency: -GaitInputs::default().frequency,
        ..GaitInputs::default()
    };
    let (s, backward) = swim_until_stable(Params::default(), backward_gait, 200);
    assert!(
        backward.mean_speed < 0.5 * forward.mean_speed,
        "{} vs {}",
        backward.mean_speed,
        forward.mean_speed
    );
    // It still creeps head-first: the tail's thrust <(1/2) m_a2 (h_t^2 - U^2 h_X^2)> stays
    // positive at low speed whichever way the wave runs; its efficiency collapses.
    assert!(s.outputs().forward_speed > 0.0);
    assert!(backward.efficiency < 0.1 * forward.efficiency);
}

/// Lighthill's small-amplitude tail formulas vs the model over one stabilised period.
struct TailBalance {
    thrust_model: f64,
    thrust_lighthill: f64,
    wake_model: f64,
    wake_lighthill: f64,
}

fn tail_balance(amplitude: f64) -> TailBalance {
    let gait = GaitInputs {
        amplitude,
        ..GaitInputs::default()
    };
    let mut params = Params::default();
    params.initial.speed = 0.2;
    let (mut s, _) = swim_until_stable(params, gait, 400);
    let period = 1.0 / gait.frequency;
    let (t0, samples) = (s.time(), 400);
    let mut record = Vec::new();
    for k in 1..=samples {
        s.advance_to(t0 + k as f64 * period / samples as f64)
            .unwrap();
        let (o, d) = (s.outputs(), s.diagnostics());
        record.push((
            [o.head_x, o.head_y],
            planar(d.evaluation.tail_force.to_array()),
            planar(d.tail_velocity),
            planar(d.tail_tangent),
        ));
    }
    let travel = sub(record[samples - 1].0, [record[0].0[0], record[0].0[1]]);
    let speed = dot(travel, travel).sqrt() / (period * (samples - 1) as f64 / samples as f64);
    let e: Vec2 = [
        travel[0] / dot(travel, travel).sqrt(),
        travel[1] / dot(travel, travel).sqrt(),
    ];
    let n = perp(e);
    let m = s.tail_added_mass();
    let mut b = TailBalance {
        thrust_model: 0.0,
        thrust_lighthill: 0.0,
        wake_model: 0.0,
        wake_lighthill: 0.0,
    };
    for (_, force, vel, t1) in &record {
        let h_t = dot(*vel, n);
        // X runs from head to tail, i.e. along -e.
        let h_x = dot(*t1, n) / -dot(*t1, e);
        let w = h_t + speed * h_x;
        b.thrust_model += dot(*force, e);
        b.thrust_lighthill += 0.5 * m * (h_t * h_t - speed * speed * h_x * h_x);
        b.wake_model += -dot(*force, *vel);
        b.wake_lighthill += 0.5 * m * speed * w * w;
    }
    b
}

#[test]
fn small_amplitude_tail_loads_approach_lighthill_elongated_body_theory() {
    let errors: Vec<(f64, f64)> = [0.02, 0.005]
        .iter()
        .map(|&a| {
            let b = tail_balance(a);
            (
                rel(b.thrust_model, b.thrust_lighthill),
                rel(b.wake_model, b.wake_lighthill),
            )
        })
        .collect();
    // Measured: thrust 0.26 % -> 0.03 %, wake power 3.1 % -> 1.1 % as A goes 0.02 -> 0.005 m.
    assert!(
        errors[1].0 < errors[0].0 && errors[1].1 < errors[0].1,
        "{errors:?}"
    );
    assert!(errors[1].0 < 0.02 && errors[1].1 < 0.02, "{errors:?}");
}

#[test]
fn snapshot_restore_continues_bit_identically() {
    let mut straight = Swimmer::paper_initial();
    straight.advance_to(3.0).unwrap();
    let json = serde_json::to_string(&straight.snapshot()).unwrap();
    straight.advance_to(6.0).unwrap();
    let mut resumed = Swimmer::from_snapshot(&serde_json::from_str(&json).unwrap()).unwrap();
    resumed.advance_to(6.0).unwrap();
    assert_eq!(straight.outputs(), resumed.outputs());
    assert_eq!(straight.state(), resumed.state());
}
