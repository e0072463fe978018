//! When a body stays in its plane: a planar shape
//! ([`Shape::is_planar`](crate::kinematics::Shape::is_planar)) whose head moves in
//! that plane, in still or plane-bound water, with no net weight out of it
//! ([`Dynamics::stays_in_plane`]). Every vector then has no third head-frame
//! component, every section frame is [t1 t2 e3] and every spin, couple and moment
//! lies along e3, and the evaluation takes its general formulas with those
//! components known to be zero at compile time ([`InPlane`](crate::math::known::InPlane)):
//! the kinematics, the fluid loads, the 6x6 system, the completion of the loads, the
//! sweep, P_act and the kinetic energy. The out-of-plane rows of the system are then
//! decoupled from the in-plane ones with a zero right-hand side, so their
//! accelerations are exactly zero; the solve keeps its general form with an
//! identity in their place, and the Cholesky factors of the in-plane rows are the
//! same numbers either way. The tests below compare the two instantiations (as
//! numbers: up to the sign of an exact zero) over f64 and dual numbers.
use super::super::math::known::Forms;
use super::super::math::{Real, Vec3};
use super::{Dynamics, Water};

impl<T: Real> Dynamics<T> {
    /// Whether this evaluation may take the in-plane forms: the shape is planar and
    /// nothing moves or pushes the body out of its plane. v0, w0, the current, its
    /// rate and `up` in head-frame components; the weight is out of the plane
    /// unless g = 0 or every section is neutral with the head upright (or upside
    /// down), where the ballast's couple t3 x up vanishes too.
    pub(super) fn stays_in_plane(&self, v0: Vec3<T>, w0: Vec3<T>, water: &Water<T>) -> bool {
        self.work.shape.is_planar() && self.nothing_leaves_plane(v0, w0, water, T::is_zero)
    }

    /// The forms this evaluation takes: in the plane ([`Self::stays_in_plane`]); near
    /// it ([`NearPlane`](crate::math::known::NearPlane)), the same conditions on the
    /// values alone with a scalar that has a first-order part (the tangent of a
    /// planar state out of its plane); or the general ones.
    pub(super) fn forms_for(&self, v0: Vec3<T>, w0: Vec3<T>, water: &Water<T>) -> Forms {
        let shape = &self.work.shape;
        if self.stays_in_plane(v0, w0, water) {
            Forms::InPlane
        } else if T::HAS_FIRST_ORDER
            && (shape.is_planar() || shape.is_near_planar())
            && self.nothing_leaves_plane(v0, w0, water, |x| x.re() == 0.0)
        {
            Forms::NearPlane
        } else {
            Forms::Space
        }
    }

    /// Nothing moves or pushes the body out of its plane, each out-of-plane
    /// component being zero by `none`.
    fn nothing_leaves_plane(
        &self,
        v0: Vec3<T>,
        w0: Vec3<T>,
        water: &Water<T>,
        none: impl Fn(T) -> bool,
    ) -> bool {
        self.in_plane_forms
            && none(v0.z)
            && none(w0.x)
            && none(w0.y)
            && none(water.current.z)
            && none(water.current_rate.z)
            && (self.gravity == 0.0 || (self.neutral && none(water.up.x) && none(water.up.y)))
    }
}

#[cfg(test)]
mod tests {
    use num_dual::Dual64;

    use super::super::{Dynamics, Evaluation, State, state};
    use crate::gait::{AMPLITUDE, CURRENT, N_FILTERS};
    use crate::math::known::Forms;
    use crate::math::{Quat, Real, Vec3};
    use crate::params::{GaitInputs, Params};
    use crate::swimmer::Swimmer;

    /// A state of a run of `inputs` at time t, with the inputs as the filters' targets.
    fn point(params: &Params, inputs: GaitInputs, t: f64) -> (State, [f64; N_FILTERS]) {
        let mut swimmer = Swimmer::new(params.clone(), inputs).unwrap();
        swimmer.advance_to(t).unwrap();
        (*swimmer.state(), inputs.to_array())
    }

