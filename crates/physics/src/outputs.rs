//! What the swimmer reports (docs/fmu-interface.md §2.4, docs/model.md §3-D 10), in
//! user-facing conventions (docs/model.md §3-D 1): the nose direction n = -t1(0), its
//! yaw (heading, unwrapped), pitch (nose up positive) and roll (right side down
//! positive).
use serde::{Deserialize, Serialize};

use crate::math::Real;

/// Number of bending-moment stations, at X = i L / 10 for i = 1..=9.
pub const BENDING_STATIONS: usize = 9;

/// The outputs over a scalar: `f64`, or dual numbers whose derivative parts
/// are the outputs' directional derivatives ([`Outputs::tangent`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs<T = f64> {
    /// s.
    pub time: f64,
    /// Nose position, m (z up).
    pub head_x: T,
    pub head_y: T,
    pub head_z: T,
    /// Yaw of the nose direction, rad, unwrapped.
    pub heading: T,
    /// Pitch of the nose direction, asin(n . e3), rad.
    pub pitch: T,
    /// Roll of t3 about the nose direction, rad, unwrapped.
    pub roll: T,
    /// Nose velocity in the world frame (over ground), m/s.
    pub head_vx: T,
    pub head_vy: T,
    pub head_vz: T,
    /// Horizontal nose velocity over ground along the horizontal nose direction, m/s.
    pub forward_speed: T,
    /// Horizontal nose velocity over ground across the horizontal nose direction,
    /// positive to the nose's left (e3 x nose direction), m/s.
    pub lateral_speed: T,
    /// |V0 - U_c|: the nose's speed through the water, m/s.
    pub speed_through_water: T,
    /// Time derivatives of heading, pitch and roll, rad/s.
    pub yaw_rate: T,
    pub pitch_rate: T,
    pub roll_rate: T,
    /// Tail tip position, m.
    pub tail_x: T,
    pub tail_y: T,
    pub tail_z: T,
    /// Centre of mass, m.
    pub com_x: T,
    pub com_y: T,
    pub com_z: T,
    /// P_f: power transferred to the fluid, W (docs/model.md §8).
    pub power_fluid: T,
    /// P_act: power delivered by the actuators, W (docs/model.md §7).
    pub power_actuation: T,
    /// Time integrals of P_f and P_act since initialisation, J.
    pub energy_fluid: T,
    pub energy_actuation: T,
    /// KE of the body (docs/model.md §3-D 8), J.
    pub kinetic_energy: T,
    /// Completed gait cycles.
    pub cycle_count: u64,
    /// Over the last completed cycle (0 before the first): mean speed through the water m/s,
    /// mean speed over ground m/s, mean fluid power W, efficiency eta_f and Strouhal number
    /// (relative to the water, docs/model.md §3-D 8).
    pub cycle_mean_speed: T,
    pub cycle_mean_ground_speed: T,
    pub cycle_mean_power: T,
    pub cycle_efficiency: T,
    pub cycle_strouhal: T,
    /// Internal moment at X = i L / 10, i = 1..=9, N m: C . t3 (bending in the
    /// horizontal plane, the 2-D C), C . t2 (bending in the vertical plane), C . t1 (torsion).
    pub bending: [T; BENDING_STATIONS],
    pub pitch_bending: [T; BENDING_STATIONS],
    pub torsion: [T; BENDING_STATIONS],
}

impl<T: Real> Outputs<T> {
    /// Every output through `f` (the integer cycle count and the time as they are).
    pub fn map<U>(&self, f: impl Fn(T) -> U) -> Outputs<U> {
        let f = &f;
        let array = |a: &[T; BENDING_STATIONS]| a.map(f);
        Outputs {
            time: self.time,
            head_x: f(self.head_x),
            head_y: f(self.head_y),
            head_z: f(self.head_z),
            heading: f(self.heading),
            pitch: f(self.pitch),
            roll: f(self.roll),
            head_vx: f(self.head_vx),
            head_vy: f(self.head_vy),
            head_vz: f(self.head_vz),
            forward_speed: f(self.forward_speed),
            lateral_speed: f(self.lateral_speed),
            speed_through_water: f(self.speed_through_water),
            yaw_rate: f(self.yaw_rate),
            pitch_rate: f(self.pitch_rate),
            roll_rate: f(self.roll_rate),
            tail_x: f(self.tail_x),
            tail_y: f(self.tail_y),
            tail_z: f(self.tail_z),
            com_x: f(self.com_x),
            com_y: f(self.com_y),
            com_z: f(self.com_z),
            power_fluid: f(self.power_fluid),
            power_actuation: f(self.power_actuation),
            energy_fluid: f(self.energy_fluid),
            energy_actuation: f(self.energy_actuation),
            kinetic_energy: f(self.kinetic_energy),
            cycle_count: self.cycle_count,
            cycle_mean_speed: f(self.cycle_mean_speed),
            cycle_mean_ground_speed: f(self.cycle_mean_ground_speed),
            cycle_mean_power: f(self.cycle_mean_power),
            cycle_efficiency: f(self.cycle_efficiency),
            cycle_strouhal: f(self.cycle_strouhal),
            bending: array(&self.bending),
            pitch_bending: array(&self.pitch_bending),
            torsion: array(&self.torsion),
        }
    }
}

impl Outputs<num_dual::Dual64> {
    /// The directional derivatives the dual parts carry, in the outputs' layout
    /// (the time, 0; the cycle count and metrics, constant between events: 0).
    pub fn tangent(&self) -> Outputs {
        Outputs {
            time: 0.0,
            cycle_count: 0,
            ..self.map(|v| v.eps)
        }
    }
}
