//! Kinematics by cumulative integration along the body (spec-3d section 4).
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
//! kinetic energy to round-off (spec-3d section 9.4).
//!
//! Everything here is in head-frame components (the basis R0 = [t1 t2 t3](0));
//! `dynamics` turns the head's accelerations back into the world.
use super::gait::Strain;
use super::geometry::Geometry;
use super::jet::Jet;
use super::math::{Mat3, Quat, Real, Vec3};

/// The body's shape in the head frame, from the strain at the cell midpoints.
#[derive(Clone, Debug)]
pub struct Shape<T: Real = f64> {
    /// K at the cell midpoints, 1/m.
    pub strain: Vec<Strain<T>>,
    /// R_s at the N + 1 nodes.
    pub node_frame: Vec<Mat3<T>>,
    /// xi = R0^T (r - r0) at the nodes and its first two time derivatives, m, m/s, m/s^2.
    pub xi: Vec<Vec3<T>>,
    pub xi_rate: Vec<Vec3<T>>,
    pub xi_acc: Vec<Vec3<T>>,
    /// R_s of each segment (at its midpoint).
    pub mid_frame: Vec<Mat3<T>>,
    /// Om and dOm/dt of each segment, section components, rad/s and rad/s^2.
    pub mid_spin: Vec<Vec3<T>>,
    pub mid_spin_rate: Vec<Vec3<T>>,
    /// J_r(theta) dtheta/dt of each half rotation, theta = K h / 2: the spin of
    /// the segment's second half relative to its first half, in the half
    /// rotation's own frame, rad/s (for the actuation power).
    pub half_turn_rate: Vec<Vec3<T>>,
}

/// No cells at all, not even the nose's node: a placeholder that allocates nothing,
/// for a shape taken out of its buffer while it is recomputed.
impl<T: Real> Default for Shape<T> {
    fn default() -> Self {
        Shape {
            strain: Vec::new(),
            node_frame: Vec::new(),
            xi: Vec::new(),
            xi_rate: Vec::new(),
            xi_acc: Vec::new(),
            mid_frame: Vec::new(),
            mid_spin: Vec::new(),
            mid_spin_rate: Vec::new(),
            half_turn_rate: Vec::new(),
        }
    }
}

impl<T: Real> Shape<T> {
    pub fn with_cells(cells: usize) -> Self {
        let zero = Vec3::zero();
        Shape {
            strain: vec![Strain::default(); cells],
            node_frame: vec![Mat3::identity(); cells + 1],
            xi: vec![zero; cells + 1],
            xi_rate: vec![zero; cells + 1],
            xi_acc: vec![zero; cells + 1],
            mid_frame: vec![Mat3::identity(); cells],
            mid_spin: vec![zero; cells],
            mid_spin_rate: vec![zero; cells],
            half_turn_rate: vec![zero; cells],
        }
    }

    /// The plain shape `plain` as constants of this scalar (zero derivative part).
    pub fn set_constant(&mut self, plain: &Shape<f64>) {
        fn lift<A, B: Copy>(to: &mut [A], from: &[B], f: impl Fn(B) -> A) {
            for (a, &b) in to.iter_mut().zip(from) {
                *a = f(b);
            }
        }
        let jet = |j: Jet<f64>| Jet::new(T::cst(j.v), T::cst(j.d), T::cst(j.dd));
        let vec = |v: Vec3<f64>| Vec3::cst(v.x, v.y, v.z);
        let mat = |m: Mat3<f64>| Mat3::from_columns(vec(m.c[0]), vec(m.c[1]), vec(m.c[2]));
        lift(&mut self.strain, &plain.strain, |k| Strain {
            k2: jet(k.k2),
            k3: jet(k.k3),
        });
        lift(&mut self.node_frame, &plain.node_frame, mat);
        lift(&mut self.xi, &plain.xi, vec);
        lift(&mut self.xi_rate, &plain.xi_rate, vec);
        lift(&mut self.xi_acc, &plain.xi_acc, vec);
        lift(&mut self.mid_frame, &plain.mid_frame, mat);
        lift(&mut self.mid_spin, &plain.mid_spin, vec);
        lift(&mut self.mid_spin_rate, &plain.mid_spin_rate, vec);
        lift(&mut self.half_turn_rate, &plain.half_turn_rate, vec);
    }