    /// The head turned upside down about a horizontal axis (exactly: R = 2 a a^T - I
    /// with a = (cos, sin, 0)), its velocity and spin kept: still in its plane.
    fn upside_down(mut y: State) -> State {
        let q = [0.0, 0.6, 0.8, 0.0];
        y[state::ORIENTATION..state::ORIENTATION + 4].copy_from_slice(&q);
        y
    }

    /// Planar bodies in every case the in-plane forms cover: still water, a steady and
    /// an accelerating current in the plane, a turn, turbulent friction along the tail,
    /// cells bent beyond the short series, no tail force, a heavy body without gravity
    /// and a neutral one upside down under gravity.
    fn planar_points() -> Vec<(&'static str, Params, State, [f64; N_FILTERS])> {
        let default = Params::default();
        let turning = GaitInputs {
            turn_curvature: 0.6,
            current_x: 0.1,
            current_y: -0.05,
            ..GaitInputs::default()
        };
        let mut weightless = Params::default();
        weightless.fluid.gravity = 0.0;
        weightless.body.density = 1100.0;
        let mut coarse = Params::default();
        coarse.solver.cells = 20;
        let tight_turn = GaitInputs {
            turn_curvature: 6.0,
            ..GaitInputs::default()
        };
        let mut no_tail_force = Params::default();
        no_tail_force.hydro.tail_force = false;
        let mut points = vec![];
        for t in [0.37, 2.3, 6.0] {
            let (y, u) = point(&default, GaitInputs::default(), t);
            points.push(("paper gait", default.clone(), y, u));
        }
        let (y, u) = point(&default, turning, 1.4);
        points.push(("turn in a current", default.clone(), y, u));
        let mut accelerating = y;
        accelerating[state::FILTER_RATE + CURRENT] = 0.3;
        accelerating[state::FILTER_RATE + CURRENT + 1] = -0.2;
        points.push(("accelerating current", default.clone(), accelerating, u));
        let (y, u) = point(&coarse, tight_turn, 1.2);
        points.push(("cells bent beyond the short series", coarse, y, u));
        let (y, u) = point(&no_tail_force, GaitInputs::default(), 1.3);
        points.push(("no tail force", no_tail_force, y, u));
        let (y, u) = point(&weightless, GaitInputs::default(), 1.1);
        points.push(("heavy body, no gravity", weightless, y, u));
        let (y, u) = point(&default, GaitInputs::default(), 1.9);
        points.push(("upside down", default.clone(), upside_down(y), u));
        points
    }

    /// The evaluation, its derivative and everything read from the workspace after
    /// it (per-cell kinematics and loads, the kinetic energy, the impulse, the centre
    /// of mass), by the in-plane forms or by the general ones.
    fn evaluate<T: Real>(
        dynamics: &mut Dynamics<T>,
        in_plane: bool,
        y: &State<T>,
        u: &[T; N_FILTERS],
    ) -> (State<T>, Evaluation<T>, Vec<Vec3<T>>) {
        dynamics.in_plane_forms = in_plane;
        let mut dy = [T::zero(); state::LEN];
        let e = dynamics.evaluate(y, u, &mut dy);
        assert_eq!(
            dynamics.work.forms == Forms::InPlane,
            in_plane,
            "the forms asked for"
        );
        (dy, e, read_after(dynamics, y))
    }

    /// Everything read from the workspace after an evaluation at y.
    fn read_after<T: Real>(dynamics: &mut Dynamics<T>, y: &State<T>) -> Vec<Vec3<T>> {
        let swept_power = dynamics.internal_loads();
        let head = Dynamics::head_state(y);
        let (p, l) = dynamics.impulse(&head);
        let (kinetic, zero) = (dynamics.kinetic_energy(), T::zero());
        let mut read = vec![p, l, dynamics.centre_of_mass_offset(&head)];
        read.push(Vec3::new(kinetic, swept_power, zero));
        let w = &dynamics.work;
        for k in (0..w.nodes.len() - 1).map(|i| w.cell(i)) {
            read.extend([k.point.d, k.point.vel, k.point.acc_free, k.v, k.spin, k.w]);
            read.push(k.spin_acc_free);
        }
        read.extend(w.nodes.iter().flat_map(|p| [p.d, p.vel, p.acc_free]));
        read.extend(w.net_load.iter().chain(&w.spin_load));
        read.extend(w.internal_force.iter().chain(&w.internal_moment));
        read
    }

