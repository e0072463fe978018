//! The two loops over the cells of an evaluation's loads (docs/model.md §3-D 5, 6,
//! 8), in groups of cells ([`Group`], docs/model.md "Cells in lanes"): two cells per
//! pass over f64 ([`Lanes`](crate::math::lanes::Lanes)), one over dual numbers. Each
//! cell goes through the scalar's own formulas; a sum over the cells is summed lane
//! by lane and its lanes are added at the end, so every platform associates it alike.
use super::{BodyLoads, CellLoads, Section, Sym3, Tensors, Water, hat_sandwich, inertia_times};
use crate::fluid::{self, Friction};
use crate::kinematics::CellKinematics;
use crate::math::known::{
    C, Cross, Dot, Flat, FrameRef, I, Kind, Normal, O, Plane, Scalar, Scalar3, Stores, Vector,
};
use crate::math::lanes::Group;
use crate::math::{Real, Vec3};

/// What the loops read of every group of cells: its kinematics and its constants
/// (of the group's scalar L), and the friction law.
pub(super) struct Cells<'a, L: Real> {
    pub kinematics: &'a [CellKinematics<L>],
    pub sections: &'a [Section<L::Coef>],
    pub friction: &'a Friction,
}

/// Where the net loads of every cell go, one per cell: `net_load` and `spin_load`.
pub(super) type NetLoads<'a, T> = (&'a mut [Vec3<T>], &'a mut [Vec3<T>]);

/// The sums over the cells of the blocks of M q'' = b (before the factor h), as
/// values (a known zero stored as zero).
pub(super) struct Sums<T: Real> {
    pub lin: Sym3<T, T, T>,
    pub ang: Sym3<T, T, T>,
    /// The rows of the sum of Mc hat(d).
    pub cross_block: [Vec3<T>; 3],
    pub b_lin: Vec3<T>,
    pub b_ang: Vec3<T>,
}

/// The loads of every cell without their q''-dependent parts, into `loads` (one
/// record per group), and the sums of the system's blocks (docs/model.md §3-D 6;
/// see `Dynamics::assemble`).
pub(super) fn assemble_cells<T: Real, L, P: Plane<L>>(
    cells: &Cells<'_, L>,
    water: &Water<T>,
    body: &BodyLoads,
    loads: &mut [CellLoads<L>],
) -> Sums<T>
where
    L: Group<T> + Scalar3<O<L, P>, I<L, P>, C<L, P>>,
{
    let (zero, zero_off) = (L::zero(), <O<L, P>>::load(L::zero()));
    let mut lin = Sym3 {
        xx: zero,
        yx: zero,
        yy: zero,
        zx: zero_off,
        zy: zero_off,
        zz: P::constant(L::coef(0.0)),
    };
    let mut ang = Sym3 {
        xx: zero,
        yx: zero,
        yy: zero,
        zx: zero_off,
        zy: zero_off,
        zz: zero,
    };
    let (flat_zero, normal_zero) = (
        Flat::<L, P>::load(Vec3::zero()),
        Normal::<L, P>::load(Vec3::zero()),
    );
    let mut cross_block = (normal_zero, normal_zero, flat_zero);
    let (mut b_lin, mut b_ang) = (flat_zero, normal_zero);
    let current_rate = Flat::<L, P>::load(splat(water.current_rate));
    let up = splat::<T, L>(water.up);
    let groups = cells.kinematics.iter().zip(cells.sections).zip(loads);
    for (group, ((k, c), out)) in groups.enumerate() {
        let (mu, ma2, ma3, ia, j) = (c.mu, c.ma2, c.ma3, c.ia, c.j);
        let r = FrameRef::<L, P>::new(&k.frame);
        let (v, spin) = (Flat::<L, P>::load(k.v), Normal::<L, P>::load(k.spin));
        let section_current_rate = if water.steady {
            None
        } else {
            Some(r.tr_mul_vec(current_rate))
        };
        let reactive = fluid::reactive_loads::<L, P>(ma2, ma3, ia, v, spin, section_current_rate);
        let axial =
            k.v.x
                .abs()
                .each(|l, speed| cells.friction.lineic_factor(group * L::LANES + l, speed));
        let viscous = fluid::viscous_force(axial, c.drag_y, c.drag_z, k.v);
        let local = r.mul_vec(reactive.force + Flat::<L, P>::load(viscous));
        // The Froude-Krylov force of an accelerating current (docs/model.md §3-D 5).
        let fluid_force = if water.steady {
            local
        } else {
            local + current_rate * c.displaced
        };
        let fluid_couple = r.mul_vec(reactive.couple);
        let body_force = P::off(|| up.scale_coef((c.displaced - mu) * body.weight));
        let body_couple = P::off(|| {
            let arm = mu * body.weight * body.ballast_offset;
            k.frame.c[2].cross(up).scale_coef(arm)
        });
        // J w from the section components of w.
        let jw = r.mul_vec(Vector::new(spin.x * j[0], spin.y * j[1], spin.z * j[2]));

        *out = CellLoads {
            fluid_force: fluid_force.store(),
            fluid_couple: fluid_couple.store(),
            body_force: body_force.store(),
            body_couple: body_couple.store(),
            spin_momentum: jw.store(),
        };

        let (t1, t2, t3) = (r.t1(), r.t2(), r.t3());
        let mc = Tensors::<P>::mass(mu, t2, ma2, t3, ma3);
        let jeff = Tensors::<P>::inertia(t1, j[0] + ia, t2, j[1], t3, j[2]);
        let d = Flat::<L, P>::load(k.point.d);
        let load = fluid_force + body_force
            - Tensors::<P>::mul_flat(&mc, Flat::<L, P>::load(k.point.acc_free));
        b_lin = b_lin + load;
        b_ang = b_ang + d.cross(load) + fluid_couple + body_couple
            - Tensors::<P>::mul_normal(&jeff, Normal::<L, P>::load(k.spin_acc_free))
            - Normal::<L, P>::load(k.w).cross(jw);
        let p = Tensors::<P>::rows_cross(&mc, d);
        cross_block = (
            cross_block.0 + p.0,
            cross_block.1 + p.1,
            cross_block.2 + p.2,
        );
        lin = lin + mc;
        ang = ang + jeff + hat_sandwich::<L, P>(p, d);
    }
    let (p0, p1, p2) = cross_block;
    Sums {
        lin: total_tensor(lin, P::real),
        ang: total_tensor(ang, |zz| zz),
        cross_block: [total(p0.store()), total(p1.store()), total(p2.store())],
        b_lin: total(b_lin.store()),
        b_ang: total(b_ang.store()),
    }
}

