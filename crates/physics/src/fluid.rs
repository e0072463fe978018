//! Fluid loads on the body (docs/model.md §5, §3-D 5): reactive
//! (Lighthill) and resistive (viscous) parts, in a section's own frame, for its
//! velocity relative to the water. Every function returns a load in SI units;
//! the parts that depend on the head's acceleration q'' are left to `dynamics`,
//! which needs them as added mass.
use super::geometry::Geometry;
use super::math::known::{Cross, Flat, I, Normal, O, Plane, Scalar, Vector, Zero};
use super::math::{Real, Vec3};
use super::params::{FluidParams, HydroParams};

/// The coefficients of the resistive loads, resolved once per swimmer.
#[derive(Clone, Copy, Debug)]
pub struct Resistance {
    /// rho, kg/m^3.
    pub rho: f64,
    /// nu, m^2/s.
    pub nu: f64,
    pub cd2: f64,
    pub cp: f64,
    pub cf_laminar: f64,
    pub cf_turbulent: f64,
    pub re_transition: f64,
    pub tail_force: bool,
}

impl Resistance {
    /// `hydro.cf_scale` multiplies both friction laws here, so that the swimming body and
    /// the towed drag F_r of eta_f (the drag of the same body) use the same C_f.
    pub fn new(fluid: &FluidParams, hydro: &HydroParams) -> Self {
        Resistance {
            rho: fluid.density,
            nu: fluid.kinematic_viscosity,
            cd2: hydro.cd2,
            cp: hydro.cp,
            cf_laminar: hydro.cf_scale * hydro.cf_laminar,
            cf_turbulent: hydro.cf_scale * hydro.cf_turbulent,
            re_transition: hydro.re_transition,
            tail_force: hydro.tail_force,
        }
    }

    /// integral over the cell [x_a, x_b] of C_f(Re_X), Re_X = speed X / nu (docs/model.md §5),
    /// with the X^(-1/2) and X^(-1/5) factors integrated exactly, so the
    /// singular nose cell is exact too. Zero speed gives zero.
    ///
    /// The same law as [`Friction::cell_factor`], which the right-hand side uses, in
    /// another order of operations: evaluated through `Friction`, the towed drag F_r
    /// differs from this one in the last bits for most speeds, which would move the
    /// recorded efficiency eta_f (docs/model.md §8); so F_r keeps this form.
    #[inline]
    pub fn cell_friction_integral(&self, geom: &Geometry, cell: usize, speed: f64) -> f64 {
        if speed <= 0.0 {
            return 0.0;
        }
        let (xa, xb) = (cell as f64 * geom.h, (cell + 1) as f64 * geom.h);
        let x_tr = self.re_transition * self.nu / speed;
        let laminar = |sqrt_a: f64, sqrt_b: f64| {
            self.cf_laminar * (self.nu / speed).sqrt() * 2.0 * (sqrt_b - sqrt_a)
        };
        let turbulent = |p45_a: f64, p45_b: f64| {
            self.cf_turbulent * libm::pow(self.nu / speed, 0.2) * 1.25 * (p45_b - p45_a)
        };
        let (sa, sb) = (geom.sqrt_node[cell], geom.sqrt_node[cell + 1]);
        let (pa, pb) = (geom.pow45_node[cell], geom.pow45_node[cell + 1]);
        if x_tr >= xb {
            laminar(sa, sb)
        } else if x_tr <= xa {
            turbulent(pa, pb)
        } else {
            laminar(sa, x_tr.sqrt()) + turbulent(libm::pow(x_tr, 0.8), pb)
        }
    }

    /// Nose pressure drag F_vH = -(1/2) rho C_p S |v1(0)| v1(0) along t1(0), N.
    #[inline]
    pub fn nose_drag<T: Real>(&self, geom: &Geometry, v1_nose: T) -> T {
        v1_nose.abs() * v1_nose * (-0.5 * self.rho * self.cp * geom.nose_area)
    }