    /// Frames, spins and xi along the body (spec-3d section 4), from the strain
    /// already stored at the midpoints.
    pub fn integrate(&mut self, geom: &Geometry) {
        let (h, n) = (geom.h, geom.cells);
        let mut frame = Mat3::identity();
        let (mut spin, mut spin_rate) = (Vec3::zero(), Vec3::zero());
        let (mut xi, mut xi_rate, mut xi_acc) = (Vec3::zero(), Vec3::zero(), Vec3::zero());
        self.node_frame[0] = frame;
        self.xi[0] = xi;
        self.xi_rate[0] = xi_rate;
        self.xi_acc[0] = xi_acc;
        let cells = self.strain[..n]
            .iter()
            .zip(&mut self.mid_frame[..n])
            .zip(&mut self.mid_spin[..n])
            .zip(&mut self.mid_spin_rate[..n])
            .zip(&mut self.half_turn_rate[..n]);
        let nodes = self.node_frame[1..=n]
            .iter_mut()
            .zip(&mut self.xi[1..=n])
            .zip(&mut self.xi_rate[1..=n])
            .zip(&mut self.xi_acc[1..=n]);
        for (((((k, mid_frame), mid_spin_out), mid_rate_out), turn), (((node, x), xr), xa)) in
            cells.zip(nodes)
        {
            let half = HalfTurn::new(*k, 0.5 * h);
            let (mid, mid_spin, mid_spin_rate) = half.apply(&frame, spin, spin_rate);
            let (rate, acc) = tangent_rates(mid_spin, mid_spin_rate);
            xi = xi + mid.c[0] * h;
            xi_rate = xi_rate + mid.mul_transverse(rate.y, rate.z) * h;
            xi_acc = xi_acc + mid.mul_vec(acc) * h;
            (frame, spin, spin_rate) = half.apply(&mid, mid_spin, mid_spin_rate);
            *mid_frame = mid;
            *mid_spin_out = mid_spin;
            *mid_rate_out = mid_spin_rate;
            *turn = half.spin;
            *node = frame;
            *x = xi;
            *xr = xi_rate;
            *xa = xi_acc;
        }
    }

    /// xi(L) alone, from the strain already stored: the same discrete shape as
    /// [`Self::integrate`] without its rates (the cycle tracker's tail samples).
    pub fn tail_tip(&self, geom: &Geometry) -> Vec3<T> {
        let h = geom.h;
        let mut frame = Mat3::identity();
        let mut xi = Vec3::zero();
        for k in &self.strain[..geom.cells] {
            let e = HalfTurn::rotation(k.k2.v * (0.5 * h), k.k3.v * (0.5 * h));
            let mid = frame.mul_mat(&e);
            xi = xi + mid.c[0] * h;
            frame = mid.mul_mat(&e);
        }
        xi
    }
}

/// In the section frame, d(e1)/dt = Om x e1 and d2(e1)/dt2 = Om x (Om x e1) + dOm/dt x e1;
/// the first has no e1 component.
#[inline]
fn tangent_rates<T: Real>(om: Vec3<T>, dom: Vec3<T>) -> (Vec3<T>, Vec3<T>) {
    let rate = Vec3::new(T::zero(), om.z, -om.y);
    let acc = Vec3::new(
        -(om.y * om.y + om.z * om.z),
        om.x * om.y + dom.z,
        om.x * om.z - dom.y,
    );
    (rate, acc)
}

/// Below this |theta|^2 the Rodrigues coefficients come from their series
/// (no cancellation, no transcendental function, smooth at theta = 0).
const SERIES_LIMIT: f64 = 0.25;

/// Series coefficients (-1)^k / (2k + m)!, k = 0..=9, of f0 = sin a / a (m = 1),
/// f1 = (1 - cos a) / a^2 (m = 2) and f2 = (a - sin a) / a^3 (m = 3) in s = a^2;
/// the tenth term is below 1e-19 relative at s = 0.25.
const fn series_coefficients(m: u32) -> [f64; 10] {
    let mut c = [0.0f64; 10];
    let mut fact = 1.0f64;
    let mut n = 1;
    while n <= m {
        fact *= n as f64;
        n += 1;
    }
    let mut k = 0;
    while k < 10 {
        if k > 0 {
            fact *= ((2 * k + m as usize - 1) * (2 * k + m as usize)) as f64;
        }
        c[k] = if k % 2 == 0 { 1.0 / fact } else { -1.0 / fact };
        k += 1;
    }
    c
}