/// The whole fluid loads of every cell from r'' and dw/dt (head-frame components)
/// and the powers P_f, P_g and dKE/dt over the cells before the factor h (see
/// `Dynamics::complete_loads`), for the water's velocity `current`; with `net`, the
/// net loads into it, one per cell (`net_load`, `spin_load`).
pub(super) fn complete_cells<T: Real, L, P: Plane<L>>(
    cells: &Cells<'_, L>,
    loads: &[CellLoads<L>],
    (acc, ang_acc): (Vec3<T>, Vec3<T>),
    current: Vec3<T>,
    mut net: Option<NetLoads<'_, T>>,
) -> [T; 3]
where
    L: Group<T> + Scalar<O<L, P>, I<L, P>>,
{
    let (acc, ang_acc) = (
        Flat::<L, P>::load(splat(acc)),
        Normal::<L, P>::load(splat(ang_acc)),
    );
    let current = Flat::<L, P>::load(splat(current));
    let (mut fluid, mut gravity, mut kinetic) = (L::zero(), <O<L, P>>::load(L::zero()), L::zero());
    let groups = cells.kinematics.iter().zip(cells.sections).zip(loads);
    for (group, ((k, c), l)) in groups.enumerate() {
        let r = FrameRef::<L, P>::new(&k.frame);
        let (d, free) = (
            Flat::<L, P>::load(k.point.d),
            Flat::<L, P>::load(k.point.acc_free),
        );
        let (vel, spin) = (Flat::<L, P>::load(k.point.vel), Normal::<L, P>::load(k.w));
        let body_force = Vector::<O<L, P>, O<L, P>, O<L, P>>::load(l.body_force);
        let body_couple = Vector::<O<L, P>, O<L, P>, O<L, P>>::load(l.body_couple);
        let spin_momentum = Normal::<L, P>::load(l.spin_momentum);
        let a = acc + ang_acc.cross(d) + free;
        let dw = ang_acc + Normal::<L, P>::load(k.spin_acc_free);
        let fluid_force = Flat::<L, P>::load(l.fluid_force)
            - r.t2() * (r.t2().dot_with(a) * c.ma2)
            - r.t3() * (r.t3().dot_with(a) * c.ma3);
        let fluid_couple =
            Normal::<L, P>::load(l.fluid_couple) - r.t1() * (r.t1().dot_with(dw) * c.ia);
        let jdw = inertia_times(&r, c.j, dw);
        if let Some((net_load, spin_load)) = &mut net {
            let spin_net = jdw + spin.cross(spin_momentum) - fluid_couple - body_couple;
            scatter(
                net_load,
                group,
                (a * c.mu - fluid_force - body_force).store(),
            );
            scatter(spin_load, group, spin_net.store());
        }
        fluid = fluid + fluid_force.dot_with(vel - current) + fluid_couple.dot_with(spin);
        gravity = gravity + body_force.dot_with(vel) + body_couple.dot_with(spin);
        kinetic = kinetic + vel.dot_with(a) * c.mu + spin.dot_with(jdw);
    }
    [fluid.total(), gravity.stored().total(), kinetic.total()]
}

