//! Model exchange through the C API of the packaged library: the ME calling
//! sequence (illegal calls answer fmi2Error, are logged, and leave the
//! instance usable), a fixed-step RK4 importer against co-simulation, and
//! the exact directional derivatives against central finite differences.
mod common;

use common::*;
use eelswimmer::fmu::exchange::{FIRST_DERIVATIVE, FIRST_STATE, STATES};
use fmi_importer::fmi2::fmi2EventInfo;

fn me_instance() -> Instance {
    let log = Box::new(Log::default());
    let callbacks = callbacks_for(&log);
    let c = instantiate_raw(
        Some("me"),
        MODEL_EXCHANGE,
        Some(guid()),
        Some(&callbacks),
        true,
    );
    assert!(
        !c.is_null(),
        "fmi2Instantiate(ModelExchange): {}",
        log.dump()
    );
    Instance { c, log }
}

/// The importer's side of the ME calls used below.
trait Exchange {
    fn new_discrete_states(&self) -> (Status, fmi2EventInfo);
    fn continuous_time(&self) -> Status;
    fn event_mode(&self) -> Status;
    fn set_time(&self, t: f64) -> Status;
    fn set_x(&self, x: &[f64]) -> Status;
    fn x(&self) -> Vec<f64>;
    fn dx(&self) -> Vec<f64>;
    fn z(&self) -> f64;
    fn completed(&self) -> (Status, bool);
    fn directional(&self, unknowns: &[Vr], knowns: &[Vr], seed: &[f64]) -> (Status, Vec<f64>);
}

impl Exchange for Instance {
    fn new_discrete_states(&self) -> (Status, fmi2EventInfo) {
        let mut info = fmi2EventInfo::default();
        // SAFETY: live instance, info writable.
        let s = unsafe { (api().fmi2NewDiscreteStates)(self.c, &mut info) };
        (s, info)
    }
    fn continuous_time(&self) -> Status {
        // SAFETY: live instance.
        unsafe { (api().fmi2EnterContinuousTimeMode)(self.c) }
    }
    fn event_mode(&self) -> Status {
        // SAFETY: live instance.
        unsafe { (api().fmi2EnterEventMode)(self.c) }
    }
    fn set_time(&self, t: f64) -> Status {
        // SAFETY: live instance.
        unsafe { (api().fmi2SetTime)(self.c, t) }
    }
    fn set_x(&self, x: &[f64]) -> Status {
        // SAFETY: live instance, x.len() readable values.
        unsafe { (api().fmi2SetContinuousStates)(self.c, x.as_ptr(), x.len()) }
    }
    fn x(&self) -> Vec<f64> {
        let mut x = vec![0.0; STATES];
        // SAFETY: live instance, STATES writable values.
        let s = unsafe { (api().fmi2GetContinuousStates)(self.c, x.as_mut_ptr(), STATES) };
        assert_eq!(s, OK, "{}", self.log.dump());
        x
    }
    fn dx(&self) -> Vec<f64> {
        let mut dx = vec![0.0; STATES];
        // SAFETY: live instance, STATES writable values.
        let s = unsafe { (api().fmi2GetDerivatives)(self.c, dx.as_mut_ptr(), STATES) };
        assert_eq!(s, OK, "{}", self.log.dump());
        dx
    }
    fn z(&self) -> f64 {
        let mut z = [0.0];
        // SAFETY: live instance, one writable value.
        let s = unsafe { (api().fmi2GetEventIndicators)(self.c, z.as_mut_ptr(), 1) };
        assert_eq!(s, OK, "{}", self.log.dump());
        z[0]
    }
    fn completed(&self) -> (Status, bool) {
        let (mut enter, mut terminate) = (0, 0);
        // SAFETY: live instance, flags writable.
        let s =
            unsafe { (api().fmi2CompletedIntegratorStep)(self.c, 1, &mut enter, &mut terminate) };
        (s, enter != 0)
    }
    fn directional(&self, unknowns: &[Vr], knowns: &[Vr], seed: &[f64]) -> (Status, Vec<f64>) {
        self.directional_derivative(unknowns, knowns, seed)
    }
}