const SERIES: [[f64; 10]; 3] = [
    series_coefficients(1),
    series_coefficients(2),
    series_coefficients(3),
];

/// Below this |theta|^2 five terms of each series suffice (the sixth is below
/// 1e-17 relative); the usual case, |K| h / 2 < 0.1.
const SHORT_SERIES_LIMIT: f64 = 0.01;

/// The first `TERMS` terms of a series of [`SERIES`] and its derivative in s, by Horner.
#[inline(always)]
fn series<T: Real, const TERMS: usize>(s: T, coeff: &[f64; 10]) -> (T, T) {
    let mut value = T::cst(coeff[TERMS - 1]);
    let mut slope = T::zero();
    for k in (0..TERMS - 1).rev() {
        slope = slope * s + value;
        value = value * s + coeff[k];
    }
    (value, slope)
}

/// (f0, f1, f2, f1', f2') from `TERMS` terms of their series.
#[inline(always)]
fn series_coefficients_at<T: Real, const TERMS: usize>(s: T) -> [T; 5] {
    let (f0, _) = series::<T, TERMS>(s, &SERIES[0]);
    let (f1, f1p) = series::<T, TERMS>(s, &SERIES[1]);
    let (f2, f2p) = series::<T, TERMS>(s, &SERIES[2]);
    [f0, f1, f2, f1p, f2p]
}

/// (f0, f1) alone, the rotation's coefficients: the same values as
/// [`rodrigues_coefficients`] gives (the same operations), without f2 and the slopes.
#[inline]
fn rotation_coefficients<T: Real>(s: T) -> (T, T) {
    if s.re() < SHORT_SERIES_LIMIT {
        return (
            series::<T, 5>(s, &SERIES[0]).0,
            series::<T, 5>(s, &SERIES[1]).0,
        );
    }
    if s.re() < SERIES_LIMIT {
        return (
            series::<T, 10>(s, &SERIES[0]).0,
            series::<T, 10>(s, &SERIES[1]).0,
        );
    }
    let a = s.sqrt();
    let (sin, cos) = a.sin_cos();
    (sin / a, (-cos + 1.0) / s)
}

/// (f0, f1, f2, f1', f2') of [`SERIES`], from the series or the closed forms.
#[inline(always)]
fn rodrigues_coefficients<T: Real>(s: T) -> [T; 5] {
    if s.re() < SHORT_SERIES_LIMIT {
        return series_coefficients_at::<T, 5>(s);
    }
    if s.re() < SERIES_LIMIT {
        return series_coefficients_at::<T, 10>(s);
    }
    let a = s.sqrt();
    let (sin, cos) = a.sin_cos();
    let f0 = sin / a;
    let f1 = (-cos + 1.0) / s;
    let f2 = (-f0 + 1.0) / s;
    let f1p = (f0 * 0.5 - f1) / s;
    let f0p = (cos - f0) / (s * 2.0);
    let f2p = (-f0p - f2) / s;
    [f0, f1, f2, f1p, f2p]
}

/// The half rotation E = exp(hat(theta)), theta = K h / 2, of one segment, with
/// the spin J_r(theta) dtheta/dt it adds and that spin's rate.
struct HalfTurn<T: Real> {
    rotation: Mat3<T>,
    spin: Vec3<T>,
    spin_rate: Vec3<T>,
}

