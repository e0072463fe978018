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
    /// Every cell's half rotation, computed before the frames are chained.
    turns: HalfTurns<T>,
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
            turns: HalfTurns::default(),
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
            turns: HalfTurns::with_cells(cells),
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
        self.turns.planar = plain.turns.planar;
    }

    /// K2 is exactly zero in every cell, value and rates: the body lies in its head
    /// frame's (t1, t2) plane, its frames are turns about e3 and its spins lie along e3.
    pub fn is_planar(&self) -> bool {
        self.turns.planar
    }

    /// Frames, spins and xi along the body (spec-3d section 4), from the strain
    /// already stored at the midpoints.
    ///
    /// Every cell's half rotation first (the cells are independent: the compiler
    /// vectorises that pass across them), then three chains from the nose, each
    /// short enough to keep its state in registers: the frames, the spins, and xi
    /// with its rates from both.
    pub fn integrate(&mut self, geom: &Geometry) {
        let (h, n) = (geom.h, geom.cells);
        self.turns.compute(&self.strain[..n], 0.5 * h);
        let turns = self.turns.cells(n);
        chain_frames(&turns, &mut self.mid_frame, &mut self.node_frame);
        chain_spins(
            &turns,
            &mut self.mid_spin,
            &mut self.mid_spin_rate,
            &mut self.half_turn_rate,
        );
        self.chain_positions(h);
    }

    /// xi and its rates at the nodes: each segment adds h t1 and its rates at its
    /// midpoint.
    fn chain_positions(&mut self, h: f64) {
        if self.turns.planar {
            return self.chain_positions_in_plane(h);
        }
        let n = self.mid_frame.len().min(self.xi.len() - 1);
        let (mut xi, mut xi_rate, mut xi_acc) = (Vec3::zero(), Vec3::zero(), Vec3::zero());
        self.xi[0] = xi;
        self.xi_rate[0] = xi_rate;
        self.xi_acc[0] = xi_acc;
        let cells = self.mid_frame[..n]
            .iter()
            .zip(&self.mid_spin[..n])
            .zip(&self.mid_spin_rate[..n]);
        let nodes = self.xi[1..=n]
            .iter_mut()
            .zip(&mut self.xi_rate[1..=n])
            .zip(&mut self.xi_acc[1..=n]);
        for (((mid, &spin), &spin_rate), ((x, xr), xa)) in cells.zip(nodes) {
            let (rate, acc) = tangent_rates(spin, spin_rate);
            xi = xi + mid.c[0] * h;
            xi_rate = xi_rate + mid.mul_transverse(rate.y, rate.z) * h;
            xi_acc = xi_acc + mid.mul_vec(acc) * h;
            *x = xi;
            *xr = xi_rate;
            *xa = xi_acc;
        }
    }

    /// [`Self::chain_positions`] of a planar body (frames [t1 t2 e3], spins along
    /// e3): with Om = (0, 0, w) and dOm/dt = (0, 0, w'), t1' = w t2 and
    /// t1'' = -w^2 t1 + w' t2, in the plane; the same values as the general forms
    /// (up to the sign of an exact zero) without their products by the zeros.
    fn chain_positions_in_plane(&mut self, h: f64) {
        let n = self.mid_frame.len().min(self.xi.len() - 1);
        let zero = T::zero();
        let (mut xi, mut xi_rate, mut xi_acc) = ([zero; 2], [zero; 2], [zero; 2]);
        self.xi[0] = Vec3::zero();
        self.xi_rate[0] = Vec3::zero();
        self.xi_acc[0] = Vec3::zero();
        let cells = self.mid_frame[..n]
            .iter()
            .zip(&self.mid_spin[..n])
            .zip(&self.mid_spin_rate[..n]);
        let nodes = self.xi[1..=n]
            .iter_mut()
            .zip(&mut self.xi_rate[1..=n])
            .zip(&mut self.xi_acc[1..=n]);
        let in_plane = |v: [T; 2]| Vec3::new(v[0], v[1], zero);
        for (((mid, spin), spin_rate), ((x, xr), xa)) in cells.zip(nodes) {
            let (t1, t2) = (mid.c[0].to_array(), mid.c[1].to_array());
            let (w, w_rate) = (spin.z, spin_rate.z);
            let curving = -(w * w);
            for j in 0..2 {
                xi[j] = xi[j] + t1[j] * h;
                xi_rate[j] = xi_rate[j] + t2[j] * w * h;
                xi_acc[j] = xi_acc[j] + (t1[j] * curving + t2[j] * w_rate) * h;
            }
            *x = in_plane(xi);
            *xr = in_plane(xi_rate);
            *xa = in_plane(xi_acc);
        }
    }
}

