//! User-facing attitude angles of the head (docs/model.md §3-D 1): with n = -t1(0)
//! the nose direction, the nose frame (n, -t2, t3) = Rz(yaw) Ry(-pitch) Rx(roll),
//! Z-Y-X angles; pitch = asin(n . e3) is positive nose up, roll positive right
//! side down. Their rates follow from the head's angular velocity by the Z-Y-X
//! kinematic equations (singular at pitch = +-90 degrees, like the angles).
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

use super::kinematics::HeadState;
use super::math::Real;

/// Yaw and roll made continuous across the +-pi branch cut.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Unwrapped {
    /// rad.
    pub heading: f64,
    pub roll: f64,
}

/// The angles (principal values of yaw and roll) and their rates, rad and rad/s,
/// over any scalar (dual numbers carry their directional derivatives).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attitude<T: Real = f64> {
    pub yaw: T,
    pub pitch: T,
    pub roll: T,
    pub yaw_rate: T,
    pub pitch_rate: T,
    pub roll_rate: T,
}

/// The branch of `principal` + 2 pi k nearest `reference`: the integer k is
/// chosen on the value, so the unwrapped angle's derivative is the principal one's.
fn nearest_branch<T: Real>(principal: T, reference: f64) -> T {
    principal + TAU * libm::round((reference - principal.re()) / TAU)
}

impl<T: Real> Attitude<T> {
    pub fn of(head: &HeadState<T>) -> Attitude<T> {
        let r = &head.frame;
        let (nose, left, up) = (-r.c[0], -r.c[1], r.c[2]);
        let yaw = nose.y.atan2(nose.x);
        let pitch = clamp_unit(nose.z).asin();
        let roll = left.z.atan2(up.z);
        // Body rates of the nose frame, then the Z-Y-X equations with theta = -pitch.
        let w = head.w0;
        let (p, q, rz) = (nose.dot(w), left.dot(w), up.dot(w));
        let (s, c) = roll.sin_cos();
        let theta = -pitch;
        let (st, ct) = theta.sin_cos();
        let across = q * s + rz * c;
        Attitude {
            yaw,
            pitch,
            roll,
            yaw_rate: across / ct,
            pitch_rate: -(q * c - rz * s),
            roll_rate: p + across * st / ct,
        }
    }

    /// Heading and roll (yaw and roll on the branches nearest the previous
    /// unwrapped values).
    pub fn unwrapped_angles(&self, previous: Unwrapped) -> (T, T) {
        (
            nearest_branch(self.yaw, previous.heading),
            nearest_branch(self.roll, previous.roll),
        )
    }

    /// Yaw and roll on the branches nearest the previous unwrapped values.
    pub fn unwrap(&self, previous: Unwrapped) -> Unwrapped {
        let (heading, roll) = self.unwrapped_angles(previous);
        Unwrapped {
            heading: heading.re(),
            roll: roll.re(),
        }
    }
}

/// x clamped to [-1, 1] (round-off can leave a unit vector's component just
/// outside); a clamped value is a constant.
fn clamp_unit<T: Real>(x: T) -> T {
    if x.re() > 1.0 {
        T::cst(1.0)
    } else if x.re() < -1.0 {
        T::cst(-1.0)
    } else {
        x
    }
}
