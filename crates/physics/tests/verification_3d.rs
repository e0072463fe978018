//! The checks of docs/model.md §3-D 9 (the planar reduction's agreement with
//! the planar core is pinned by the FMU-level fixtures in tests/planar_fixtures.rs),
//! plus the water current's Galilean invariance and Froude-Krylov force, and exact
//! directional derivatives through the right-hand side. Tolerances are justified inline.
use eel_physics::dynamics::{Dynamics, state};
use eel_physics::gait::N_FILTERS;
use eel_physics::math::Real;
use eel_physics::{GaitInputs, GaitLaw, Outputs, Params, Swimmer};
use num_dual::Dual64;
use std::f64::consts::{FRAC_PI_2, PI};

type V3 = [f64; 3];

fn norm(v: V3) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn head(o: &Outputs) -> V3 {
    [o.head_x, o.head_y, o.head_z]
}

/// The genuinely 3-D gait of the checks: a yaw and a pitch wave of equal
/// amplitude, the pitch wave a quarter period behind.
fn helix_gait() -> GaitInputs {
    GaitInputs {
        pitch_amplitude: 0.08,
        pitch_phase: FRAC_PI_2,
        ..GaitInputs::default()
    }
}

fn tight(mut p: Params) -> Params {
    p.solver.rel_tol = 1e-12;
    p.solver.abs_tol = 1e-14;
    p
}

fn no_gravity() -> Params {
    let mut p = Params::default();
    p.fluid.gravity = 0.0;
    p
}

/// Outputs every `dt` up to `t_end`.
fn record(params: Params, inputs: GaitInputs, t_end: f64, dt: f64) -> Vec<Outputs> {
    let mut s = Swimmer::new(params, inputs).unwrap();
    let steps = (t_end / dt).round() as usize;
    let mut out = vec![*s.outputs()];
    for k in 1..=steps {
        s.advance_to(k as f64 * dt).unwrap();
        out.push(*s.outputs());
    }
    out
}

#[test]
fn a_planar_gait_stays_in_the_horizontal_plane_to_round_off() {
    let inputs = GaitInputs {
        turn_curvature: 0.4,
        ..GaitInputs::default()
    };
    for o in record(Params::default(), inputs, 8.0, 0.1) {
        // Nothing vertical is ever non-zero: the vertical components are products of
        // exact zeros (K2 = 0, t3 = e3), so they stay exactly 0.
        let vertical = [o.head_z, o.head_vz, o.tail_z, o.com_z, o.pitch, o.roll];
        assert!(
            vertical.iter().all(|v| v.abs() < 1e-15),
            "{vertical:?} at {}",
            o.time
        );
        assert!(
            o.pitch_bending
                .iter()
                .chain(&o.torsion)
                .all(|v| v.abs() < 1e-12)
        );
    }
}

/// Rotates v by the Z-Y-X angles of docs/model.md §3-D 1: Rz(yaw) Ry(-pitch) Rx(roll) v.
fn rotate(v: V3, yaw: f64, pitch: f64, roll: f64) -> V3 {
    let rx = |v: V3, a: f64| {
        [
            v[0],
            a.cos() * v[1] - a.sin() * v[2],
            a.sin() * v[1] + a.cos() * v[2],
        ]
    };
    let ry = |v: V3, a: f64| {
        [
            a.cos() * v[0] + a.sin() * v[2],
            v[1],
            -a.sin() * v[0] + a.cos() * v[2],
        ]
    };
    let rz = |v: V3, a: f64| {
        [
            a.cos() * v[0] - a.sin() * v[1],
            a.sin() * v[0] + a.cos() * v[1],
            v[2],
        ]
    };
    rz(ry(rx(v, roll), -pitch), yaw)
}