impl<T: Real> HalfTurn<T> {
    #[inline]
    /// With theta = (0, b, c) (no torsion), the general forms
    /// E = I + f0 hat(theta) + f1 hat(theta)^2,
    /// spin = theta' - f1 theta x theta' + f2 theta x (theta x theta') and its rate
    /// reduce to a few products: theta x theta' = (b c' - c b', 0, 0).
    fn new(k: Strain<T>, half_length: f64) -> Self {
        let (b, c) = (k.k2.v * half_length, k.k3.v * half_length);
        let (bd, cd) = (k.k2.d * half_length, k.k3.d * half_length);
        let (bdd, cdd) = (k.k2.dd * half_length, k.k3.dd * half_length);
        let s = b * b + c * c;
        let s_rate = (b * bd + c * cd) * 2.0;
        let [f0, f1, f2, f1p, f2p] = rodrigues_coefficients(s);
        let rotation = Self::rotation_from(b, c, s, f0, f1);
        // w = (theta x theta')_1, w2 = (theta x theta'')_1.
        let w = b * cd - c * bd;
        let w2 = b * cdd - c * bdd;
        let spin = Vec3::new(-(f1 * w), bd + f2 * c * w, cd - f2 * b * w);
        let (f1r, f2r) = (f1p * s_rate, f2p * s_rate);
        let spin_rate = Vec3::new(
            -(f1 * w2) - f1r * w,
            bdd + f2 * c * w2 + f2r * c * w + f2 * cd * w,
            cdd - f2 * b * w2 - f2r * b * w - f2 * bd * w,
        );
        HalfTurn {
            rotation,
            spin,
            spin_rate,
        }
    }

    /// exp(hat(theta)) for theta = (0, b, c).
    fn rotation(b: T, c: T) -> Mat3<T> {
        let s = b * b + c * c;
        let (f0, f1) = rotation_coefficients(s);
        Self::rotation_from(b, c, s, f0, f1)
    }

    /// I + f0 hat(theta) + f1 hat(theta)^2, with hat(theta)^2 = theta theta^T - s I.
    #[inline]
    fn rotation_from(b: T, c: T, s: T, f0: T, f1: T) -> Mat3<T> {
        let (f0b, f0c, f1bc) = (f0 * b, f0 * c, f1 * b * c);
        let one = T::cst(1.0);
        Mat3::from_columns(
            Vec3::new(one - f1 * s, f0c, -f0b),
            Vec3::new(-f0c, one - f1 * c * c, f1bc),
            Vec3::new(f0b, f1bc, one - f1 * b * b),
        )
    }

    /// The frame R E, and the spin and spin rate carried through E.
    #[inline]
    fn apply(
        &self,
        frame: &Mat3<T>,
        spin: Vec3<T>,
        spin_rate: Vec3<T>,
    ) -> (Mat3<T>, Vec3<T>, Vec3<T>) {
        let e = &self.rotation;
        let carried = e.tr_mul_vec(spin);
        (
            frame.mul_mat(e),
            carried + self.spin,
            e.tr_mul_vec(spin_rate) + carried.cross(self.spin) + self.spin_rate,
        )
    }
}

/// The head's pose and rates (spec-3d section 1), in the world frame, with the
/// head-frame components that the loads use.
#[derive(Clone, Copy, Debug)]
pub struct HeadState<T: Real = f64> {
    /// r0, m.
    pub r0: Vec3<T>,
    /// The unit quaternion of R0.
    pub orientation: Quat<T>,
    /// R0 = [t1 t2 t3](0).
    pub frame: Mat3<T>,
    /// V0 = dr0/dt and w0, world frame, m/s and rad/s.
    pub v0: Vec3<T>,
    pub w0: Vec3<T>,
    /// R0^T V0 and R0^T w0.
    pub v0_head: Vec3<T>,
    pub w0_head: Vec3<T>,
}

impl<T: Real> HeadState<T> {
    pub fn new(r0: Vec3<T>, orientation: Quat<T>, v0: Vec3<T>, w0: Vec3<T>) -> Self {
        let orientation = orientation.normalised();
        let frame = orientation.to_matrix();
        HeadState {
            r0,
            orientation,
            frame,
            v0,
            w0,
            v0_head: frame.tr_mul_vec(v0),
            w0_head: frame.tr_mul_vec(w0),
        }
    }

    /// Head-frame components of a world vector.
    #[inline]
    pub fn to_head(&self, v: Vec3<T>) -> Vec3<T> {
        self.frame.tr_mul_vec(v)
    }

    /// World components of a head-frame vector.
    #[inline]
    pub fn to_world(&self, v: Vec3<T>) -> Vec3<T> {
        self.frame.mul_vec(v)
    }
}

/// Kinematics of one backbone point, head-frame components.
#[derive(Clone, Copy, Debug)]
pub struct PointKinematics<T: Real = f64> {
    /// r - r0, m.
    pub d: Vec3<T>,
    /// r', m/s.
    pub vel: Vec3<T>,
    /// c: the part of r'' that does not depend on q'', m/s^2.
    pub acc_free: Vec3<T>,
}