/// R_s at the midpoints and the nodes: R_mid = R_i E, R_i+1 = R_mid E.
fn chain_frames<T: Real>(
    turns: &HalfTurnsRef<'_, T>,
    mid_frame: &mut [Mat3<T>],
    node_frame: &mut [Mat3<T>],
) {
    if turns.planar {
        return chain_frames_in_plane(turns, mid_frame, node_frame);
    }
    let n = turns.len();
    let turns = turns.cut(n);
    let mut frame = Mat3::identity();
    node_frame[0] = frame;
    let (mid_frame, node_frame) = (&mut mid_frame[..n], &mut node_frame[1..=n]);
    for i in 0..n {
        let (mid_out, node_out) = (&mut mid_frame[i], &mut node_frame[i]);
        let e = turns.rotation(i);
        let mid = frame.mul_mat(&e);
        frame = mid.mul_mat(&e);
        *mid_out = mid;
        *node_out = frame;
    }
}

/// The midpoints' spins and spin rates, each carried through the half turns
/// ([`HalfTurn::carry`]) from the nose, where the section does not turn.
fn chain_spins<T: Real>(
    turns: &HalfTurnsRef<'_, T>,
    mid_spin: &mut [Vec3<T>],
    mid_spin_rate: &mut [Vec3<T>],
    half_turn_rate: &mut [Vec3<T>],
) {
    if turns.planar {
        return chain_spins_in_plane(turns, mid_spin, mid_spin_rate, half_turn_rate);
    }
    let n = turns.len();
    let turns = turns.cut(n);
    let (mut spin, mut spin_rate) = (Vec3::zero(), Vec3::zero());
    let (mid_spin, mid_spin_rate) = (&mut mid_spin[..n], &mut mid_spin_rate[..n]);
    let half_turn_rate = &mut half_turn_rate[..n];
    for i in 0..n {
        let (spin_out, rate_out) = (&mut mid_spin[i], &mut mid_spin_rate[i]);
        let turn_out = &mut half_turn_rate[i];
        let half = turns.get(i);
        let (mid_spin, mid_spin_rate) = half.carry(spin, spin_rate);
        (spin, spin_rate) = half.carry(mid_spin, mid_spin_rate);
        *spin_out = mid_spin;
        *rate_out = mid_spin_rate;
        *turn_out = half.spin;
    }
}

/// [`chain_frames`] when every E turns about t3: so does every frame, whose third
/// column stays e3 and whose first two have no third component; the products by
/// those zeros and ones are left out (the same values, up to the sign of an exact zero).
fn chain_frames_in_plane<T: Real>(
    turns: &HalfTurnsRef<'_, T>,
    mid_frame: &mut [Mat3<T>],
    node_frame: &mut [Mat3<T>],
) {
    let n = turns.len();
    // The frame's first two columns, (x, y) components.
    let (mut t1, mut t2) = ([T::cst(1.0), T::zero()], [T::zero(), T::cst(1.0)]);
    node_frame[0] = Mat3::identity();
    let [d0, d1, _, _, f0c, _] = turns.rotation;
    let cells = mid_frame[..n]
        .iter_mut()
        .zip(&mut node_frame[1..=n])
        .zip(d0.iter().zip(d1).zip(f0c));
    for ((mid_out, node_out), ((&d0, &d1), &f0c)) in cells {
        let (m1, m2) = turn_in_plane((t1, t2), d0, d1, f0c);
        (t1, t2) = turn_in_plane((m1, m2), d0, d1, f0c);
        *mid_out = in_plane_frame(m1, m2);
        *node_out = in_plane_frame(t1, t2);
    }
}