#[test]
fn the_rotated_problem_gives_the_rotated_motion() {
    // Gravity off: then no direction is special, and a 3-D gait started in any attitude
    // makes the same motion, rotated. The two runs integrate different state components
    // (rotated positions, another quaternion), but the error control measures each
    // vector and the quaternion by its norm, which the rotation keeps: so both take the
    // same steps, and they agree to round-off. (Scaled component by component, the
    // steps differ and they agreed only to the integration error, 8e-10 of the path
    // at rel_tol 1e-12.) At rel_tol 1e-9 the error estimate is still well above
    // round-off; much tighter, round-off decides some steps and the sequences part.
    let (yaw, pitch, roll) = (0.7, 0.4, -1.1);
    let mut p = no_gravity();
    p.solver.rel_tol = 1e-9;
    p.solver.abs_tol = 1e-12;
    p.initial.speed = 0.3;
    let reference = record(p.clone(), helix_gait(), 6.0, 0.2);
    p.initial.heading = yaw;
    p.initial.pitch = pitch;
    p.initial.roll = roll;
    let rotated = record(p, helix_gait(), 6.0, 0.2);
    let scale = reference.iter().map(|o| norm(head(o))).fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for (a, b) in reference.iter().zip(&rotated) {
        let expected = rotate(head(a), yaw, pitch, roll);
        worst = worst.max(norm(sub(head(b), expected)) / scale);
        let (ta, tb) = (
            [a.tail_x, a.tail_y, a.tail_z],
            [b.tail_x, b.tail_y, b.tail_z],
        );
        worst = worst.max(norm(sub(tb, rotate(ta, yaw, pitch, roll))) / scale);
        assert!(
            (a.cycle_mean_speed - b.cycle_mean_speed).abs() < 1e-12 * a.cycle_mean_speed.max(1e-3)
        );
    }
    println!("rotation covariance: largest |r_rotated - Q r| / max |r| = {worst:e}");
    assert!(worst < 1e-12, "{worst}");
}

#[test]
fn a_rolled_body_swims_in_the_vertical_plane_as_the_upright_one_in_the_horizontal() {
    // initial.roll = pi/2 (left side up): the yaw gait bends the body in the vertical
    // plane; Rx(pi/2) maps e2 to e3, so head.z of the rolled body is head.y of the upright.
    let p = tight(no_gravity());
    let gait = GaitInputs {
        turn_curvature: 0.3,
        ..GaitInputs::default()
    };
    let upright = record(p.clone(), gait, 5.0, 0.25);
    let mut rolled_params = p.clone();
    rolled_params.initial.roll = FRAC_PI_2;
    let rolled = record(rolled_params, gait, 5.0, 0.25);
    // The same vertical motion from the upright body with a and b exchanged, bending
    // in its own (t1, t3) plane: law 1 with B = -A, and K_dive = K_turn.
    let mut exchanged = p;
    let b = &mut exchanged.body;
    (b.head_half_width, b.head_half_height) = (b.head_half_height, b.head_half_width);
    (b.tail_half_width, b.tail_half_height) = (b.tail_half_height, b.tail_half_width);
    let pitch_gait = GaitInputs {
        amplitude: 0.0,
        turn_curvature: 0.0,
        pitch_amplitude: -gait.amplitude,
        dive_curvature: gait.turn_curvature,
        ..gait
    };
    let pitched = record(exchanged, pitch_gait, 5.0, 0.25);
    let scale = upright.iter().map(|o| norm(head(o))).fold(0.0, f64::max);
    let (mut rolled_err, mut pitched_err): (f64, f64) = (0.0, 0.0);
    for ((u, r), q) in upright.iter().zip(&rolled).zip(&pitched) {
        let expected = [u.head_x, 0.0, u.head_y];
        rolled_err = rolled_err.max(norm(sub(head(r), expected)) / scale);
        pitched_err = pitched_err.max(norm(sub(head(q), head(r))) / scale);
    }
    println!("rolled vs upright {rolled_err:e}, exchanged pitch gait vs rolled {pitched_err:e}");
    assert!(
        rolled_err < 1e-7 && pitched_err < 1e-7,
        "{rolled_err} {pitched_err}"
    );
    assert!(
        upright.last().unwrap().head_y.abs() > 0.1,
        "the gait must turn"
    );
}