/// Every cell's lane of `v` into its cell's place in `to` (none for the padding).
#[inline(always)]
fn scatter<T: Real, L: Group<T>>(to: &mut [Vec3<T>], group: usize, v: Vec3<L>) {
    for l in 0..L::LANES {
        if let Some(out) = to.get_mut(group * L::LANES + l) {
            *out = Vec3::new(v.x.lane(l), v.y.lane(l), v.z.lane(l));
        }
    }
}

/// The same vector in every lane.
#[inline(always)]
fn splat<T: Real, L: Group<T>>(v: Vec3<T>) -> Vec3<L> {
    Vec3::new(L::gather(|_| v.x), L::gather(|_| v.y), L::gather(|_| v.z))
}

/// The sum of the lanes of each component.
#[inline(always)]
fn total<T: Real, L: Group<T>>(v: Vec3<L>) -> Vec3<T> {
    Vec3::new(v.x.total(), v.y.total(), v.z.total())
}

/// A tensor's lanes summed, its known components stored; `zz` gives its zz as a value.
#[inline(always)]
fn total_tensor<T: Real, L: Group<T> + Kind<L>, Off: Kind<L>, Z>(
    s: Sym3<L, Off, Z>,
    zz: impl Fn(Z) -> L,
) -> Sym3<T, T, T> {
    Sym3 {
        xx: s.xx.total(),
        yx: s.yx.total(),
        yy: s.yy.total(),
        zx: s.zx.stored().total(),
        zy: s.zy.stored().total(),
        zz: zz(s.zz).total(),
    }
}

#[cfg(test)]
mod tests {
    use super::super::{BodyLoads, CellLoads, Dynamics, Section, State, Sym3};
    use super::{Cells, Sums, assemble_cells, complete_cells};
    use crate::gait::N_FILTERS;
    use crate::kinematics::CellKinematics;
    use crate::math::Vec3;
    use crate::math::known::Space;
    use crate::math::lanes::Lanes;
    use crate::params::{GaitInputs, Params};
    use crate::swimmer::Swimmer;

    /// The helix's state at t = 1.3 s on `cells` cells, and its inputs.
    fn helix_point(cells: usize) -> (Params, State, [f64; N_FILTERS]) {
        let mut params = Params::default();
        params.solver.cells = cells;
        let inputs = GaitInputs {
            pitch_amplitude: 0.08,
            pitch_phase: std::f64::consts::FRAC_PI_2,
            ..GaitInputs::default()
        };
        let mut swimmer = Swimmer::new(params.clone(), inputs).unwrap();
        swimmer.advance_to(1.3).unwrap();
        (params, *swimmer.state(), inputs.to_array())
    }

    fn sums_numbers(s: &Sums<f64>) -> Vec<f64> {
        let sym = |t: &Sym3<f64, f64, f64>| [t.xx, t.yx, t.yy, t.zx, t.zy, t.zz];
        let mut v: Vec<f64> = sym(&s.lin).into_iter().chain(sym(&s.ang)).collect();
        for w in s.cross_block.iter().chain([&s.b_lin, &s.b_ang]) {
            v.extend(w.to_array());
        }
        v
    }