    /// F_r(v): drag of the straight body towed at speed v (docs/model.md §8), N.
    pub fn towed_drag(&self, geom: &Geometry, speed: f64) -> f64 {
        let v = speed.abs();
        let friction: f64 = (0..geom.cells)
            .map(|i| {
                0.5 * self.rho * geom.perimeter[i] * self.cell_friction_integral(geom, i, v) * v * v
            })
            .sum();
        friction + 0.5 * self.rho * self.cp * geom.nose_area * v * v
    }
}

/// The axial friction law of docs/model.md §5 resolved once per swimmer over the cells
/// of its geometry: every factor that does not depend on the speed (the powers of
/// nu, of Re_tr nu and of the node abscissae, the perimeter over h) is taken here,
/// so that an evaluation takes one root or power per cell and nothing else
/// transcendental. Built from fixed parameters only (no tunable enters it).
#[derive(Clone, Debug)]
pub struct Friction {
    /// Re_tr nu, m^2/s: the transition abscissa times the speed.
    re_nu: f64,
    /// sqrt(Re_tr nu) and (Re_tr nu)^(4/5).
    re_nu_sqrt: f64,
    re_nu_pow45: f64,
    /// 2 C_lam sqrt(nu) and (5/4) C_turb nu^(1/5): the laminar and turbulent laws'
    /// constants once X^(-1/2) and X^(-1/5) are integrated.
    laminar: f64,
    turbulent: f64,
    cells: Vec<FrictionCell>,
}

/// One cell's share of [`Friction`].
#[derive(Clone, Copy, Debug)]
struct FrictionCell {
    /// The cell's ends X_a = i h and X_b = (i + 1) h, m.
    xa: f64,
    xb: f64,
    /// sqrt(X_a) and X_b^(4/5), for a cell that the transition point splits.
    sqrt_a: f64,
    pow45_b: f64,
    /// The laminar and turbulent laws' constants times their integrals over the
    /// whole cell: 2 C_lam sqrt(nu) (sqrt(X_b) - sqrt(X_a)) and
    /// (5/4) C_turb nu^(1/5) (X_b^(4/5) - X_a^(4/5)).
    laminar: f64,
    turbulent: f64,
    /// -(1/2) rho P / h: from the cell integral to the mean lineic force, kg/m^3 m / m.
    lineic: f64,
}

impl Friction {
    pub fn new(resistance: &Resistance, geom: &Geometry) -> Self {
        let r = resistance;
        let re_nu = r.re_transition * r.nu;
        let laminar = r.cf_laminar * r.nu.sqrt() * 2.0;
        let turbulent = r.cf_turbulent * libm::pow(r.nu, 0.2) * 1.25;
        let cells = (0..geom.cells)
            .map(|i| {
                let (sa, sb) = (geom.sqrt_node[i], geom.sqrt_node[i + 1]);
                let (pa, pb) = (geom.pow45_node[i], geom.pow45_node[i + 1]);
                FrictionCell {
                    xa: i as f64 * geom.h,
                    xb: (i + 1) as f64 * geom.h,
                    sqrt_a: sa,
                    pow45_b: pb,
                    laminar: laminar * (sb - sa),
                    turbulent: turbulent * (pb - pa),
                    lineic: -0.5 * r.rho * geom.perimeter[i] / geom.h,
                }
            })
            .collect();
        Friction {
            re_nu,
            re_nu_sqrt: re_nu.sqrt(),
            re_nu_pow45: libm::pow(re_nu, 0.8),
            laminar,
            turbulent,
            cells,
        }
    }

    /// The axial friction's lineic force over v1 on cell `cell` at |v1| = `speed`,
    /// kg/m^2... -(1/2) rho P (the integral of C_f over the cell) |v1| / h: the
    /// factor of v1 in f_vl (docs/model.md §3-D 5). Zero past the last cell (a group's
    /// padding).
    #[inline]
    pub fn lineic_factor<T: Real>(&self, cell: usize, speed: T) -> T {
        match self.cells.get(cell) {
            Some(c) => self.cell_factor(c, speed) * c.lineic,
            None => T::zero(),
        }
    }