/// [t1 t2] E in the plane, from the (x, y) components of t1 and t2, for E's
/// columns (d0, f0c) and (-f0c, d1) there: the products of `Mat3::mul_mat` but
/// for those by the zeros.
#[inline(always)]
fn turn_in_plane<T: Real>((t1, t2): ([T; 2], [T; 2]), d0: T, d1: T, f0c: T) -> ([T; 2], [T; 2]) {
    let column = |p: T, q: T| [t1[0] * p + t2[0] * q, t1[1] * p + t2[1] * q];
    (column(d0, f0c), column(-f0c, d1))
}

/// The frame [t1 t2 e3] from the (x, y) components of t1 and t2.
#[inline(always)]
fn in_plane_frame<T: Real>(t1: [T; 2], t2: [T; 2]) -> Mat3<T> {
    let zero = T::zero();
    Mat3::from_columns(
        Vec3::new(t1[0], t1[1], zero),
        Vec3::new(t2[0], t2[1], zero),
        Vec3::new(zero, zero, T::cst(1.0)),
    )
}

/// [`chain_spins`] when every spin lies along t3 (= e3 along the whole body): each
/// half turn adds c' to the spin and c'' to its rate.
fn chain_spins_in_plane<T: Real>(
    turns: &HalfTurnsRef<'_, T>,
    mid_spin: &mut [Vec3<T>],
    mid_spin_rate: &mut [Vec3<T>],
    half_turn_rate: &mut [Vec3<T>],
) {
    let n = turns.len();
    let (mut spin, mut spin_rate) = (T::zero(), T::zero());
    let along_t3 = |v: T| Vec3::new(T::zero(), T::zero(), v);
    let cells = mid_spin[..n]
        .iter_mut()
        .zip(&mut mid_spin_rate[..n])
        .zip(&mut half_turn_rate[..n])
        .zip(turns.spin[2].iter().zip(turns.spin_rate[2]));
    for (((spin_out, rate_out), turn_out), (&cd, &cdd)) in cells {
        let (mid, mid_rate) = (spin + cd, spin_rate + cdd);
        (spin, spin_rate) = (mid + cd, mid_rate + cdd);
        *spin_out = along_t3(mid);
        *rate_out = along_t3(mid_rate);
        *turn_out = along_t3(cd);
    }
}

/// xi(L) alone, the tail tip in the head frame, m: the same discrete shape as
/// [`Shape::integrate`] without its rates or any stored cell, fed the strain's
/// values cell by cell from the nose (the cycle tracker's tail samples).
pub struct TailTip<T: Real> {
    /// The cell h and its half, m.
    h: f64,
    half_h: f64,
    /// Every cell so far had K2 = 0: the frame turns about e3 alone.
    in_plane: bool,
    /// R_s at the node reached so far.
    frame: Mat3<T>,
    /// xi at that node, m.
    pub xi: Vec3<T>,
}

impl<T: Real> TailTip<T> {
    /// At the nose, before the first cell.
    pub fn new(geom: &Geometry) -> Self {
        TailTip {
            h: geom.h,
            half_h: 0.5 * geom.h,
            in_plane: true,
            frame: Mat3::identity(),
            xi: Vec3::zero(),
        }
    }

    /// Across the next cell, of strain (K2, K3), 1/m.
    #[inline]
    pub fn cross_cell(&mut self, k2: T, k3: T) {
        self.in_plane &= k2.is_zero();
        if self.in_plane {
            self.cross_cell_in_plane(k3);
        } else {
            self.cross_cell_in_space(k2, k3);
        }
    }