    fn loads_numbers(l: &CellLoads<f64>) -> Vec<f64> {
        [
            l.fluid_force,
            l.fluid_couple,
            l.body_force,
            l.body_couple,
            l.spin_momentum,
        ]
        .iter()
        .flat_map(|v| v.to_array())
        .collect()
    }

    fn assert_close(what: &str, a: &[f64], b: &[f64]) {
        let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(scale > 0.0, "{what}: all zero");
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            assert!(
                (x - y).abs() <= 1e-13 * scale,
                "{what}[{k}]: {x} in pairs, {y} one by one"
            );
        }
    }

    #[test]
    fn the_loops_give_in_pairs_of_cells_what_they_give_one_cell_at_a_time() {
        // Each cell's loads are the same bits in its lane as alone (each lane rounds
        // as the scalar); the sums over the cells only associate otherwise. An odd N
        // pads its last pair: a padding that added anything, or a lane read from the
        // wrong cell, would move the sums by a cell's share.
        for cells in [9, 10, 101] {
            let (params, y, u) = helix_point(cells);
            let mut dynamics = Dynamics::<f64>::new(&params);
            let mut dy = [0.0; crate::layout::state::LEN];
            dynamics.evaluate(&y, &u, &mut dy);
            let head = Dynamics::head_state(&y);
            let water = Dynamics::water(&head, &y);
            let body = BodyLoads {
                weight: dynamics.gravity,
                ballast_offset: dynamics.ballast_offset,
            };
            let geom = &dynamics.geom;
            let sections = Section::all(geom, &dynamics.resistance);
            let alone: Vec<CellKinematics<f64>> =
                (0..cells).map(|i| dynamics.work.cell(i)).collect();
            let one_by_one = Cells {
                kinematics: &alone,
                sections: &Section::grouped::<f64, f64>(&sections),
                friction: &dynamics.friction,
            };
            let pairs = dynamics.work.paired.cells(&dynamics.friction);
            let mut loads_alone = vec![CellLoads::<f64>::default(); cells];
            let mut loads_pairs = vec![CellLoads::<Lanes>::default(); cells.div_ceil(2)];
            let s1 =
                assemble_cells::<f64, f64, Space>(&one_by_one, &water, &body, &mut loads_alone);
            let s2 = assemble_cells::<f64, Lanes, Space>(&pairs, &water, &body, &mut loads_pairs);
            let what = format!("N = {cells}, sums");
            assert_close(&what, &sums_numbers(&s2), &sums_numbers(&s1));
            for (i, alone) in loads_alone.iter().enumerate() {
                let paired = pairs_lane(&loads_pairs[i / 2], i % 2);
                assert_eq!(
                    loads_numbers(&paired),
                    loads_numbers(alone),
                    "N = {cells}, cell {i}"
                );
            }
            let (acc, ang_acc) = (Vec3::new(0.3, -0.1, 0.05), Vec3::new(0.2, 0.7, -0.4));
            let z = Vec3::zero();
            let (mut n1, mut m1, mut n2, mut m2) = (
                vec![z; cells],
                vec![z; cells],
                vec![z; cells],
                vec![z; cells],
            );
            let p1 = complete_cells::<f64, f64, Space>(
                &one_by_one,
                &loads_alone,
                (acc, ang_acc),
                water.current,
                Some((&mut n1, &mut m1)),
            );
            let p2 = complete_cells::<f64, Lanes, Space>(
                &pairs,
                &loads_pairs,
                (acc, ang_acc),
                water.current,
                Some((&mut n2, &mut m2)),
            );
            assert_close(&format!("N = {cells}, powers"), &p2, &p1);
            assert_eq!((n1, m1), (n2, m2), "N = {cells}: net loads");
        }
    }

    /// Lane l of a pair's loads.
    fn pairs_lane(l: &CellLoads<Lanes>, lane: usize) -> CellLoads<f64> {
        use crate::math::lanes::Group;
        let v = |v: Vec3<Lanes>| Vec3::new(v.x.lane(lane), v.y.lane(lane), v.z.lane(lane));
        CellLoads {
            fluid_force: v(l.fluid_force),
            fluid_couple: v(l.fluid_couple),
            body_force: v(l.body_force),
            body_couple: v(l.body_couple),
            spin_momentum: v(l.spin_momentum),
        }
    }
}