    /// The friction law's integral of C_f over the cell times |v1| (m^2/s), such that
    /// the mean lineic friction over the cell is -(1/2) rho P (this / h) v1 (docs/model.md
    /// §5).
    ///
    /// Written as powers of |v1| that vanish with it (|v1|^(1/2) laminar,
    /// |v1|^(4/5) turbulent, and the transition point Re_tr nu / |v1| folded in),
    /// so that the force and its derivative are finite at v1 = 0.
    #[inline]
    fn cell_factor<T: Real>(&self, c: &FrictionCell, speed: T) -> T {
        if speed.re() <= 0.0 {
            return T::zero();
        }
        let x_tr = self.re_nu / speed.re();
        if x_tr >= c.xb {
            speed.sqrt() * c.laminar
        } else if x_tr <= c.xa {
            speed.four_fifths_power() * c.turbulent
        } else {
            // sqrt(x_tr |v|) = sqrt(Re_tr nu) and (x_tr |v|)^(4/5) = (Re_tr nu)^(4/5).
            (-(speed.sqrt() * c.sqrt_a) + self.re_nu_sqrt) * self.laminar
                + (speed.four_fifths_power() * c.pow45_b - self.re_nu_pow45) * self.turbulent
        }
    }
}

/// The reactive loads of a section (docs/model.md §3-D 5), section components,
/// without the added-mass part -m_a2 (r''.t2) t2 - m_a3 (r''.t3) t3 of the force,
/// which `dynamics` keeps with the accelerations, and without the added
/// inertia -I_a (dw/dt . t1) t1 of the couple.
#[derive(Clone, Copy, Debug)]
pub struct ReactiveLoads<T: Real, P: Plane<T>> {
    /// N/m: in the plane for a body in it.
    pub force: Flat<T, P>,
    /// N m/m: along e3 for a body in its plane.
    pub couple: Normal<T, P>,
}

/// `v`: velocity relative to the water, `spin`: angular velocity and `current_rate`:
/// dU_c/dt (None for a steady current: no term), all in section components; `ma2`,
/// `ma3`, `ia`: the section's added masses and added roll inertia.
///
/// With p = m_a2 v2 t2 + m_a3 v3 t3 and dv_i/dt = (r'' - dU_c/dt).t_i + (v x w)_i:
/// f_r = -[m_a2 (dv2/dt) t2 + m_a3 (dv3/dt) t3 + w x p] and
/// c_r = -(r' - U_c) x p - I_a (dw/dt . t1) t1 - I_a w1 (w x t1).
#[inline]
pub fn reactive_loads<T: Scalar<O<T, P>, I<T, P>>, P: Plane<T>>(
    ma2: T::Coef,
    ma3: T::Coef,
    ia: T::Coef,
    v: Flat<T, P>,
    spin: Normal<T, P>,
    current_rate: Option<Flat<T, P>>,
) -> ReactiveLoads<T, P> {
    let g = v.cross(spin);
    // p = (0, p2, p3) and the rate part's first component is 0 too.
    let (p2, p3) = (v.y * ma2, v.z * ma3);
    let (rate2, rate3) = match current_rate {
        None => (g.y * ma2, g.z * ma3),
        Some(u) => ((g.y - u.y) * ma2, (g.z - u.z) * ma3),
    };
    let p = Vector::new(Zero, p2, p3);
    let w_cross_p = spin.cross(p);
    let roll = spin.x * ia;
    let force: Flat<T, P> = -Vector::new(w_cross_p.x, rate2 + w_cross_p.y, rate3 + w_cross_p.z);
    let roll_couple: Vector<Zero, O<T, P>, O<T, P>> =
        Vector::new(Zero, spin.z * roll, -(spin.y * roll));
    let moment: Normal<T, P> = -(v.cross(p));
    ReactiveLoads {
        force,
        couple: moment - roll_couple,
    }
}