    #[inline(always)]
    fn cross_cell_in_space(&mut self, k2: T, k3: T) {
        let e = HalfTurn::rotation(k2 * self.half_h, k3 * self.half_h);
        let mid = self.frame.mul_mat(&e);
        self.xi = self.xi + mid.c[0] * self.h;
        self.frame = mid.mul_mat(&e);
    }

    /// [`Self::cross_cell`] with K2 = 0 on a frame that turns about e3: as in
    /// [`chain_frames_in_plane`], the same values (up to the sign of an exact zero)
    /// without the products by the zeros.
    #[inline(always)]
    fn cross_cell_in_plane(&mut self, k3: T) {
        let c = k3 * self.half_h;
        let s = c * c;
        let (f0, f1) = rotation_coefficients(s);
        let one = T::cst(1.0);
        let (d0, d1, f0c) = (one - f1 * s, one - f1 * c * c, f0 * c);
        let f = &self.frame;
        let node = ([f.c[0].x, f.c[0].y], [f.c[1].x, f.c[1].y]);
        let mid = turn_in_plane(node, d0, d1, f0c);
        let (t1, t2) = turn_in_plane(mid, d0, d1, f0c);
        self.xi = Vec3::new(
            self.xi.x + mid.0[0] * self.h,
            self.xi.y + mid.0[1] * self.h,
            self.xi.z,
        );
        self.frame = in_plane_frame(t1, t2);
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
    /// With theta = (0, b, c) (no torsion), the general forms
    /// E = I + f0 hat(theta) + f1 hat(theta)^2,
    /// spin = theta' - f1 theta x theta' + f2 theta x (theta x theta') and its rate
    /// reduce to a few products: theta x theta' = (b c' - c b', 0, 0).
    #[inline(always)]
    fn new(k: Strain<T>, half_length: f64) -> Self {
        Self::with_coefficients(k, half_length, rodrigues_coefficients)
    }

    /// [`Self::new`] for theta = (0, 0, c), with (f0, f1) from `coefficients`: the
    /// general forms without their products by the zero b and its rates (the same
    /// values, up to the sign of an exact zero): E turns about t3 alone,
    /// theta x theta' = 0, and the spin is c' t3.
    #[inline(always)]
    fn in_plane(k3: Jet<T>, half_length: f64, coefficients: impl FnOnce(T) -> (T, T)) -> Self {
        let (c, cd, cdd) = (k3.v * half_length, k3.d * half_length, k3.dd * half_length);
        let s = c * c;
        let (f0, f1) = coefficients(s);
        let (zero, one, f0c) = (T::zero(), T::cst(1.0), f0 * c);
        HalfTurn {
            rotation: Mat3::from_columns(
                Vec3::new(one - f1 * s, f0c, zero),
                Vec3::new(-f0c, one - f1 * c * c, zero),
                Vec3::new(zero, zero, one),
            ),
            spin: Vec3::new(zero, zero, cd),
            spin_rate: Vec3::new(zero, zero, cdd),
        }
    }

    /// [`Self::new`] with the Rodrigues coefficients of theta^2 from `coefficients`.
    #[inline(always)]
    fn with_coefficients(
        k: Strain<T>,
        half_length: f64,
        coefficients: impl FnOnce(T) -> [T; 5],
    ) -> Self {
        let (b, c) = (k.k2.v * half_length, k.k3.v * half_length);
        let (bd, cd) = (k.k2.d * half_length, k.k3.d * half_length);
        let (bdd, cdd) = (k.k2.dd * half_length, k.k3.dd * half_length);
        let s = b * b + c * c;
        let s_rate = (b * bd + c * cd) * 2.0;
        let [f0, f1, f2, f1p, f2p] = coefficients(s);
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
    #[inline(always)]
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

    /// The spin and spin rate carried through E: Om' = E^T Om + spin, and its rate.
    #[inline(always)]
    fn carry(&self, spin: Vec3<T>, spin_rate: Vec3<T>) -> (Vec3<T>, Vec3<T>) {
        let e = &self.rotation;
        let carried = e.tr_mul_vec(spin);
        (
            carried + self.spin,
            e.tr_mul_vec(spin_rate) + carried.cross(self.spin) + self.spin_rate,
        )
    }
}

/// Every cell's [`HalfTurn`], one array per component: the cells do not depend on
/// each other, so one pass over arrays computes them all, two cells at a time
/// where the compiler vectorises. E is kept as its six distinct entries
/// (E = I + f0 hat(theta) + f1 hat(theta)^2 is symmetric but for the f0 part).
#[derive(Clone, Debug)]
struct HalfTurns<T: Real> {
    /// 1 - f1 theta^2, 1 - f1 c^2, 1 - f1 b^2 (the diagonal), f0 b, f0 c, f1 b c.
    rotation: [Vec<T>; 6],
    spin: [Vec<T>; 3],
    spin_rate: [Vec<T>; 3],
    /// K2 is exactly zero in every cell, value and rates: every theta is along
    /// t3, so E is a turn about t3, and the spins lie along t3.
    planar: bool,
}

impl<T: Real> Default for HalfTurns<T> {
    fn default() -> Self {
        HalfTurns {
            rotation: Default::default(),
            spin: Default::default(),
            spin_rate: Default::default(),
            planar: false,
        }
    }
}

impl<T: Real> HalfTurns<T> {
    fn with_cells(cells: usize) -> Self {
        let column = || vec![T::zero(); cells];
        HalfTurns {
            rotation: std::array::from_fn(|_| column()),
            spin: std::array::from_fn(|_| column()),
            spin_rate: std::array::from_fn(|_| column()),
            planar: false,
        }
    }

    /// The half turns of the cells of strain `strain`, theta = K `half_length`.
    fn compute(&mut self, strain: &[Strain<T>], half_length: f64) {
        let n = strain.len();
        let mut out = HalfTurnsMut {
            rotation: self.rotation.each_mut().map(|v| &mut v[..n]),
            spin: self.spin.each_mut().map(|v| &mut v[..n]),
            spin_rate: self.spin_rate.each_mut().map(|v| &mut v[..n]),
        };
        self.planar = strain
            .iter()
            .all(|k| k.k2.v.is_zero() && k.k2.d.is_zero() && k.k2.dd.is_zero());
        // Every cell by the short series first (one branch-free pass), then the
        // rare cells bent too much for it again with the general coefficients.
        let mut all_short = true;
        if self.planar {
            for (i, k) in strain.iter().enumerate() {
                let turn = HalfTurn::in_plane(k.k3, half_length, |s| {
                    all_short &= s.re() < SHORT_SERIES_LIMIT;
                    (
                        series::<T, 5>(s, &SERIES[0]).0,
                        series::<T, 5>(s, &SERIES[1]).0,
                    )
                });
                out.set(i, &turn);
            }
        } else {
            for (i, k) in strain.iter().enumerate() {
                let turn = HalfTurn::with_coefficients(*k, half_length, |s| {
                    all_short &= s.re() < SHORT_SERIES_LIMIT;
                    series_coefficients_at::<T, 5>(s)
                });
                out.set(i, &turn);
            }
        }
        if all_short {
            return;
        }
        for (i, k) in strain.iter().enumerate() {
            let (b, c) = (k.k2.v * half_length, k.k3.v * half_length);
            if (b * b + c * c).re() >= SHORT_SERIES_LIMIT {
                out.set(i, &HalfTurn::new(*k, half_length));
            }
        }
    }

    /// The first `n` cells' columns, for reading them in a loop without bounds checks.
    fn cells(&self, n: usize) -> HalfTurnsRef<'_, T> {
        HalfTurnsRef {
            planar: self.planar,
            rotation: self.rotation.each_ref().map(|v| &v[..n]),
            spin: self.spin.each_ref().map(|v| &v[..n]),
            spin_rate: self.spin_rate.each_ref().map(|v| &v[..n]),
        }
    }
}

/// [`HalfTurns`]' columns cut to the cells, to write.
struct HalfTurnsMut<'a, T> {
    rotation: [&'a mut [T]; 6],
    spin: [&'a mut [T]; 3],
    spin_rate: [&'a mut [T]; 3],
}

impl<T: Real> HalfTurnsMut<'_, T> {
    #[inline(always)]
    fn set(&mut self, i: usize, turn: &HalfTurn<T>) {
        let e = &turn.rotation;
        let entries = [e.c[0].x, e.c[1].y, e.c[2].z, e.c[2].x, e.c[0].y, e.c[1].z];
        for (column, entry) in self.rotation.iter_mut().zip(entries) {
            column[i] = entry;
        }
        for (column, v) in self.spin.iter_mut().zip(turn.spin.to_array()) {
            column[i] = v;
        }
        for (column, v) in self.spin_rate.iter_mut().zip(turn.spin_rate.to_array()) {
            column[i] = v;
        }
    }
}

/// [`HalfTurns`]' columns cut to the cells, to read.
struct HalfTurnsRef<'a, T> {
    planar: bool,
    rotation: [&'a [T]; 6],
    spin: [&'a [T]; 3],
    spin_rate: [&'a [T]; 3],
}

impl<T: Real> HalfTurnsRef<'_, T> {
    fn len(&self) -> usize {
        self.rotation[0].len()
    }

    /// E of cell i.
    #[inline(always)]
    fn rotation(&self, i: usize) -> Mat3<T> {
        let r = &self.rotation;
        let (d0, d1, d2) = (r[0][i], r[1][i], r[2][i]);
        let (f0b, f0c, f1bc) = (r[3][i], r[4][i], r[5][i]);
        Mat3::from_columns(
            Vec3::new(d0, f0c, -f0b),
            Vec3::new(-f0c, d1, f1bc),
            Vec3::new(f0b, f1bc, d2),
        )
    }

    /// The same columns, each cut to `n` cells where the caller's loop sees it, so
    /// that reading cells below `n` needs no bounds check.
    #[inline(always)]
    fn cut(&self, n: usize) -> Self {
        let r = &self.rotation;
        let (s, sr) = (&self.spin, &self.spin_rate);
        HalfTurnsRef {
            planar: self.planar,
            rotation: [
                &r[0][..n],
                &r[1][..n],
                &r[2][..n],
                &r[3][..n],
                &r[4][..n],
                &r[5][..n],
            ],
            spin: [&s[0][..n], &s[1][..n], &s[2][..n]],
            spin_rate: [&sr[0][..n], &sr[1][..n], &sr[2][..n]],
        }
    }

    #[inline(always)]
    fn get(&self, i: usize) -> HalfTurn<T> {
        let vec = |v: &[&[T]; 3]| Vec3::new(v[0][i], v[1][i], v[2][i]);
        HalfTurn {
            rotation: self.rotation(i),
            spin: vec(&self.spin),
            spin_rate: vec(&self.spin_rate),
        }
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

/// [`body_kinematics`] of a planar shape ([`Shape::is_planar`]) whose head moves in
/// that plane (v0 and the current with no third head-frame component, w0 along e3):
/// every node and segment then stays in the plane and every spin lies along e3. The
/// same values as the general forms (up to the sign of an exact zero) without their
/// products by those zeros: w x u = (-(w u_y), w u_x) for u in the plane.
pub fn body_kinematics_in_plane<T: Real>(
    head: &HeadState<T>,
    shape: &Shape<T>,
    current: Vec3<T>,
    cells: &mut [CellKinematics<T>],
    nodes: &mut [PointKinematics<T>],
) {
    let zero = T::zero();
    let (v0, w0) = ([head.v0_head.x, head.v0_head.y], head.w0_head.z);
    let turn = |u: [T; 2]| [-(w0 * u[1]), w0 * u[0]];
    let in_plane = |v: [T; 2]| Vec3::new(v[0], v[1], zero);
    let xi = shape.xi.iter().zip(&shape.xi_rate).zip(&shape.xi_acc);
    for (node, ((x, rate), acc)) in nodes.iter_mut().zip(xi) {
        let (x, rate) = ([x.x, x.y], [rate.x, rate.y]);
        let (wx, wr) = (turn(x), turn(rate));
        let wwx = turn(wx);
        let vel = std::array::from_fn(|j| v0[j] + wx[j] + rate[j]);
        let acc_free = [wwx[0] + wr[0] * 2.0 + acc.x, wwx[1] + wr[1] * 2.0 + acc.y];
        *node = PointKinematics {
            d: in_plane(x),
            vel: in_plane(vel),
            acc_free: in_plane(acc_free),
        };
    }
    let along_e3 = |v: T| Vec3::new(zero, zero, v);
    let segments = shape
        .mid_frame
        .iter()
        .zip(&shape.mid_spin)
        .zip(&shape.mid_spin_rate)
        .zip(nodes.windows(2));
    for (cell, (((&frame, spin), spin_rate), ends)) in cells.iter_mut().zip(segments) {
        let (a, b) = (&ends[0], &ends[1]);
        let point = PointKinematics {
            d: (a.d + b.d) * 0.5,
            vel: (a.vel + b.vel) * 0.5,
            acc_free: (a.acc_free + b.acc_free) * 0.5,
        };
        let (t1, t2) = (frame.c[0], frame.c[1]);
        let (ux, uy) = (point.vel.x - current.x, point.vel.y - current.y);
        let w = w0 + spin.z;
        *cell = CellKinematics {
            point,
            frame,
            v: Vec3::new(t1.x * ux + t1.y * uy, t2.x * ux + t2.y * uy, zero),
            spin: along_e3(w),
            w: along_e3(w),
            spin_acc_free: along_e3(spin_rate.z),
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
    fn the_half_turns_pass_gives_each_cells_half_turn_to_the_bit() {
        // |theta|^2 from 0 to about 1: the short series, the long one and the closed
        // forms, in one body.
        let strain: Vec<Strain<f64>> = (0..60)
            .map(|i| {
                let x = i as f64 * 0.05;
                Strain {
                    k2: Jet::new(20.0 * x * x.sin(), 3.0 * x.cos(), -7.0 * x),
                    k3: Jet::new(25.0 * x * x.cos() - 4.0, -2.0 * x, 5.0 * x.sin()),
                }
            })
            .collect();
        let half_length = 0.02;
        let mut turns = HalfTurns::with_cells(strain.len());
        turns.compute(&strain, half_length);
        let cells = turns.cells(strain.len());
        let mut regimes = [0; 3];
        for (i, k) in strain.iter().enumerate() {
            let (b, c) = (k.k2.v * half_length, k.k3.v * half_length);
            let s = b * b + c * c;
            regimes[(s >= SHORT_SERIES_LIMIT) as usize + (s >= SERIES_LIMIT) as usize] += 1;
            let (got, expected) = (cells.get(i), HalfTurn::new(*k, half_length));
            assert_eq!(got.rotation, expected.rotation, "cell {i}");
            assert_eq!(got.spin, expected.spin, "cell {i}");
            assert_eq!(got.spin_rate, expected.spin_rate, "cell {i}");
        }
        assert!(regimes.iter().all(|&n| n > 0), "every regime: {regimes:?}");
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
            let (got, expected) = (planar.get(i), HalfTurn::new(*k, half_length));
            assert_eq!(got.rotation, expected.rotation, "cell {i}");
            assert_eq!(got.spin, expected.spin, "cell {i}");
            assert_eq!(got.spin_rate, expected.spin_rate, "cell {i}");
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