#[test]
fn law_two_pitch_gait_matches_the_rolled_yaw_gait() {
    let mut p = tight(no_gravity());
    p.gait.law = GaitLaw::CurvatureWave;
    let gait = GaitInputs {
        curvature_amplitude: 3.0,
        alpha: 1.0,
        ..GaitInputs::default()
    };
    let mut rolled_params = p.clone();
    rolled_params.initial.roll = FRAC_PI_2;
    let rolled = record(rolled_params, gait, 4.0, 0.25);
    let b = &mut p.body;
    (b.head_half_width, b.head_half_height) = (b.head_half_height, b.head_half_width);
    (b.tail_half_width, b.tail_half_height) = (b.tail_half_height, b.tail_half_width);
    let pitch_gait = GaitInputs {
        curvature_amplitude: 0.0,
        pitch_curvature_amplitude: 3.0,
        ..gait
    };
    let pitched = record(p, pitch_gait, 4.0, 0.25);
    let scale = rolled.iter().map(|o| norm(head(o))).fold(0.0, f64::max);
    let worst = rolled
        .iter()
        .zip(&pitched)
        .map(|(r, q)| norm(sub(head(q), head(r))) / scale)
        .fold(0.0, f64::max);
    assert!(worst < 1e-7, "{worst}");
}

fn conservative(mut p: Params) -> Params {
    p.hydro.tail_force = false;
    p.hydro.cd2 = 0.0;
    p.hydro.cp = 0.0;
    p.hydro.cf_laminar = 0.0;
    p.hydro.cf_turbulent = 0.0;
    p.hydro.k_axial = 0.0;
    p.fluid.gravity = 0.0;
    p.solver.rel_tol = 1e-10;
    p.solver.abs_tol = 1e-12;
    p.initial.speed = 0.4;
    p.initial.z = 0.2;
    p
}

#[test]
fn impulse_is_conserved_for_a_three_dimensional_gait_without_dissipation() {
    let mut s = Swimmer::new(conservative(Params::default()), helix_gait()).unwrap();
    let (p0, l0) = s.impulse();
    let (mut dp, mut dl): (f64, f64) = (0.0, 0.0);
    for k in 1..=250 {
        s.advance_to(k as f64 * 0.02).unwrap();
        let (p, l) = s.impulse();
        dp = dp.max(norm(sub(p, p0)));
        dl = dl.max(norm(sub(l, l0)));
    }
    let (dp, dl) = (dp / norm(p0), dl / norm(l0));
    println!("impulse drift over 5 s: linear {dp:e}, angular {dl:e} (relative)");
    // The integrator's relative tolerance is 1e-10: drift of that order.
    assert!(dp < 1e-8 && dl < 1e-8, "{dp} {dl}");
    // The body really moved in 3-D.
    let o = s.outputs();
    assert!(o.pitch.abs() > 1e-3 || (o.head_z - 0.2).abs() > 1e-3);
}

#[test]
fn energy_balances_at_every_instant_with_gravity_ballast_and_a_heavy_body() {
    let mut p = Params::default();
    p.body.density = 1050.0;
    p.initial.roll = 0.2;
    let mut s = Swimmer::new(p, helix_gait()).unwrap();
    let mut worst: f64 = 0.0;
    let mut scale: f64 = 0.0;
    for k in 1..=120 {
        s.advance_to(k as f64 * 0.05).unwrap();
        let (d, e) = (s.diagnostics(), s.diagnostics().evaluation);
        // The sweep's power against the balance, which the evaluation's P_act is.
        let residual = d.internal_power - (e.kinetic_energy_rate + e.power_fluid - e.power_gravity);
        assert_eq!(
            e.power_actuation,
            e.kinetic_energy_rate + e.power_fluid - e.power_gravity
        );
        worst = worst.max(residual.abs());
        scale = scale
            .max(e.power_actuation.abs())
            .max(e.power_gravity.abs());
    }
    println!("energy balance: largest |P_act - (dKE/dt + P_f - P_g)| = {worst:e} of {scale:e} W");
    // Exact for the discrete model: only round-off remains.
    assert!(worst < 1e-12 * scale, "{worst} of {scale}");
}

