//! Our 3-D types against nalgebra's, in bits and in instructions (the figures, and the
//! decision they led to, are in `math.rs`):
//!
//! ```text
//! cargo build --release -p eel-physics --example nalgebra_count
//! valgrind --tool=callgrind --callgrind-out-file=na.out target/release/examples/nalgebra_count
//! callgrind_annotate --inclusive=yes na.out | grep nalgebra_count::
//! ```
//!
//! Each kernel runs over the cells of a body (N = 100) at f64 and at `Dual64`: the
//! node kinematics' cross products (`kinematics::body`), a section frame applied and
//! transposed (R^T R v), the head quaternion's matrix, and the 6x6 solve of the
//! Newton-Euler system. For each it prints whether nalgebra's result has the same bits as
//! ours (the quaternion's matrix and the solve do not: their operations are ordered
//! differently).
use std::hint::black_box;

use eel_physics::math::{Mat3, Quat, Real, Vec3, solve_spd6};
use nalgebra::{Matrix3, Matrix6, Quaternion, UnitQuaternion, Vector3, Vector6};
use num_dual::Dual64;

const CELLS: usize = 100;
const REPS: usize = 200;

/// A scalar of both worlds.
trait Both: Real + nalgebra::RealField + Copy {}
impl Both for f64 {}
impl Both for Dual64 {}

fn na<T: Both>(v: Vec3<T>) -> Vector3<T> {
    Vector3::new(v.x, v.y, v.z)
}

fn ours<T: Both>(v: &Vector3<T>) -> Vec3<T> {
    Vec3::new(v.x, v.y, v.z)
}

fn na_mat<T: Both>(m: &Mat3<T>) -> Matrix3<T> {
    Matrix3::from_columns(&[na(m.c[0]), na(m.c[1]), na(m.c[2])])
}

/// Cells' data: a unit-ish spin, positions, rates and frames.
struct Cells<T> {
    w: Vec3<T>,
    v0: Vec3<T>,
    x: Vec<Vec3<T>>,
    r: Vec<Vec3<T>>,
    a: Vec<Vec3<T>>,
    frame: Vec<Mat3<T>>,
}

fn cells<T: Both>(scalar: impl Fn(f64, f64) -> T) -> Cells<T> {
    let v = |i: usize, k: f64| {
        let s = i as f64 * 0.01 + k;
        Vec3::new(
            scalar(s.sin(), 0.3),
            scalar((2.0 * s).cos(), -0.1),
            scalar(0.5 * s, 0.7),
        )
    };
    let frame = |i: usize| {
        let q = Quat::from_axis_angle([0.6, 0.0, 0.8], 0.02 * i as f64).to_matrix();
        let lift = |c: Vec3<f64>| Vec3::new(scalar(c.x, 0.1), scalar(c.y, 0.2), scalar(c.z, 0.3));
        Mat3::from_columns(lift(q.c[0]), lift(q.c[1]), lift(q.c[2]))
    };
    Cells {
        w: v(7, 0.2),
        v0: v(3, 1.1),
        x: (0..CELLS).map(|i| v(i, 0.0)).collect(),
        r: (0..CELLS).map(|i| v(i, 0.5)).collect(),
        a: (0..CELLS).map(|i| v(i, 0.9)).collect(),
        frame: (0..CELLS).map(frame).collect(),
    }
}

#[inline(never)]
fn node_ours<T: Both>(c: &Cells<T>, out: &mut [Vec3<T>]) {
    let w = c.w;
    for (i, o) in out.iter_mut().enumerate() {
        let (x, r, a) = (c.x[i], c.r[i], c.a[i]);
        let vel = c.v0 + w.cross(x) + r;
        *o = vel + w.cross(w.cross(x)) + w.cross(r) * 2.0 + a;
    }
}

#[inline(never)]
fn node_nalgebra<T: Both>(c: &Cells<T>, out: &mut [Vec3<T>]) {
    let (w, v0) = (na(c.w), na(c.v0));
    let two = T::cst(2.0);
    for (i, o) in out.iter_mut().enumerate() {
        let (x, r, a) = (na(c.x[i]), na(c.r[i]), na(c.a[i]));
        let vel = v0 + w.cross(&x) + r;
        *o = ours(&(vel + w.cross(&w.cross(&x)) + w.cross(&r) * two + a));
    }
}

#[inline(never)]
fn frame_ours<T: Both>(c: &Cells<T>, out: &mut [Vec3<T>]) {
    for (i, o) in out.iter_mut().enumerate() {
        let m = &c.frame[i];
        *o = m.tr_mul_vec(m.mul_vec(c.x[i]) + c.r[i]);
    }
}