    type Evaluated = (State<Dual64>, Evaluation<Dual64>, Vec<Vec3<Dual64>>);

    /// Two dual evaluations equal as numbers, values and first-order parts.
    /// Both parts of two dual evaluations compared by `same`.
    fn compare_parts(name: &str, a: &Evaluated, b: &Evaluated, same: fn(&str, &[f64], &[f64])) {
        for part in [|d: Dual64| d.re, |d: Dual64| d.eps] {
            let numbers = |v: &[Dual64]| v.iter().map(|d| part(*d)).collect::<Vec<f64>>();
            let vectors = |v: &[Vec3<Dual64>]| {
                v.iter()
                    .flat_map(|v| v.to_array())
                    .map(part)
                    .collect::<Vec<f64>>()
            };
            same(name, &numbers(&a.0), &numbers(&b.0));
            let (ea, eb) = (evaluation_numbers(&a.1), evaluation_numbers(&b.1));
            same(name, &numbers(&ea), &numbers(&eb));
            same(name, &vectors(&a.2), &vectors(&b.2));
        }
    }

    /// Equal to round-off: within 1e-12 of the largest of either, with at least six
    /// that are not zero.
    fn assert_close(what: &str, a: &[f64], b: &[f64]) {
        assert_eq!(a.len(), b.len());
        let scale = a.iter().chain(b).fold(0.0f64, |m, x| m.max(x.abs()));
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            assert!(
                (x - y).abs() <= 1e-12 * scale,
                "{what}[{i}]: near the plane {x:e}, general {y:e}"
            );
        }
        assert!(
            a.iter().filter(|x| **x != 0.0).count() > 5,
            "{what}: all but a few zero"
        );
    }

    fn evaluation_numbers<T: Real>(e: &Evaluation<T>) -> Vec<T> {
        let mut v = vec![e.power_fluid, e.power_actuation, e.power_gravity];
        v.push(e.kinetic_energy_rate);
        for w in [
            e.head_acceleration,
            e.head_angular_acceleration,
            e.tail_force,
            e.nose_force,
        ] {
            v.extend(w.to_array());
        }
        v
    }

    /// Equal as numbers (so +0 = -0), with at least six that are not zero.
    fn assert_same(what: &str, a: &[f64], b: &[f64]) {
        assert_eq!(a.len(), b.len());
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            assert!(x == y, "{what}[{i}]: in plane {x:e}, general {y:e}");
        }
        assert!(
            a.iter().filter(|x| **x != 0.0).count() > 5,
            "{what}: all but a few zero"
        );
    }

    fn flat(v: &[Vec3<f64>]) -> Vec<f64> {
        v.iter().flat_map(|v| v.to_array()).collect()
    }

    #[test]
    fn the_in_plane_forms_give_the_general_forms_values_bit_for_bit() {
        for (name, params, y, u) in planar_points() {
            let mut dynamics = Dynamics::<f64>::new(&params);
            let (dy_p, e_p, read_p) = evaluate(&mut dynamics, true, &y, &u);
            let (dy_g, e_g, read_g) = evaluate(&mut dynamics, false, &y, &u);
            assert_same(name, &dy_p, &dy_g);
            assert_same(name, &evaluation_numbers(&e_p), &evaluation_numbers(&e_g));
            assert_same(name, &flat(&read_p), &flat(&read_g));
        }
    }

    /// Over dual numbers too, for a seed that keeps the body in its plane (the
    /// in-plane head states, the phase, the in-plane current's filters and one
    /// input); a seed out of the plane takes the general forms. The orientation is
    /// seeded on the quaternion's two non-zero components, (w, z) upright and (x, y)
    /// upside down: turns about the vertical, and the norm. To round-off: dual numbers
    /// take their cells one at a time in the plane and in pairs in space
    /// (`Dynamics::pairs_for`), so the sums over the cells associate otherwise.
    #[test]
    fn dual_numbers_in_the_plane_take_the_in_plane_forms_to_round_off() {
        let in_plane_seed = [
            state::POSITION,
            state::POSITION + 1,
            state::VELOCITY,
            state::VELOCITY + 1,
            state::ANGULAR_VELOCITY + 2,
            state::PHASE,
            state::FILTER + CURRENT,
            state::FILTER_RATE + CURRENT + 1,
        ];
        for (name, params, y, u) in planar_points() {
            let seeded = |out_of_plane: bool| -> State<Dual64> {
                std::array::from_fn(|i| {
                    let turn =
                        (state::ORIENTATION..state::ORIENTATION + 4).contains(&i) && y[i] != 0.0;
                    let moved = in_plane_seed.contains(&i)
                        || turn
                        || (out_of_plane && i == state::VELOCITY + 2);
                    Dual64::new(y[i], if moved { 0.3 + 0.01 * i as f64 } else { 0.0 })
                })
            };
            let ud: [Dual64; N_FILTERS] =
                std::array::from_fn(|k| Dual64::new(u[k], if k == AMPLITUDE { 0.7 } else { 0.0 }));
            let mut dynamics = Dynamics::<Dual64>::new(&params);
            let yd = seeded(false);
            let in_plane = evaluate(&mut dynamics, true, &yd, &ud);
            let general = evaluate(&mut dynamics, false, &yd, &ud);
            compare_parts(name, &in_plane, &general, assert_close);
            dynamics.in_plane_forms = true;
            let mut dy = [Dual64::from(0.0); state::LEN];
            dynamics.evaluate(&seeded(true), &ud, &mut dy);
            assert_ne!(dynamics.work.forms, Forms::InPlane, "{name}: V0_z seeded");
        }
    }

    /// A seed out of the plane at a planar state (every state and every input
    /// seeded: a Jacobian-vector product's dense direction) takes the near-plane
    /// forms, which give the general forms' values and first-order parts to round-off:
    /// the first-order parts out of the plane of a product of two are zero in both,
    /// and the sums over the cells differ in order only (the general forms take their
    /// cells two at a time, the near-plane ones one at a time: docs/model.md, "Cells in
    /// lanes").
    #[test]
    fn a_dense_seed_at_a_planar_state_takes_the_near_plane_forms_to_round_off() {
        for (name, params, y, u) in planar_points() {
            let yd: State<Dual64> =
                std::array::from_fn(|i| Dual64::new(y[i], 0.3 + 0.01 * i as f64));
            let ud: [Dual64; N_FILTERS] =
                std::array::from_fn(|k| Dual64::new(u[k], 0.2 - 0.02 * k as f64));
            let mut dynamics = Dynamics::<Dual64>::new(&params);
            let general = evaluate(&mut dynamics, false, &yd, &ud);
            assert_eq!(
                dynamics.work.forms,
                Forms::Space,
                "{name}: general forms asked for"
            );
            dynamics.in_plane_forms = true;
            let mut dy = [Dual64::from(0.0); state::LEN];
            let e = dynamics.evaluate(&yd, &ud, &mut dy);
            assert_eq!(
                dynamics.work.forms,
                Forms::NearPlane,
                "{name}: the near-plane forms"
            );
            assert!(
                dynamics.work.shape.is_near_planar(),
                "{name}: the shape too"
            );
            let near_plane = (dy, e, read_after(&mut dynamics, &yd));
            compare_parts(name, &near_plane, &general, assert_close);
        }
    }

    /// Whether the state y of `params` may take the in-plane forms.
    fn stays_in_plane(params: &Params, y: &State, u: &[f64; N_FILTERS]) -> bool {
        let mut dynamics = Dynamics::<f64>::new(params);
        dynamics.evaluate(y, u, &mut [0.0; state::LEN]);
        dynamics.work.forms == Forms::InPlane
    }

    /// Each way out of the plane, one at a time, from a planar state (head-frame
    /// components, as the predicate reads them); and the planar body with g = 0, or
    /// neutral but rolled under gravity.
    #[test]
    fn every_way_out_of_the_plane_takes_the_general_forms() {
        let params = Params::default();
        let (y, u) = point(&params, GaitInputs::default(), 0.8);
        assert!(stays_in_plane(&params, &y, &u));
        let mut dynamics = Dynamics::<f64>::new(&params);
        dynamics.kinematics(&y, &u);
        let head = Dynamics::head_state(&y);
        let (v0, w0) = (head.v0_head, head.w0_head);
        let water = || Dynamics::water(&head, &y);
        assert!(dynamics.stays_in_plane(v0, w0, &water()));
        let out_of_plane = [
            (
                "vertical velocity",
                Vec3::new(v0.x, v0.y, 1e-3),
                w0,
                water(),
            ),
            ("roll rate", v0, Vec3::new(1e-3, 0.0, w0.z), water()),
            ("pitch rate", v0, Vec3::new(0.0, 1e-3, w0.z), water()),
        ];
        for (what, v0, w0, water) in out_of_plane {
            assert!(!dynamics.stays_in_plane(v0, w0, &water), "{what}");
        }
        let mut current = water();
        current.current.z = 1e-3;
        assert!(
            !dynamics.stays_in_plane(v0, w0, &current),
            "vertical current"
        );
        let mut rate = water();
        rate.current_rate.z = 1e-3;
        assert!(
            !dynamics.stays_in_plane(v0, w0, &rate),
            "vertical current rate"
        );
        let mut moved = y;
        moved[state::FILTER + CURRENT + 2] = 1e-3;
        assert!(
            !stays_in_plane(&params, &moved, &u),
            "a current's vertical filter"
        );
        let mut heavy = Params::default();
        heavy.body.density = 1100.0;
        assert!(!stays_in_plane(&heavy, &y, &u), "a heavy body sinks");
        heavy.fluid.gravity = 0.0;
        assert!(stays_in_plane(&heavy, &y, &u), "unless there is no gravity");
        let mut rolled = y;
        let roll = Quat::from_axis_angle([1.0, 0.0, 0.0], 0.2);
        rolled[state::ORIENTATION..state::ORIENTATION + 4].copy_from_slice(&roll.to_array());
        assert!(
            !stays_in_plane(&params, &rolled, &u),
            "the ballast's couple"
        );
        let helix = GaitInputs {
            pitch_amplitude: 0.08,
            ..GaitInputs::default()
        };
        let (y, u) = point(&params, helix, 0.8);
        assert!(!stays_in_plane(&params, &y, &u), "a 3-D gait");
    }

    /// The dual dynamics of a directional derivative takes a plain shape as
    /// constants (`Shape::set_constant`): it takes the plain shape's planarity with
    /// it, both ways.
    #[test]
    fn a_constant_shape_carries_its_planarity() {
        let params = Params::default();
        let shape_of = |inputs: GaitInputs| {
            let (y, u) = point(&params, inputs, 0.8);
            let mut plain = Dynamics::<f64>::new(&params);
            plain.kinematics(&y, &u);
            plain.work.shape.clone()
        };
        let planar = shape_of(GaitInputs::default());
        let helix = shape_of(GaitInputs {
            pitch_amplitude: 0.08,
            ..GaitInputs::default()
        });
        assert!(planar.is_planar() && !helix.is_planar());
        let mut dual = Dynamics::<Dual64>::new(&params);
        for shape in [&planar, &helix, &planar] {
            dual.work.shape.set_constant(shape);
            assert_eq!(dual.work.shape.is_planar(), shape.is_planar());
        }
    }
}
