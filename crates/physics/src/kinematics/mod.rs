//! Kinematics by cumulative integration along the body (docs/model.md §3-D 4).
//!
//! The discrete body is a chain of N straight segments joined at the nodes
//! X_i = i h. Segment i turns from node i to node i + 1 by the rotation
//! exp(hat(K_i h)), taken in two halves exp(hat(K_i h / 2)) about its midpoint,
//! where its frame R_mid and its tangent t1 = R_mid e1 live; its midpoint is
//! the mean of its two nodes. In the plane this is the 2-D model's midpoint
//! rule, phi_mid = phi_i + kappa_i h / 2.
//!
//! Every rate is the exact time derivative of these discrete positions and
//! frames: the section spin Om (R_s^T dR_s/dt = hat(Om)) and its rate go through
//! each half rotation E = exp(hat(theta)) as Om' = E^T Om + J_r(theta) dtheta/dt,
//! J_r being the right Jacobian of SO(3). So the loads' power balances the
//! kinetic energy to round-off (docs/model.md §3-D 9.4).
//!
//! Everything here is in head-frame components (the basis R0 = [t1 t2 t3](0));
//! `dynamics` turns the head's accelerations back into the world.
//!
//! A planar body (K2 = 0, its head moving in its plane) takes the same formulas as
//! the body in space, with its out-of-plane components known to be zero at compile
//! time (`math::known`): the in-plane arithmetic without a second copy of it.
mod body;
mod half_turn;
mod head;
mod rodrigues;
mod shape;
mod tail_tip;

pub use body::{CellKinematics, PointKinematics, body_kinematics};
pub use head::HeadState;
pub use shape::Shape;
pub use tail_tip::TailTip;

#[cfg(test)]
mod tests {
    use super::half_turn::{HalfTurn, HalfTurns, HalfTurnsRef, stored};
    use super::shape::{chain_frames, chain_spins};
    use super::*;
    use crate::gait::Strain;
    use crate::geometry::Geometry;
    use crate::jet::Jet;
    use crate::math::Vec3;
    use crate::math::known::{InPlane, Space};
    use crate::params::{BodyParams, FluidParams, HydroParams};

    /// The shape at a time t of strains given as functions of t, for finite differences.
    fn shape_at(geom: &Geometry, t: f64) -> Shape<f64> {
        let mut shape = Shape::with_cells(geom.cells);
        for (i, s) in shape.strain.iter_mut().enumerate() {
            let x = geom.x_mid[i];
            // Strains whose direction turns in time, with exact jets.
            let (a, b) = (7.0 * x - 5.0 * t, 6.0 * x - 5.0 * t + 0.9);
            let k3 = Jet::new(3.0 * a.sin() + 0.5, -15.0 * a.cos(), -75.0 * a.sin());
            let k2 = Jet::new(2.0 * b.cos(), 10.0 * b.sin(), -50.0 * b.cos());
            *s = Strain { k2, k3 };
        }
        shape.integrate(geom);
        shape
    }