#[inline(never)]
fn frame_nalgebra<T: Both>(c: &Cells<T>, out: &mut [Vec3<T>]) {
    for (i, o) in out.iter_mut().enumerate() {
        let m = na_mat(&c.frame[i]);
        *o = ours(&m.tr_mul(&(m * na(c.x[i]) + na(c.r[i]))));
    }
}

#[inline(never)]
fn quat_ours<T: Both>(q: &[Quat<T>], out: &mut [Mat3<T>]) {
    for (m, q) in out.iter_mut().zip(q) {
        *m = q.normalised().to_matrix();
    }
}

#[inline(never)]
fn quat_nalgebra<T: Both>(q: &[Quat<T>], out: &mut [Mat3<T>]) {
    for (m, q) in out.iter_mut().zip(q) {
        let unit = UnitQuaternion::from_quaternion(Quaternion::new(q.w, q.x, q.y, q.z));
        let r = unit.to_rotation_matrix();
        let c = |j: usize| Vec3::new(r[(0, j)], r[(1, j)], r[(2, j)]);
        *m = Mat3::from_columns(c(0), c(1), c(2));
    }
}

#[inline(never)]
fn solve_ours<T: Both>(m: &[[T; 6]; 6], b: &[T; 6]) -> [T; 6] {
    solve_spd6(m, b).expect("positive definite")
}

#[inline(never)]
fn solve_nalgebra<T: Both>(m: &[[T; 6]; 6], b: &[T; 6]) -> [T; 6] {
    let m = Matrix6::from_fn(|i, j| if i >= j { m[i][j] } else { m[j][i] });
    let x = m
        .cholesky()
        .expect("positive definite")
        .solve(&Vector6::from_column_slice(b));
    std::array::from_fn(|i| x[i])
}

/// Whether two results have the same bits, value and derivative.
fn same_bits<T: Both>(a: &[T], b: &[T], bits: impl Fn(T) -> Vec<u64>) -> bool {
    a.iter().zip(b).all(|(x, y)| bits(*x) == bits(*y))
}

fn run<T: Both>(name: &str, scalar: impl Fn(f64, f64) -> T, bits: impl Fn(T) -> Vec<u64> + Copy) {
    let c = cells(&scalar);
    let flat = |v: &[Vec3<T>]| v.iter().flat_map(|v| v.to_array()).collect::<Vec<T>>();
    let (mut a, mut b) = (vec![Vec3::zero(); CELLS], vec![Vec3::zero(); CELLS]);
    for _ in 0..REPS {
        node_ours(black_box(&c), &mut a);
        node_nalgebra(black_box(&c), &mut b);
    }
    println!(
        "{name} node kinematics: same bits {}",
        same_bits(&flat(&a), &flat(&b), bits)
    );
    for _ in 0..REPS {
        frame_ours(black_box(&c), &mut a);
        frame_nalgebra(black_box(&c), &mut b);
    }
    println!(
        "{name} R^T R v: same bits {}",
        same_bits(&flat(&a), &flat(&b), bits)
    );
    let q: Vec<Quat<T>> =
        c.x.iter()
            .map(|v| Quat::new(v.y + 2.0, v.x, v.y, v.z))
            .collect();
    let (mut ma, mut mb) = (vec![Mat3::identity(); CELLS], vec![Mat3::identity(); CELLS]);
    for _ in 0..REPS {
        quat_ours(black_box(&q), &mut ma);
        quat_nalgebra(black_box(&q), &mut mb);
    }
    let mats = |m: &[Mat3<T>]| m.iter().flat_map(|m| flat(&m.c)).collect::<Vec<T>>();
    println!(
        "{name} quaternion matrix: same bits {}",
        same_bits(&mats(&ma), &mats(&mb), bits)
    );
    let m: [[T; 6]; 6] = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let d = if i == j { 3.0 } else { 0.0 };
            scalar(
                1.0 / (1.0 + (i as f64 - j as f64).abs()) + d,
                0.1 * (i + j) as f64,
            )
        })
    });
    let rhs: [T; 6] = std::array::from_fn(|i| scalar(i as f64 - 2.5, 0.3));
    let zero = <T as Real>::zero();
    let (mut x, mut y) = ([zero; 6], [zero; 6]);
    for _ in 0..REPS * CELLS / 10 {
        x = solve_ours(black_box(&m), black_box(&rhs));
        y = solve_nalgebra(black_box(&m), black_box(&rhs));
    }
    println!("{name} 6x6 solve: same bits {}", same_bits(&x, &y, bits));
}

fn main() {
    run("f64", |v, _| v, |x: f64| vec![x.to_bits()]);
    run("Dual64", Dual64::new, |x: Dual64| {
        vec![x.re.to_bits(), x.eps.to_bits()]
    });
}