#[test]
fn the_sweep_returns_the_nose_loads_and_no_moment_at_the_nose_in_three_dimensions() {
    let mut s = Swimmer::new(Params::default(), helix_gait()).unwrap();
    for k in 1..=40 {
        s.advance_to(k as f64 * 0.1).unwrap();
        let d = s.diagnostics();
        let n_err = norm(sub(
            d.internal_force_at_nose,
            d.evaluation.nose_force.to_array(),
        ));
        let o = s.outputs();
        let scale = o
            .bending
            .iter()
            .chain(&o.pitch_bending)
            .fold(0.0f64, |m, c| m.max(c.abs()));
        assert!(n_err < 1e-12, "N(0) - (F_rH + F_vH) = {n_err}");
        assert!(
            norm(d.moment_at_nose) < 1e-12 * scale.max(1.0),
            "C(0) = {:?}",
            d.moment_at_nose
        );
    }
}

#[test]
fn mirrored_gaits_mirror_the_motion_in_both_planes() {
    let gait = GaitInputs {
        dive_curvature: 0.2,
        turn_curvature: -0.1,
        ..helix_gait()
    };
    // Vertical mirror (z -> -z) needs gravity off: gravity and the ballast point down.
    let p = no_gravity();
    let a = record(p.clone(), gait, 4.0, 0.2);
    let vertical = GaitInputs {
        pitch_amplitude: -gait.pitch_amplitude,
        dive_curvature: -gait.dive_curvature,
        ..gait
    };
    let b = record(p, vertical, 4.0, 0.2);
    // Horizontal mirror (y -> -y) holds with gravity.
    let c = record(Params::default(), gait, 4.0, 0.2);
    let horizontal = GaitInputs {
        amplitude: -gait.amplitude,
        turn_curvature: -gait.turn_curvature,
        ..gait
    };
    let d = record(Params::default(), horizontal, 4.0, 0.2);
    for ((a, b), (c, d)) in a.iter().zip(&b).zip(c.iter().zip(&d)) {
        // The mirrored problem integrates the same numbers with some signs flipped, so
        // the step sequences are identical and the agreement is to round-off.
        let v = [
            a.head_x - b.head_x,
            a.head_y - b.head_y,
            a.head_z + b.head_z,
            a.pitch + b.pitch,
            a.heading - b.heading,
        ];
        let h = [
            c.head_x - d.head_x,
            c.head_y + d.head_y,
            c.head_z - d.head_z,
            c.heading + d.heading,
            c.pitch - d.pitch,
        ];
        assert!(
            v.iter().chain(&h).all(|e| e.abs() < 1e-9),
            "{v:?} {h:?} at {}",
            a.time
        );
    }
    assert!(
        a.last().unwrap().head_z.abs() > 0.005,
        "the gait must leave the plane: {}",
        a.last().unwrap().head_z
    );
}

#[test]
fn the_ballast_swings_a_rolled_body_back_through_upright() {
    let mut p = Params::default();
    p.initial.roll = 0.3;
    let rolls: Vec<f64> = record(p.clone(), GaitInputs::at_rest(), 3.0, 0.01)
        .iter()
        .map(|o| o.roll)
        .collect();
    let crossed = rolls.iter().position(|&r| r < 0.0);
    let lowest = rolls.iter().cloned().fold(f64::INFINITY, f64::min);
    println!(
        "ballast: roll crosses 0 at t = {:?} s, swings to {lowest:.3} rad",
        crossed.map(|k| k as f64 * 0.01)
    );
    assert!(
        crossed.is_some(),
        "the body never swung back: {:?}",
        &rolls[..10]
    );
    // No roll damping: it swings through upright to nearly the mirrored angle.
    assert!(lowest < -0.2, "{lowest}");
    p.body.ballast_offset = 0.0;
    for o in record(p, GaitInputs::at_rest(), 3.0, 0.1) {
        assert!((o.roll - 0.3).abs() < 1e-12, "{} at {}", o.roll, o.time);
    }
}