    #[test]
    fn a_planar_body_gives_the_general_forms_values() {
        // K2 = 0 throughout; |theta|^2 in all three Rodrigues regimes.
        let strain: Vec<Strain<f64>> = (0..60)
            .map(|i| {
                let x = i as f64 * 0.05;
                let k3 = Jet::new(25.0 * x * x.cos() - 4.0, -2.0 * x, 5.0 * x.sin());
                Strain {
                    k2: Jet::zero(),
                    k3,
                }
            })
            .collect();
        let (n, half_length) = (strain.len(), 0.02);
        let mut turns = HalfTurns::with_cells(n);
        turns.compute(&strain, half_length);
        assert!(turns.planar);
        let planar = turns.cells(n);
        for (i, k) in strain.iter().enumerate() {
            // == on f64: equal values, whatever the sign of an exact zero.
            let got = planar.get::<InPlane>(i);
            let expected = HalfTurn::<f64, Space>::new(*k, half_length);
            assert_eq!(got.rotation.store(), expected.rotation.store(), "cell {i}");
            let (planar_spin, general_spin) = (
                [got.spin, got.spin_rate].map(stored::<f64, InPlane>),
                [expected.spin, expected.spin_rate].map(stored::<f64, Space>),
            );
            assert_eq!(planar_spin, general_spin, "cell {i}");
        }
        let mut general = turns.cells(n);
        general.planar = false;
        let chains = |turns: &HalfTurnsRef<'_, f64>| {
            let mut shape = Shape::with_cells(n);
            chain_frames(turns, &mut shape.mid_frame, &mut shape.node_frame);
            chain_spins(
                turns,
                &mut shape.mid_spin,
                &mut shape.mid_spin_rate,
                &mut shape.half_turn_rate,
            );
            shape.turns.planar = turns.planar;
            shape.chain_positions(2.0 * half_length);
            shape
        };
        let (a, b) = (chains(&planar), chains(&general));
        assert_eq!(a.mid_frame, b.mid_frame);
        assert_eq!(a.node_frame, b.node_frame);
        assert_eq!(a.mid_spin, b.mid_spin);
        assert_eq!(a.mid_spin_rate, b.mid_spin_rate);
        assert_eq!(a.half_turn_rate, b.half_turn_rate);
        assert_eq!(a.xi, b.xi);
        assert_eq!(a.xi_rate, b.xi_rate);
        assert_eq!(a.xi_acc, b.xi_acc);
        assert!(a.node_frame[n].c[0].y.abs() > 0.1, "the body bends");
        assert!(a.xi_acc[n].norm() > 0.1, "the body moves");
    }

    #[test]
    fn the_tail_tip_alone_is_the_integrated_shapes_to_the_bit() {
        let geom = Geometry::new(
            &BodyParams::default(),
            &FluidParams::default(),
            &HydroParams::default(),
            40,
        );
        let bent = shape_at(&geom, 0.3);
        // The same K3 with K2 = 0, then K2 = 0 up to the middle only.
        let mut planar = bent.clone();
        planar.strain.iter_mut().for_each(|k| k.k2 = Jet::zero());
        let mut half_planar = bent.clone();
        half_planar.strain[..20]
            .iter_mut()
            .for_each(|k| k.k2 = Jet::zero());
        for mut shape in [bent, planar, half_planar] {
            shape.integrate(&geom);
            let mut tip = TailTip::new(&geom);
            for k in &shape.strain {
                tip.cross_cell(k.k2.v, k.k3.v);
            }
            // Bit for bit in space; in the plane, == (up to the sign of an exact zero).
            assert_eq!(tip.xi, shape.xi[geom.cells]);
            let xi = tip.xi;
            assert!(xi.norm() > 0.1, "a bent body of length 1 m: {xi:?}");
        }
    }

    #[test]
    fn shape_rates_are_the_time_derivatives_of_the_discrete_shape() {
        let geom = Geometry::new(
            &BodyParams::default(),
            &FluidParams::default(),
            &HydroParams::default(),
            40,
        );
        let (t, e) = (0.3, 1e-4);
        let (a, b, c) = (
            shape_at(&geom, t - e),
            shape_at(&geom, t),
            shape_at(&geom, t + e),
        );
        for i in [7, 23, 40] {
            let fd_rate = (c.xi[i] - a.xi[i]) * (0.5 / e);
            let fd_acc = (c.xi[i] - b.xi[i] * 2.0 + a.xi[i]) * (1.0 / (e * e));
            assert!((fd_rate - b.xi_rate[i]).norm() < 1e-6, "node {i} rate");
            assert!((fd_acc - b.xi_acc[i]).norm() < 1e-3, "node {i} acc");
        }
        for i in [3, 19, 39] {
            // R^T dR/dt = hat(Om): Om from the frames' finite differences.
            let r = b.mid_frame[i];
            let d = |k: usize| (c.mid_frame[i].c[k] - a.mid_frame[i].c[k]) * (0.5 / e);
            let om = Vec3::new(r.c[2].dot(d(1)), r.c[0].dot(d(2)), r.c[1].dot(d(0)));
            assert!(
                (om - b.mid_spin[i]).norm() < 1e-6,
                "cell {i}: {om:?} vs {:?}",
                b.mid_spin[i]
            );
            let fd_spin_rate = (c.mid_spin[i] - a.mid_spin[i]) * (0.5 / e);
            assert!(
                (fd_spin_rate - b.mid_spin_rate[i]).norm() < 1e-5,
                "cell {i} spin rate"
            );
            for j in 0..3 {
                for k in 0..3 {
                    let expected = if j == k { 1.0 } else { 0.0 };
                    assert!((r.c[j].dot(r.c[k]) - expected).abs() < 1e-13);
                }
            }
        }
    }
}
