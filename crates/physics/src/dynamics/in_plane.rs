//! The balance of spec-3d sections 5 to 8 for a body that stays in its plane: a
//! planar shape ([`Shape::is_planar`](crate::kinematics::Shape::is_planar)) whose
//! head moves in that plane, in still or plane-bound water, with no net weight out
//! of it ([`Dynamics::stays_in_plane`]). Every vector then has no third head-frame
//! component, every section frame is [t1 t2 e3] and every spin, couple and moment
//! lies along e3.
//!
//! The kinematics, the loads' sweep, the completion of the loads and the kinetic
//! energy take their general formulas over the plane's known zeros
//! (`math::known`). The assembly of the 6x6 system below is still a second copy:
//! the general loop without its products by those zeros and ones, giving the same
//! values (`fluid::reactive_loads` with v3 = 0 and the spin along t3 among them)
//! up to the sign of an exact zero (a test compares them with the general forms
//! bit for bit). It is kept because the general assembly over the plane's zeros
//! does not reduce to it: the roll and pitch rows of the angular block (and their
//! coupling to heave) are not zero in the plane, only decoupled from the in-plane
//! rows, and the plane replaces that block by an identity. Sharing it would take,
//! besides that override, an f64 kind for the diagonals that are constants in the
//! plane (mu in the mass tensor, j3 in the angular one: the in-plane bits and counts
//! are those of their f64 sums, not of a dual constant's) and a known-zero kind for
//! a steady current's rate. The out-of-plane
//! accelerations are exactly zero, so the 6x6 system keeps its general solve with
//! that identity: the Cholesky factors of the in-plane rows are the same numbers
//! either way, since their coupling to that block is zero.
use super::super::math::{Real, Vec3};
use super::{CellLoads, Dynamics, Nose, System, Water};

/// The in-plane entries of the system's sums over the segments, before the factor h.
struct PlaneBlocks<T: Real> {
    /// The sum of Mc: (xx, yx, yy), kg/m.
    lin: [T; 3],
    /// The third components of the rows x and y of the sum of Mc hat(d), kg.
    cross_z: [T; 2],
    /// The angular block's zz entry, kg m.
    ang_zz: T,
    /// b's linear (x, y) and angular (z) rows, N/m and N.
    b_lin: [T; 2],
    b_ang_z: T,
}

impl<T: Real> Dynamics<T> {
    /// Whether this evaluation may take the in-plane forms: the shape is planar and
    /// nothing moves or pushes the body out of its plane. v0, w0, the current, its
    /// rate and `up` in head-frame components; the weight is out of the plane
    /// unless g = 0 or every section is neutral with the head upright (or upside
    /// down), where the ballast's couple t3 x up vanishes too.
    pub(super) fn stays_in_plane(&self, v0: Vec3<T>, w0: Vec3<T>, water: &Water<T>) -> bool {
        self.in_plane_forms
            && self.work.shape.is_planar()
            && v0.z.is_zero()
            && w0.x.is_zero()
            && w0.y.is_zero()
            && water.current.z.is_zero()
            && water.current_rate.z.is_zero()
            && (self.gravity == 0.0
                || (self.neutral && water.up.x.is_zero() && water.up.y.is_zero()))
    }

    /// [`Self::assemble`] in the plane: the rows and columns of V0_x, V0_y and w0_z
    /// (a second copy of the assembly; the module's documentation says why).
    pub(super) fn assemble_in_plane(
        &mut self,
        water: &Water<T>,
        nose: &Nose<T>,
        tail: Vec3<T>,
    ) -> System<T> {
        let zero = T::zero();
        let g = &self.geom;
        let mut sum = PlaneBlocks {
            lin: [zero; 3],
            cross_z: [zero; 2],
            ang_zz: zero,
            b_lin: [zero; 2],
            b_ang_z: zero,
        };
        let w = &mut self.work;
        let cells = w.cells.iter().zip(&self.sections).zip(&mut w.loads);
        for (i, ((k, c), out)) in cells.enumerate() {
            let (t1, t2) = (k.frame.c[0], k.frame.c[1]);
            let (v1, v2, spin) = (k.v.x, k.v.y, k.spin.z);
            // fluid::reactive_loads with v3 = 0 and the spin along t3: p = (0, p2, 0).
            let p2 = v2 * c.ma2;
            let g_y = -(v1 * spin);
            let rate2 = if water.steady {
                g_y * c.ma2
            } else {
                let cr = water.current_rate;
                (g_y - (t2.x * cr.x + t2.y * cr.y)) * c.ma2
            };
            let viscous =
                self.resistance
                    .cell_viscous_force(&self.friction, g, i, Vec3::new(v1, v2, zero));
            let (f1, f2) = (spin * p2 + viscous.x, -rate2 + viscous.y);
            let mut force = [t1.x * f1 + t2.x * f2, t1.y * f1 + t2.y * f2];
            if !water.steady {
                // The Froude-Krylov force of an accelerating current (spec-3d section 5).
                let cr = water.current_rate;
                force = [force[0] + cr.x * c.displaced, force[1] + cr.y * c.displaced];
            }
            let couple = -(v1 * p2);
            let spin_momentum = spin * c.j[2];
            *out = CellLoads {
                fluid_force: Vec3::new(force[0], force[1], zero),
                fluid_couple: Vec3::new(zero, zero, couple),
                body_force: Vec3::zero(),
                body_couple: Vec3::zero(),
                spin_momentum: Vec3::new(zero, zero, spin_momentum),
            };

            // Mc = mu I + m_a2 t2 t2^T + m_a3 e3 e3^T in the plane.
            let (x, y) = (t2.x * c.ma2, t2.y * c.ma2);
            let mc = [x * t2.x + c.mu, y * t2.x, y * t2.y + c.mu];
            let (d, a) = (k.point.d, k.point.acc_free);
            let load = [
                force[0] - (mc[0] * a.x + mc[1] * a.y),
                force[1] - (mc[1] * a.x + mc[2] * a.y),
            ];
            sum.b_lin = [sum.b_lin[0] + load[0], sum.b_lin[1] + load[1]];
            sum.b_ang_z =
                sum.b_ang_z + (d.x * load[1] - d.y * load[0]) + couple - k.spin_acc_free.z * c.j[2];
            // The third components of the rows of Mc hat(d).
            let p = [mc[0] * d.y - mc[1] * d.x, mc[1] * d.y - mc[2] * d.x];
            sum.cross_z = [sum.cross_z[0] + p[0], sum.cross_z[1] + p[1]];
            sum.lin = std::array::from_fn(|e| sum.lin[e] + mc[e]);
            sum.ang_zz = sum.ang_zz + c.j[2] + (p[0] * d.y - p[1] * d.x);
        }
        self.finish_system_in_plane(sum, nose, tail)
    }