/// Viscous lineic force on a cell in its section frame: the axial friction f_vl
/// along t1 and the cross-flow drag f_vt along t2 and t3 (docs/model.md §3-D 5), for
/// the velocity v relative to the water, N/m. `axial` is the friction's factor of v1
/// ([`Friction::lineic_factor`]); `drag_y` and `drag_z` are -(1/2) rho C_d2 times the
/// section's height and width, kg/m^2.
#[inline(always)]
pub fn viscous_force<T: Real>(axial: T, drag_y: T::Coef, drag_z: T::Coef, v: Vec3<T>) -> Vec3<T> {
    Vec3::new(
        axial * v.x,
        v.y.abs() * v.y * drag_y,
        v.z.abs() * v.z * drag_z,
    )
}

/// The Lighthill tail force F_rT = [v1 p - (1/2)(m_a2 v2^2 + m_a3 v3^2) t1] at X = L, in the
/// tail section's components, N.
#[inline]
pub fn tail_force<T: Real>(ma2_tail: f64, ma3_tail: f64, v: Vec3<T>) -> Vec3<T> {
    let (p2, p3) = (v.y * ma2_tail, v.z * ma3_tail);
    Vec3::new(-((v.y * p2 + v.z * p3) * 0.5), v.x * p2, v.x * p3)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{BodyParams, FluidParams, HydroParams};

    fn setup() -> (Geometry, Resistance) {
        let (b, f, h) = (
            BodyParams::default(),
            FluidParams::default(),
            HydroParams::default(),
        );
        (Geometry::new(&b, &f, &h, 100), Resistance::new(&f, &h))
    }

    #[test]
    fn friction_integral_is_exact_per_cell() {
        let (g, r) = setup();
        // Laminar everywhere at low speed: sum over cells = 0.664 sqrt(nu/v) 2 sqrt(L).
        let v = 0.1;
        let total: f64 = (0..g.cells)
            .map(|i| r.cell_friction_integral(&g, i, v))
            .sum();
        let exact = 0.664 * (1e-6f64 / v).sqrt() * 2.0;
        assert!((total - exact).abs() < 1e-14, "{total} vs {exact}");
        // With the transition inside the body, the two laws join at X_tr = Re_tr nu / v.
        let v = 1.0;
        let xt: f64 = 0.5;
        let total: f64 = (0..g.cells)
            .map(|i| r.cell_friction_integral(&g, i, v))
            .sum();
        let exact = 0.664 * 1e-3 * 2.0 * xt.sqrt()
            + 0.0592 * 1e-6f64.powf(0.2) * 1.25 * (1.0 - xt.powf(0.8));
        assert!((total - exact).abs() < 1e-14, "{total} vs {exact}");
        assert_eq!(r.cell_friction_integral(&g, 0, 0.0), 0.0);
    }

    #[test]
    fn cf_scale_multiplies_the_friction_of_the_body_and_of_the_towed_drag() {
        let (g, r) = setup();
        let h = HydroParams {
            cf_scale: 1.3,
            ..HydroParams::default()
        };
        let scaled = Resistance::new(&FluidParams::default(), &h);
        for v in [0.1, 1.0] {
            let sum = |r: &Resistance| -> f64 {
                (0..g.cells)
                    .map(|i| r.cell_friction_integral(&g, i, v))
                    .sum()
            };
            assert!((sum(&scaled) / sum(&r) - 1.3).abs() < 1e-14);
            let nose = 0.5 * 1000.0 * h.cp * g.nose_area * v * v;
            let ratio = (scaled.towed_drag(&g, v) - nose) / (r.towed_drag(&g, v) - nose);
            assert!((ratio - 1.3).abs() < 1e-12, "{ratio}");
        }
    }
}