/// Mean direction of travel over each of the cycles completed in [t0, t1].
fn cycle_directions(s: &mut Swimmer, t1: f64) -> Vec<V3> {
    let mut dirs = Vec::new();
    let mut seen = s.outputs().cycle_count;
    while s.time() < t1 {
        s.advance_by(0.05).unwrap();
        if s.outputs().cycle_count != seen {
            seen = s.outputs().cycle_count;
            dirs.push(s.last_cycle().unwrap().direction);
        }
    }
    dirs
}

fn angle(a: V3, b: V3) -> f64 {
    let c = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (norm(a) * norm(b));
    c.clamp(-1.0, 1.0).acos()
}

#[test]
fn the_helix_gait_corkscrews_forward_on_a_straight_mean_path_with_ballast() {
    let mut s = Swimmer::new(Params::default(), helix_gait()).unwrap();
    s.advance_to(10.0).unwrap();
    let dirs = cycle_directions(&mut s, 25.0);
    let mut roll_range = (f64::INFINITY, f64::NEG_INFINITY);
    let mut t = s.time();
    while t < 30.0 {
        t += 0.02;
        s.advance_to(t).unwrap();
        let r = s.outputs().roll;
        roll_range = (roll_range.0.min(r), roll_range.1.max(r));
    }
    let turn = dirs
        .windows(2)
        .map(|w| angle(w[0], w[1]))
        .fold(0.0, f64::max);
    let drift = angle(dirs[0], *dirs.last().unwrap());
    let o = s.outputs();
    println!(
        "helix with ballast: speed {:.3} L/s, roll in [{:.3}, {:.3}] rad, direction change per cycle <= {turn:.2e} rad, over {} cycles {drift:.2e} rad",
        o.cycle_mean_speed,
        roll_range.0,
        roll_range.1,
        dirs.len()
    );
    assert!(o.cycle_mean_speed > 0.3, "it swims forward");
    assert!(roll_range.1 - roll_range.0 < 1.0 && roll_range.0.abs().max(roll_range.1.abs()) < 1.0);
    assert!(turn < 0.02 && drift < 0.05, "{turn} {drift}");
}

#[test]
fn without_gravity_the_helix_rolls_freely_and_the_path_wanders() {
    let mut s = Swimmer::new(no_gravity(), helix_gait()).unwrap();
    s.advance_to(10.0).unwrap();
    let roll0 = s.outputs().roll;
    let dirs = cycle_directions(&mut s, 25.0);
    let rolled = (s.outputs().roll - roll0).abs();
    let drift = angle(dirs[0], *dirs.last().unwrap());
    println!(
        "helix without gravity: rolled {rolled:.2} rad in 15 s, mean direction turned {drift:.3} rad"
    );
    assert!(rolled > PI, "{rolled}");
    assert!(drift > 0.1, "{drift}");
}

#[test]
fn a_steady_current_carries_the_motion_relative_to_the_water() {
    // Galilean invariance: in a current U from the start (its filter starts at its
    // input), a body started with the water's velocity plus its own swims the same
    // motion relative to the water.
    let u = [0.3, -0.2, 0.1];
    let mut p = no_gravity();
    p.initial.speed = 0.2;
    p.solver.rel_tol = 1e-10;
    // Sampled off the cycle boundaries (multiples of 0.75 s), where either run may
    // count a cycle that ends on the sampling point.
    let dt = 0.35;
    let still = record(p.clone(), helix_gait(), 5.0, dt);
    let mut carried = Swimmer::new(
        p,
        GaitInputs {
            current_x: u[0],
            current_y: u[1],
            current_z: u[2],
            ..helix_gait()
        },
    )
    .unwrap();
    // Start moving with the water: the state's velocity plus U (initial.speed is over ground).
    let mut snap = carried.snapshot();
    for (k, uk) in u.iter().enumerate() {
        snap.state[state::VELOCITY + k] += uk;
    }
    carried.restore(&snap).unwrap();
    let scale = still.iter().map(|o| norm(head(o))).fold(0.0, f64::max);
    for (k, o) in still.iter().enumerate().skip(1) {
        carried.advance_to(k as f64 * dt).unwrap();
        let c = carried.outputs();
        let t = c.time;
        let relative = sub(head(c), [u[0] * t, u[1] * t, u[2] * t]);
        assert!(norm(sub(relative, head(o))) < 1e-7 * scale, "at {t}");
        assert!(
            (c.cycle_mean_speed - o.cycle_mean_speed).abs() < 1e-7,
            "{} vs {} at {t}",
            c.cycle_mean_speed,
            o.cycle_mean_speed
        );
        assert!((c.cycle_strouhal - o.cycle_strouhal).abs() < 1e-6);
        assert!((c.speed_through_water - o.speed_through_water).abs() < 1e-7);
    }
    let c = carried.outputs();
    assert!((c.cycle_mean_ground_speed - c.cycle_mean_speed).abs() > 0.05);
}