impl<T: Real> Default for PointKinematics<T> {
    fn default() -> Self {
        let z = Vec3::zero();
        PointKinematics {
            d: z,
            vel: z,
            acc_free: z,
        }
    }
}

/// Kinematics of a segment: its midpoint, frame and spin.
#[derive(Clone, Copy, Debug)]
pub struct CellKinematics<T: Real = f64> {
    pub point: PointKinematics<T>,
    /// R_s = [t1 t2 t3] of the segment in the head frame.
    pub frame: Mat3<T>,
    /// Section components of r' - U_c, m/s: (v1, v2, v3).
    pub v: Vec3<T>,
    /// Section components of the segment's angular velocity w, rad/s.
    pub spin: Vec3<T>,
    /// w, head-frame components, rad/s.
    pub w: Vec3<T>,
    /// The part of dw/dt that does not depend on q'', head-frame components, rad/s^2.
    pub spin_acc_free: Vec3<T>,
}

impl<T: Real> Default for CellKinematics<T> {
    fn default() -> Self {
        let z = Vec3::zero();
        CellKinematics {
            point: PointKinematics::default(),
            frame: Mat3::identity(),
            v: z,
            spin: z,
            w: z,
            spin_acc_free: z,
        }
    }
}

/// r - r0, r' and c of a node (spec-3d section 4), head-frame components.
#[inline]
fn node_kinematics<T: Real>(
    head: &HeadState<T>,
    xi: Vec3<T>,
    xi_rate: Vec3<T>,
    xi_acc: Vec3<T>,
) -> PointKinematics<T> {
    let w = head.w0_head;
    PointKinematics {
        d: xi,
        vel: head.v0_head + w.cross(xi) + xi_rate,
        acc_free: w.cross(w.cross(xi)) + w.cross(xi_rate) * 2.0 + xi_acc,
    }
}

/// Head-frame kinematics of every node and segment; `current` is U_c in head
/// components.
pub fn body_kinematics<T: Real>(
    head: &HeadState<T>,
    shape: &Shape<T>,
    current: Vec3<T>,
    cells: &mut [CellKinematics<T>],
    nodes: &mut [PointKinematics<T>],
) {
    let xi = shape.xi.iter().zip(&shape.xi_rate).zip(&shape.xi_acc);
    for (node, ((&x, &rate), &acc)) in nodes.iter_mut().zip(xi) {
        *node = node_kinematics(head, x, rate, acc);
    }
    let w0 = head.w0_head;
    let segments = shape
        .mid_frame
        .iter()
        .zip(&shape.mid_spin)
        .zip(&shape.mid_spin_rate)
        .zip(nodes.windows(2));
    for (cell, (((&frame, &spin), &spin_rate), ends)) in cells.iter_mut().zip(segments) {
        let (a, b) = (&ends[0], &ends[1]);
        let point = PointKinematics {
            d: (a.d + b.d) * 0.5,
            vel: (a.vel + b.vel) * 0.5,
            acc_free: (a.acc_free + b.acc_free) * 0.5,
        };
        let relative_spin = frame.mul_vec(spin);
        let w = w0 + relative_spin;
        *cell = CellKinematics {
            point,
            frame,
            v: frame.tr_mul_vec(point.vel - current),
            spin: frame.tr_mul_vec(w),
            w,
            spin_acc_free: w0.cross(relative_spin) + frame.mul_vec(spin_rate),
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{BodyParams, FluidParams, HydroParams};

    #[test]
    fn rodrigues_series_and_closed_forms_agree_at_the_switch() {
        let below: [f64; 5] = rodrigues_coefficients(SERIES_LIMIT * (1.0 - 1e-12));
        let above: [f64; 5] = rodrigues_coefficients(SERIES_LIMIT);
        for (a, b) in below.iter().zip(&above) {
            assert!((a - b).abs() < 1e-12 * b.abs(), "{below:?} vs {above:?}");
        }
        let [f0, f1, f2, ..] = rodrigues_coefficients(0.0);
        assert_eq!([f0, f1, f2], [1.0, 0.5, 1.0 / 6.0]);
    }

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