    /// [`Self::finish_system`] in the plane, with an identity in place of the
    /// out-of-plane block.
    fn finish_system_in_plane(
        &self,
        sum: PlaneBlocks<T>,
        nose: &Nose<T>,
        tail: Vec3<T>,
    ) -> System<T> {
        let h = self.geom.h;
        let mut sys = System::zero();
        for i in 2..5 {
            sys.m[i][i] = T::cst(1.0);
        }
        let ma1 = self.geom.ma1_head;
        sys.m[0][0] = sum.lin[0] * h + ma1;
        sys.m[1][0] = sum.lin[1] * h;
        sys.m[1][1] = sum.lin[2] * h;
        sys.m[5][0] = -(sum.cross_z[0] * h);
        sys.m[5][1] = -(sum.cross_z[1] * h);
        sys.m[5][5] = sum.ang_zz * h;
        let tail_arm = self.work.nodes[self.geom.cells].d;
        sys.b[0] = sum.b_lin[0] * h + tail.x + self.nose_free_load(nose);
        sys.b[1] = sum.b_lin[1] * h + tail.y;
        sys.b[5] = sum.b_ang_z * h + (tail_arm.x * tail.y - tail_arm.y * tail.x);
        sys
    }
}

#[cfg(test)]
mod tests {
    use num_dual::Dual64;

    use super::super::{Dynamics, Evaluation, State, state};
    use crate::gait::{AMPLITUDE, CURRENT, N_FILTERS};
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
        assert_eq!(dynamics.work.in_plane, in_plane, "the forms asked for");
        let swept_power = dynamics.internal_loads();
        let head = Dynamics::head_state(y);
        let (p, l) = dynamics.impulse(&head);
        let (kinetic, zero) = (dynamics.kinetic_energy(), T::zero());
        let mut read = vec![p, l, dynamics.centre_of_mass_offset(&head)];
        read.push(Vec3::new(kinetic, swept_power, zero));
        let w = &dynamics.work;
        for k in &w.cells {
            read.extend([k.point.d, k.point.vel, k.point.acc_free, k.v, k.spin, k.w]);
            read.push(k.spin_acc_free);
        }
        read.extend(w.nodes.iter().flat_map(|p| [p.d, p.vel, p.acc_free]));
        read.extend(w.net_load.iter().chain(&w.spin_load));
        read.extend(w.internal_force.iter().chain(&w.internal_moment));
        (dy, e, read)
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
    /// upside down: turns about the vertical, and the norm.
    #[test]
    fn dual_numbers_in_the_plane_take_the_in_plane_forms_to_the_bit() {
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
            let (dy_p, e_p, read_p) = evaluate(&mut dynamics, true, &yd, &ud);
            let (dy_g, e_g, read_g) = evaluate(&mut dynamics, false, &yd, &ud);
            for part in [|d: Dual64| d.re, |d: Dual64| d.eps] {
                let numbers = |v: &[Dual64]| v.iter().map(|d| part(*d)).collect::<Vec<f64>>();
                let vectors = |v: &[Vec3<Dual64>]| {
                    v.iter()
                        .flat_map(|v| v.to_array())
                        .map(part)
                        .collect::<Vec<f64>>()
                };
                assert_same(name, &numbers(&dy_p), &numbers(&dy_g));
                let (ep, eg) = (evaluation_numbers(&e_p), evaluation_numbers(&e_g));
                assert_same(name, &numbers(&ep), &numbers(&eg));
                assert_same(name, &vectors(&read_p), &vectors(&read_g));
            }
            dynamics.in_plane_forms = true;
            let mut dy = [Dual64::from(0.0); state::LEN];
            dynamics.evaluate(&seeded(true), &ud, &mut dy);
            assert!(!dynamics.work.in_plane, "{name}: V0_z seeded");
        }
    }

    /// Whether the state y of `params` may take the in-plane forms.
    fn stays_in_plane(params: &Params, y: &State, u: &[f64; N_FILTERS]) -> bool {
        let mut dynamics = Dynamics::<f64>::new(params);
        dynamics.evaluate(y, u, &mut [0.0; state::LEN]);
        dynamics.work.in_plane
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