#[test]
fn a_neutral_body_at_rest_moves_with_an_accelerating_current() {
    // Froude-Krylov plus added mass: (m + m_a) dv/dt = (rho V + m_a) dU/dt, and m = rho V
    // for the neutral default body, so it follows the water exactly.
    let mut s = Swimmer::new(Params::default(), GaitInputs::at_rest()).unwrap();
    s.advance_to(0.5).unwrap();
    s.set_inputs(GaitInputs {
        current_x: 0.1,
        current_y: 0.25,
        current_z: -0.05,
        ..GaitInputs::at_rest()
    })
    .unwrap();
    let mut moved = 0.0;
    for k in 1..=30 {
        s.advance_to(0.5 + k as f64 * 0.05).unwrap();
        let o = s.outputs();
        moved = o.head_vx.hypot(o.head_vy);
        assert!(
            o.speed_through_water < 1e-7,
            "{} at {}",
            o.speed_through_water,
            o.time
        );
    }
    assert!(moved > 0.2, "the current must have ramped up: {moved}");
}

/// A state and inputs away from any symmetry, after a few steps of a 3-D gait in a current.
fn generic_point() -> (Params, GaitInputs, Vec<f64>) {
    let mut p = Params::default();
    p.body.density = 1030.0;
    p.solver.cells = 40;
    let inputs = GaitInputs {
        current_x: 0.1,
        current_z: -0.05,
        dive_curvature: 0.3,
        ..helix_gait()
    };
    let mut s = Swimmer::new(p.clone(), inputs).unwrap();
    s.advance_to(1.3).unwrap();
    let later = GaitInputs {
        turn_curvature: 0.2,
        current_y: 0.2,
        ..inputs
    };
    (p, later, s.state().to_vec())
}

#[test]
fn dual_numbers_give_the_directional_derivative_of_the_right_hand_side() {
    let (p, inputs, y) = generic_point();
    let u = inputs.to_array();
    let dir_y: Vec<f64> = (0..state::LEN)
        .map(|i| ((i * 7 + 3) % 11) as f64 / 11.0 - 0.45)
        .collect();
    let dir_u: Vec<f64> = (0..u.len())
        .map(|i| ((i * 5 + 1) % 7) as f64 / 7.0 - 0.4)
        .collect();
    let f = |eps: f64| {
        let mut d = Dynamics::<f64>::new(&p);
        let ys: [f64; state::LEN] = std::array::from_fn(|i| y[i] + eps * dir_y[i]);
        let us: [f64; N_FILTERS] = std::array::from_fn(|i| u[i] + eps * dir_u[i]);
        let mut dy = [0.0; state::LEN];
        d.evaluate(&ys, &us, &mut dy);
        dy
    };
    let mut dual = Dynamics::<Dual64>::new(&p);
    let yd: [Dual64; state::LEN] = std::array::from_fn(|i| Dual64::new(y[i], dir_y[i]));
    let ud: [Dual64; N_FILTERS] = std::array::from_fn(|i| Dual64::new(u[i], dir_u[i]));
    let mut dyd = [Dual64::cst(0.0); state::LEN];
    dual.evaluate(&yd, &ud, &mut dyd);
    let plain = f(0.0);
    let h = 1e-6;
    let (plus, minus) = (f(h), f(-h));
    let mut worst: f64 = 0.0;
    for i in 0..state::LEN {
        // The dual's value is the plain evaluation up to rounding: num-dual divides by
        // multiplying with the reciprocal.
        let value_scale = plain[i].abs().max(1e-300);
        assert!(
            (dyd[i].re - plain[i]).abs() <= 1e-12 * value_scale.max(1e-9),
            "component {i}"
        );
        let fd = (plus[i] - minus[i]) / (2.0 * h);
        let scale = fd.abs().max(dyd[i].eps.abs()).max(1e-3);
        worst = worst.max((dyd[i].eps - fd).abs() / scale);
    }
    println!("dual vs central differences: worst relative difference {worst:e}");
    // Central differences at h = 1e-6 are accurate to about 1e-8 relative here.
    assert!(worst < 1e-6, "{worst}");
}