fn initialised_me() -> Instance {
    let inst = me_instance();
    assert_eq!(inst.setup(0.0, None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK);
    let (s, info) = inst.new_discrete_states();
    assert_eq!(s, OK);
    assert_eq!(info.newDiscreteStatesNeeded, 0);
    inst
}

fn illegal(inst: &Instance, status: Status, name: &str) {
    assert_eq!(status, ERROR, "{name}");
    assert!(
        inst.log.records().iter().any(|r| r.status == ERROR
            && r.text().contains("illegal call sequence")
            && r.text().contains(name)),
        "{name}: {}",
        inst.log.dump()
    );
    inst.log.clear();
}

#[test]
fn the_model_exchange_calling_sequence_is_enforced_and_illegal_calls_leave_the_instance_usable() {
    let inst = me_instance();
    // Before initialisation no ME function but the setters works.
    illegal(&inst, inst.set_time(0.0), "fmi2SetTime");
    illegal(&inst, inst.event_mode(), "fmi2EnterEventMode");
    assert_eq!(inst.setup(0.0, None), OK);
    assert_eq!(inst.enter_init(), OK);
    illegal(&inst, inst.continuous_time(), "fmi2EnterContinuousTimeMode");
    assert_eq!(inst.exit_init(), OK);
    // Event mode: the state vector cannot be set (fmi2SetReal on a state can),
    // the solver's step cannot complete, no DoStep.
    illegal(&inst, inst.set_x(&[0.0; STATES]), "fmi2SetContinuousStates");
    illegal(&inst, inst.completed().0, "fmi2CompletedIntegratorStep");
    illegal(&inst, inst.do_step(0.0, 0.1), "fmi2DoStep");
    assert_eq!(inst.new_discrete_states().0, OK);
    assert_eq!(inst.continuous_time(), OK);
    // Continuous-time mode: no event update, no re-entry into continuous time.
    illegal(&inst, inst.new_discrete_states().0, "fmi2NewDiscreteStates");
    illegal(&inst, inst.continuous_time(), "fmi2EnterContinuousTimeMode");
    // A wrong count: an error naming it, nothing changed.
    let x = inst.x();
    assert_eq!(inst.set_x(&x[..STATES - 1]), ERROR);
    assert!(
        inst.log.contains(&format!("nx = {}", STATES - 1)),
        "{}",
        inst.log.dump()
    );
    let mut bad = x.clone();
    bad[5] = f64::NAN;
    assert_eq!(inst.set_x(&bad), ERROR);
    assert_eq!(inst.x(), x, "a refused state changed nothing");
    assert_eq!(inst.set_time(0.01), OK);
    assert_eq!(inst.set_x(&x), OK);
    assert_eq!(inst.completed(), (OK, false));
    assert_eq!(inst.event_mode(), OK);
    assert_eq!(inst.terminate(), OK);
    illegal(&inst, inst.set_time(0.0), "fmi2SetTime");
    assert_eq!(inst.reset(), OK);
}

#[test]
fn a_co_simulation_instance_refuses_model_exchange_and_a_tunable_waits_for_event_mode() {
    let cs = Instance::initialized(None);
    assert_eq!(cs.set_time(0.0), ERROR);
    assert!(cs.log.contains("not supported"), "{}", cs.log.dump());
    let me = initialised_me();
    assert_eq!(me.continuous_time(), OK);
    assert_eq!(me.set_real(&[vr("hydro.cd2")], &[1.0]), ERROR);
    assert!(me.log.contains("event mode"), "{}", me.log.dump());
    assert_eq!(me.set_real(&[vr("gait.turn_curvature")], &[0.5]), OK);
}

/// fmi2SetReal on continuous states (as CasADi sets them, and as the Reference
/// FMUs accept it) is fmi2SetContinuousStates element by element, in
/// continuous-time and event mode alike: the same states and bit-identical
/// derivatives; inputs set in the same call take effect with them.
#[test]
fn states_set_through_fmi2_set_real_equal_the_state_vector_setter() {
    let by_vector = initialised_me();
    let by_name = initialised_me();
    for inst in [&by_vector, &by_name] {
        assert_eq!(inst.continuous_time(), OK);
    }
    let mut x = by_vector.x();
    x[0] += 0.25;
    x[10] = 0.3;
    x[13] = 1.0;
    let turn = vr("gait.turn_curvature");
    assert_eq!(by_vector.set_real(&[turn], &[0.5]), OK);
    assert_eq!(by_vector.set_x(&x), OK);
    let (states, values) = (
        [FIRST_STATE, FIRST_STATE + 10, FIRST_STATE + 13, turn],
        [x[0], x[10], x[13], 0.5],
    );
    assert_eq!(
        by_name.set_real(&states, &values),
        OK,
        "{}",
        by_name.log.dump()
    );
    assert_eq!(bits(&by_name.x()), bits(&x));
    assert_eq!(bits(&by_name.dx()), bits(&by_vector.dx()));
    let (s, read) = by_name.get_real(&[FIRST_STATE + 10]);
    assert_eq!((s, read), (OK, vec![0.3]));
    // Event mode too.
    for inst in [&by_vector, &by_name] {
        assert_eq!(inst.event_mode(), OK);
    }
    x[1] = -0.5;
    assert_eq!(by_name.set_real(&[FIRST_STATE + 1], &[-0.5]), OK);
    assert_eq!(bits(&by_name.x()), bits(&x));
    assert_eq!(by_vector.continuous_time(), OK);
    assert_eq!(by_vector.set_x(&x), OK);
    assert_eq!(bits(&by_name.dx()), bits(&by_vector.dx()));
}

/// What fmi2SetReal still refuses: a derivative at any time, a state before
/// initialisation and in co-simulation, and a state the model cannot take
/// (the state vector's own checks, named by the variable), all or nothing.
#[test]
fn states_that_fmi2_set_real_refuses_are_named_and_change_nothing() {
    let cs = Instance::initialized(None);
    assert_eq!(cs.set_real(&[FIRST_STATE], &[1.0]), ERROR);
    assert!(
        cs.log.contains("state.head.r[1]") && cs.log.contains("model exchange"),
        "{}",
        cs.log.dump()
    );
    let before = me_instance();
    assert_eq!(before.set_real(&[FIRST_STATE], &[1.0]), ERROR);
    assert!(
        before.log.contains("once the model is initialised"),
        "{}",
        before.log.dump()
    );
    let me = initialised_me();
    assert_eq!(me.continuous_time(), OK);
    assert_eq!(me.set_real(&[FIRST_DERIVATIVE], &[1.0]), ERROR);
    assert!(
        me.log.contains("is a state derivative and cannot be set"),
        "{}",
        me.log.dump()
    );
    let (x, dx) = (me.x(), me.dx());
    let turn = vr("gait.turn_curvature");
    let quaternion: Vec<Vr> = (3..7).map(|i| FIRST_STATE + i).collect();
    for (values, name) in [
        (vec![0.0; 4], "state.head.q"),
        (vec![1e-3, 0.0, 0.0, 0.0], "state.head.q"),
        (vec![3.0, 0.0, 0.0, 0.0], "state.head.q"),
    ] {
        me.log.clear();
        let mut vrs = vec![turn];
        vrs.extend(&quaternion);
        let mut all = vec![0.5];
        all.extend(&values);
        assert_eq!(me.set_real(&vrs, &all), ERROR, "{values:?}");
        assert!(
            me.log.contains(name) && me.log.contains("norm"),
            "{}",
            me.log.dump()
        );
        assert_eq!(bits(&me.x()), bits(&x), "a refused state changed nothing");
        assert_eq!(bits(&me.dx()), bits(&dx));
        assert_eq!(
            me.get_real(&[turn]).1,
            vec![0.0],
            "nor the input set with it"
        );
        // The state vector's setter refuses the same state, by the same name.
        let mut bad = x.clone();
        bad[3..7].copy_from_slice(&values);
        me.log.clear();
        assert_eq!(me.set_x(&bad), ERROR);
        assert!(
            me.log.contains(name) && me.log.contains("norm"),
            "{}",
            me.log.dump()
        );
        assert_eq!(bits(&me.dx()), bits(&dx));
    }
    me.log.clear();
    assert_eq!(me.set_real(&[FIRST_STATE + 2], &[f64::INFINITY]), ERROR);
    assert!(me.log.contains("state.head.r[3]"), "{}", me.log.dump());
}

/// A fixed-step classical RK4 importer with event handling at the phase levels.
fn rk4_run(inst: &Instance, t_end: f64, h: f64) -> (usize, f64) {
    rk4_run_from(inst, 0.0, t_end, h)
}

/// [`rk4_run`] over `duration` from time `t0`.
fn rk4_run_from(inst: &Instance, t0: f64, duration: f64, h: f64) -> (usize, f64) {
    assert_eq!(inst.continuous_time(), OK);
    let mut x = inst.x();
    let mut t = t0;
    let mut events = 0;
    let steps = (duration / h).round() as usize;
    let eval = |t: f64, x: &[f64]| {
        assert_eq!(inst.set_time(t), OK);
        assert_eq!(inst.set_x(x), OK);
        inst.dx()
    };
    for _ in 0..steps {
        let axpy = |a: f64, k: &[f64]| x.iter().zip(k).map(|(x, k)| x + a * k).collect::<Vec<_>>();
        let k1 = eval(t, &x);
        let k2 = eval(t + h / 2.0, &axpy(h / 2.0, &k1));
        let k3 = eval(t + h / 2.0, &axpy(h / 2.0, &k2));
        let k4 = eval(t + h, &axpy(h, &k3));
        for i in 0..STATES {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        t += h;
        assert_eq!(inst.set_time(t), OK);
        assert_eq!(inst.set_x(&x), OK);
        let (s, _) = inst.completed();
        assert_eq!(s, OK);
        if inst.z() >= 0.0 {
            // Located to within one step: enough for this importer.
            assert_eq!(inst.event_mode(), OK);
            assert_eq!(inst.new_discrete_states().0, OK);
            assert_eq!(inst.continuous_time(), OK);
            events += 1;
        }
    }
    (events, t)
}

#[test]
fn a_fixed_step_model_exchange_run_agrees_with_co_simulation() {
    let outputs = [
        "head.x",
        "head.y",
        "head.vx",
        "energy.fluid",
        "head.heading",
        "cycle.count",
    ];
    let vrs: Vec<Vr> = outputs.iter().map(|n| vr(n)).collect();
    let cs = Instance::initialized(None);
    for k in 0..200 {
        assert_eq!(cs.do_step(k as f64 * 0.01, 0.01), OK);
    }
    let cs_values = cs.reals(&vrs[..5]);
    let (_, cs_cycles) = cs.get_integer(&vrs[5..]);
    let me = initialised_me();
    let (events, _) = rk4_run(&me, 2.0, 2e-3);
    let me_values = me.reals(&vrs[..5]);
    let (_, me_cycles) = me.get_integer(&vrs[5..]);
    println!("events {events}; CS {cs_values:?} {cs_cycles:?}; ME {me_values:?} {me_cycles:?}");
    for ((name, a), b) in outputs.iter().zip(&cs_values).zip(&me_values) {
        assert!(
            (a - b).abs() <= 1e-6 + 1e-5 * a.abs(),
            "{name}: CS {a}, ME {b}"
        );
    }
    assert!(events > 0);
    assert_eq!(cs_cycles, me_cycles, "completed cycles");
}

/// A deterministic pseudo-random sequence in [-1, 1) (SplitMix64).
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// The largest relative difference of `exact` from `fd` over the points, for each
/// unknown relative to its own magnitude, floored at 1e-6 of that unknown's
/// largest derivative over the points (round-off of the differences).
fn worst_relative(exact: &[Vec<f64>], fd: &[Vec<f64>], unknowns: &[Vr]) -> (f64, String) {
    let mut worst = (0.0_f64, String::new());
    for i in 0..unknowns.len() {
        let scale = exact.iter().fold(0.0_f64, |m, e| m.max(e[i].abs()));
        for (point, (e, f)) in exact.iter().zip(fd).enumerate() {
            let (e, f) = (e[i], f[i]);
            let relative = if e == f {
                0.0
            } else {
                (e - f).abs() / f.abs().max(e.abs()).max(1e-6 * scale)
            };
            if relative > worst.0 {
                worst = (
                    relative,
                    format!("point {point}, unknown {}: AD {e}, FD {f}", unknowns[i]),
                );
            }
        }
    }
    worst
}

#[test]
fn directional_derivatives_of_derivatives_and_every_real_output_match_central_differences() {
    let inst = initialised_me();
    assert_eq!(inst.continuous_time(), OK);
    let x0 = inst.x();
    let input_vrs = all_inputs();
    let u0 = inst.reals(&input_vrs);
    let state_vrs: Vec<Vr> = (0..STATES as u32).map(|i| FIRST_STATE + i).collect();
    let outputs = real_outputs();
    let mut unknowns: Vec<Vr> = (0..STATES as u32).map(|i| FIRST_DERIVATIVE + i).collect();
    unknowns.extend(&outputs);
    let knowns: Vec<Vr> = state_vrs.iter().chain(&input_vrs).copied().collect();
    let mut rng = Random(2026);
    let (mut exact_all, mut fd_all) = (Vec::new(), Vec::new());
    for _ in 0..12 {
        // A random point near the gait's start: state and inputs perturbed
        // (within the inputs' bounds), and a random direction over all knowns.
        let x: Vec<f64> = x0.iter().map(|v| v + 0.05 * rng.next()).collect();
        let u: Vec<f64> = u0.iter().map(|v| v + 0.05 * rng.next()).collect();
        let seed: Vec<f64> = knowns.iter().map(|_| rng.next()).collect();
        let at = |eps: f64| {
            let xs: Vec<f64> = x.iter().zip(&seed).map(|(x, s)| x + eps * s).collect();
            let us: Vec<f64> = u
                .iter()
                .zip(&seed[STATES..])
                .map(|(u, s)| u + eps * s)
                .collect();
            assert_eq!(inst.set_real(&input_vrs, &us), OK, "{}", inst.log.dump());
            assert_eq!(inst.set_x(&xs), OK);
            let mut values = inst.dx();
            values.extend(inst.reals(&outputs));
            values
        };
        let h = 1e-6;
        let (plus, minus) = (at(h), at(-h));
        at(0.0);
        let (s, exact) = inst.directional(&unknowns, &knowns, &seed);
        assert_eq!(s, OK, "{}", inst.log.dump());
        fd_all.push(
            plus.iter()
                .zip(&minus)
                .map(|(p, m)| (p - m) / (2.0 * h))
                .collect::<Vec<_>>(),
        );
        exact_all.push(exact);
    }
    let (worst, at) = worst_relative(&exact_all, &fd_all, &unknowns);
    println!(
        "directional derivatives of {} unknowns vs central differences: worst relative difference {worst:e} ({at})",
        unknowns.len()
    );
    assert!(worst < 1e-6, "{at}");
    // The cycle metrics change only at events: their derivative is zero.
    for (k, &vr) in outputs.iter().enumerate() {
        let discrete = eelswimmer::fmu::exchange::output_dependencies(vr) == Some(Vec::new());
        if discrete {
            assert!(exact_all.iter().all(|e| e[STATES + k] == 0.0), "{vr}");
        }
    }
}

#[test]
fn a_directional_derivative_of_an_input_or_with_respect_to_an_output_is_refused_by_name() {
    let inst = initialised_me();
    let (s, _) = inst.directional(&[vr("gait.frequency")], &[FIRST_STATE + 3], &[1.0]);
    assert_eq!(s, ERROR);
    assert!(inst.log.contains("gait.frequency"), "{}", inst.log.dump());
    let (s, _) = inst.directional(&[FIRST_DERIVATIVE], &[vr("head.x")], &[1.0]);
    assert_eq!(s, ERROR);
    assert!(inst.log.contains("200"), "{}", inst.log.dump());
}

/// Every Real input's value reference, in table order, from the variable table
/// (an input added to the table joins every test below by itself).
fn all_inputs() -> Vec<Vr> {
    use eelswimmer::fmu::variables::{Causality, VarType, variables};
    variables()
        .iter()
        .filter(|v| v.causality == Causality::Input && v.var_type == VarType::Real)
        .map(|v| v.value_reference)
        .collect()
}

/// The non-zero pattern of d(unknowns)/d(states, inputs) by AD, one column per
/// directional derivative, united over `points` random states and inputs.
fn jacobian_pattern(
    inst: &Instance,
    unknowns: &[Vr],
    points: usize,
    rng: &mut Random,
) -> Vec<Vec<Vr>> {
    assert_eq!(inst.continuous_time(), OK);
    let x0 = inst.x();
    let inputs = all_inputs();
    let u0 = inst.reals(&inputs);
    let knowns: Vec<Vr> = (0..STATES as u32)
        .map(|i| FIRST_STATE + i)
        .chain(inputs.iter().copied())
        .collect();
    let mut pattern = vec![Vec::new(); unknowns.len()];
    for _ in 0..points {
        let x: Vec<f64> = x0.iter().map(|v| v + 0.05 * rng.next()).collect();
        // Inputs perturbed within their bounds (the wavelength stays positive).
        let u: Vec<f64> = u0.iter().map(|v| v + 0.05 * rng.next()).collect();
        assert_eq!(inst.set_real(&inputs, &u), OK, "{}", inst.log.dump());
        assert_eq!(inst.set_x(&x), OK);
        for &k in &knowns {
            let (s, column) = inst.directional(unknowns, &[k], &[1.0]);
            assert_eq!(s, OK, "{}", inst.log.dump());
            for (i, d) in column.iter().enumerate() {
                if *d != 0.0 && !pattern[i].contains(&k) {
                    pattern[i].push(k);
                }
            }
        }
    }
    pattern
}

/// The declared dependencies of `unknowns` against the Jacobian's pattern at
/// random states and inputs under all four gait laws: every non-zero entry is
/// declared (a state or input that is not, a new filter's say, fails here), and
/// every declared entry is non-zero somewhere, so that no list is denser than
/// the model (a declared entry may be zero at some points).
fn assert_declared_equals_pattern(unknowns: &[Vr], declared: impl Fn(usize) -> Vec<Vr>) {
    let mut rng = Random(11);
    let mut union = vec![Vec::<Vr>::new(); unknowns.len()];
    for law in [1, 2, 3, 4] {
        let inst = me_instance();
        assert_eq!(inst.set_integer(&[vr("gait.law")], &[law]), OK);
        assert_eq!(inst.setup(0.0, None), OK);
        assert_eq!(inst.enter_init(), OK);
        assert_eq!(inst.exit_init(), OK, "{}", inst.log.dump());
        assert_eq!(inst.new_discrete_states().0, OK);
        let pattern = jacobian_pattern(&inst, unknowns, 3, &mut rng);
        for (i, observed) in pattern.iter().enumerate() {
            let declared = declared(i);
            for k in observed {
                assert!(
                    declared.contains(k),
                    "law {law}: unknown {} depends on {k}, not declared",
                    unknowns[i]
                );
                if !union[i].contains(k) {
                    union[i].push(*k);
                }
            }
        }
    }
    for (i, observed) in union.iter_mut().enumerate() {
        observed.sort_unstable();
        let mut declared = declared(i);
        declared.sort_unstable();
        assert_eq!(
            *observed, declared,
            "unknown {}: Jacobian pattern vs declared",
            unknowns[i]
        );
    }
}

#[test]
fn the_declared_derivative_dependencies_are_the_jacobians_sparsity_over_all_gait_laws() {
    let unknowns: Vec<Vr> = (0..STATES as u32).map(|i| FIRST_DERIVATIVE + i).collect();
    assert_declared_equals_pattern(
        &unknowns,
        eelswimmer::fmu::exchange::derivative_dependencies,
    );
}

#[test]
fn the_declared_output_dependencies_are_the_jacobians_sparsity_over_all_gait_laws() {
    let outputs = real_outputs();
    assert_declared_equals_pattern(&outputs, |i| {
        eelswimmer::fmu::exchange::output_dependencies(outputs[i]).expect("an output")
    });
}

/// Co-Simulation serves the same directional derivatives at the communication
/// point: bit-identical to Model Exchange at the same state and inputs, and
/// those with respect to the inputs against central differences through
/// fmi2SetReal.
#[test]
fn co_simulation_serves_the_directional_derivatives_of_model_exchange_at_the_communication_point() {
    let cs = Instance::initialized(None);
    let mut t = 0.0;
    for _ in 0..30 {
        assert_eq!(cs.do_step(t, 0.01), OK);
        t += 0.01;
    }
    let states: Vec<Vr> = (0..STATES as u32).map(|i| FIRST_STATE + i).collect();
    let x = cs.reals(&states);
    let inputs = all_inputs();
    let outputs = real_outputs();
    let knowns: Vec<Vr> = states.iter().chain(&inputs).copied().collect();
    let mut rng = Random(3);
    let seed: Vec<f64> = knowns.iter().map(|_| rng.next()).collect();
    let (s, from_cs) = cs.directional(&outputs, &knowns, &seed);
    assert_eq!(s, OK, "{}", cs.log.dump());
    let me = initialised_me();
    assert_eq!(me.continuous_time(), OK);
    assert_eq!(me.set_x(&x), OK);
    let (s, from_me) = me.directional(&outputs, &knowns, &seed);
    assert_eq!(s, OK, "{}", me.log.dump());
    assert_eq!(bits(&from_cs), bits(&from_me));
    let u0 = cs.reals(&inputs);
    let (mut exact, mut fd) = (Vec::new(), Vec::new());
    for (k, &input) in inputs.iter().enumerate() {
        let h = 1e-6;
        let at = |eps: f64| {
            let mut u = u0.clone();
            u[k] += eps;
            assert_eq!(cs.set_real(&inputs, &u), OK, "{}", cs.log.dump());
            cs.reals(&outputs)
        };
        let (plus, minus) = (at(h), at(-h));
        at(0.0);
        let (s, column) = cs.directional(&outputs, &[input], &[1.0]);
        assert_eq!(s, OK, "{}", cs.log.dump());
        exact.push(column);
        fd.push(
            plus.iter()
                .zip(&minus)
                .map(|(p, m)| (p - m) / (2.0 * h))
                .collect(),
        );
    }
    let (worst, at) = worst_relative(&exact, &fd, &outputs);
    println!("co-simulation: d(outputs)/d(inputs) vs central differences: worst {worst:e} ({at})");
    assert!(worst < 1e-6, "{at}");
    assert!(exact.iter().flatten().any(|d| *d != 0.0));
}

#[test]
fn an_fmu_state_taken_in_continuous_time_restores_states_cycles_and_mode_bit_identically() {
    let inst = initialised_me();
    rk4_run(&inst, 0.5, 2e-3);
    let (s, saved) = inst.get_state();
    assert_eq!(s, OK);
    let (s, blob) = inst.serialize(saved);
    assert_eq!(s, OK);
    let x = inst.x();
    let z = inst.z();
    let cycle = [vr("cycle.count")];
    rk4_run_more(&inst, 0.5, 0.5, 2e-3);
    assert_ne!(inst.x(), x);
    // Restored in event mode: the saved mode (continuous time) comes back with it.
    assert_eq!(inst.event_mode(), OK);
    assert_eq!(inst.set_state(saved), OK);
    assert_eq!(bits(&inst.x()), bits(&x));
    assert_eq!(inst.z().to_bits(), z.to_bits());
    assert_eq!(inst.set_x(&x), OK, "continuous-time mode again");
    // A second instance resumes from the serialised state and continues identically.
    let other = initialised_me();
    let (s, handle) = other.deserialize(&blob);
    assert_eq!(s, OK);
    assert_eq!(other.set_state(handle), OK);
    rk4_run_more(&inst, 0.5, 0.5, 2e-3);
    rk4_run_more(&other, 0.5, 0.5, 2e-3);
    assert_eq!(bits(&inst.x()), bits(&other.x()));
    assert_eq!(inst.get_integer(&cycle), other.get_integer(&cycle));
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Back to event mode, then [`rk4_run`] from `t0`.
fn rk4_run_more(inst: &Instance, t0: f64, duration: f64, h: f64) {
    assert_eq!(inst.event_mode(), OK);
    assert_eq!(inst.new_discrete_states().0, OK);
    rk4_run_from(inst, t0, duration, h);
}