#[test]
fn the_step_size_controller_keeps_the_helix_rejections_rare() {
    // The helix's local error swings along the gait cycle (roll, pitch, vertical
    // velocity): the elementary controller h 0.9 err^(-1/5) overshot and had 13 % of
    // its trial steps rejected (81 of 627 in these 20 s); DOPRI5's PI controller,
    // remembering the last error, keeps them under 6 % (measured 4.8 %).
    let mut s = Swimmer::new(Params::default(), helix_gait()).unwrap();
    s.advance_to(20.0).unwrap();
    let i = s.integrator();
    let trials = i.accepted_steps + i.rejected_steps;
    let share = i.rejected_steps as f64 / trials as f64;
    println!(
        "helix, 20 s: {} of {trials} trial steps rejected ({:.1} %)",
        i.rejected_steps,
        100.0 * share
    );
    assert!(share < 0.06, "{} of {trials} rejected", i.rejected_steps);
}

/// Head position error (m) and roll error (rad) after `t_end` of the helix at the
/// default tolerances, against a run at rel_tol 1e-12, starting at `heading`.
fn default_tolerance_error(heading: f64, t_end: f64) -> (f64, f64) {
    let mut p = Params::default();
    p.initial.heading = heading;
    let at_defaults = *record(p.clone(), helix_gait(), t_end, t_end)
        .last()
        .unwrap();
    let reference = *record(tight(p), helix_gait(), t_end, t_end).last().unwrap();
    (
        norm(sub(head(&at_defaults), head(&reference))),
        (at_defaults.roll - reference.roll).abs(),
    )
}

#[test]
fn the_default_tolerance_holds_alike_at_every_heading() {
    // Gravity is vertical, so turning the start about the vertical turns the motion:
    // the error control measures positions by the body length and vectors and the
    // quaternion by their norms, so both headings take the same steps and make the
    // same error (to round-off), and that error is the one docs/model.md quotes.
    let (position_0, roll_0) = default_tolerance_error(0.0, 30.0);
    let (position_45, roll_45) = default_tolerance_error(std::f64::consts::FRAC_PI_4, 30.0);
    println!(
        "helix, 30 s at the defaults against rel_tol 1e-12: head position {position_0:.2e} m \
         (heading 0), {position_45:.2e} m (45 degrees); roll {roll_0:.2e} rad, {roll_45:.2e} rad"
    );
    assert!(
        position_0 < 1e-4 && roll_0 < 1e-5,
        "{position_0} m, {roll_0} rad"
    );
    assert!(
        (position_0 - position_45).abs() < 1e-3 * position_0,
        "{position_45} m"
    );
    // The two tight references differ by round-off (1e-10 rad after 30 s: the sums
    // over the cells of two headings round apart), so the two errors agree to 1e-2.
    assert!((roll_0 - roll_45).abs() < 1e-2 * roll_0, "{roll_45} rad");
}
