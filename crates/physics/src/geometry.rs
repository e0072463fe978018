//! Body geometry and sectional properties (docs/model.md §2, §3-D 2),
//! sampled once per swimmer at the cell midpoints of a uniform grid of N cells.
//!
//! The shape functions a(X), b(X) are the parametric head and taper of docs/model.md §2, or
//! a tabulated profile ([`crate::profile`], docs/model.md §2.4) linearly
//! interpolated between its rows. Every sectional property of the table of docs/model.md (2.3)
//! (mu, J, m_a2, m_a3, I_a, H2, H3, P) then follows from the table's a and b
//! exactly as for the parametric body. Only the head needs a rule of its own,
//! since a table has no l_h, a_h, b_h: following docs/model.md (2.5), the head of a
//! tabulated body ends at X_h where the section area pi a b is largest, and its
//! semi-axes are taken there, so that M_a1 = rho k (2 pi / 3) X_h a(X_h) b(X_h)
//! and S = pi a(X_h) b(X_h) (docs/model.md §2 with l_h = X_h, a_h = a(X_h),
//! b_h = b(X_h)). For the parametric body the largest section is the end of
//! the head (the taper only narrows), so the rule gives back the values of docs/model.md (2.3);
//! for a body whose largest section lies far back (the anguilliform profile's
//! at about 0.3 L) the "head" is longer than the anatomical one, and M_a1 grows
//! with it: the rule treats everything ahead of the thickest section as the
//! blunt fore-body whose axial added mass and frontal area resist the swim.
use super::params::{BodyParams, FluidParams, HydroParams};

/// Half-width a(X) and half-height b(X) of the elliptic section at abscissa X (m).
pub fn half_axes(body: &BodyParams, x: f64) -> (f64, f64) {
    if let Some(profile) = &body.profile {
        let (a, b) = profile.half_axes_at(x / body.length);
        return (a * body.length, b * body.length);
    }
    let lh = body.head_length;
    if x < lh {
        let r = 1.0 - x / lh;
        let s = (1.0 - r * r).max(0.0).sqrt();
        (body.head_half_width * s, body.head_half_height * s)
    } else {
        let u = (x - lh) / (body.length - lh);
        (
            body.head_half_width + (body.tail_half_width - body.head_half_width) * u,
            body.head_half_height + (body.tail_half_height - body.head_half_height) * u,
        )
    }
}

/// The head of the body for M_a1 and S (docs/model.md §2): (l_h, a_h, b_h), m.
/// A tabulated body's head ends where its section area is largest (see the
/// module documentation).
pub fn head(body: &BodyParams) -> (f64, f64, f64) {
    match &body.profile {
        Some(profile) => {
            let h = profile.head();
            let l = body.length;
            (h.s * l, h.half_width * l, h.half_height * l)
        }
        None => (
            body.head_length,
            body.head_half_width,
            body.head_half_height,
        ),
    }
}

/// Ramanujan's approximation of the perimeter of an ellipse of semi-axes a, b.
pub fn ellipse_perimeter(a: f64, b: f64) -> f64 {
    std::f64::consts::PI * (3.0 * (a + b) - ((3.0 * a + b) * (a + 3.0 * b)).sqrt())
}

/// The discretised body: grid and lineic properties at cell midpoints (SI units).
#[derive(Clone, Debug)]
pub struct Geometry {
    /// N.
    pub cells: usize,
    /// L, m.
    pub length: f64,
    /// Cell length h = L / N, m.
    pub h: f64,
    /// Midpoint abscissae X_i = (i + 1/2) h, m.
    pub x_mid: Vec<f64>,
    /// mu: lineic body mass, kg/m.
    pub mu: Vec<f64>,
    /// J = diag(J1, J2, J3): lineic inertia in the section frame, kg m
    /// (J3 is the 2-D j).
    pub j: Vec<[f64; 3]>,
    /// m_a2, m_a3: lineic added masses along t2 and t3, kg/m.
    pub ma2: Vec<f64>,
    pub ma3: Vec<f64>,
    /// I_a: lineic added inertia for roll of the section, kg m.
    pub ia: Vec<f64>,
    /// H2 = 2 b and H3 = 2 a: widths facing a cross-flow along t2 and t3, m.
    pub height: Vec<f64>,
    pub width: Vec<f64>,
    /// rho pi a b: lineic mass of the displaced water, kg/m.
    pub displaced: Vec<f64>,
    /// P: section perimeter, m.
    pub perimeter: Vec<f64>,
    /// m_a2(L), m_a3(L): added masses of the tail section, kg/m.
    pub ma2_tail: f64,
    pub ma3_tail: f64,
    /// M_a1: axial added mass of the head, kg.
    pub ma1_head: f64,
    /// S: frontal area of the head, m^2.
    pub nose_area: f64,
    /// Total body mass, kg.
    pub mass: f64,
    /// sqrt(X) at the nodes X = i h, for the exact laminar friction integral.
    pub sqrt_node: Vec<f64>,
    /// X^(4/5) at the nodes, for the exact turbulent friction integral.
    pub pow45_node: Vec<f64>,
}

impl Geometry {
    pub fn new(body: &BodyParams, fluid: &FluidParams, hydro: &HydroParams, cells: usize) -> Self {
        let length = body.length;
        let h = length / cells as f64;
        let x_mid: Vec<f64> = (0..cells).map(|i| (i as f64 + 0.5) * h).collect();
        let axes: Vec<(f64, f64)> = x_mid.iter().map(|&x| half_axes(body, x)).collect();
        let pi = std::f64::consts::PI;
        let mu: Vec<f64> = axes
            .iter()
            .map(|&(a, b)| body.density * pi * a * b)
            .collect();
        let j = axes
            .iter()
            .zip(&mu)
            .map(|(&(a, b), &m)| [m * (a * a + b * b) / 4.0, m * b * b / 4.0, m * a * a / 4.0])
            .collect();
        let rho = fluid.density;
        let ma2 = axes.iter().map(|&(_, b)| rho * pi * b * b).collect();
        let ma3 = axes.iter().map(|&(a, _)| rho * pi * a * a).collect();
        let ia = axes
            .iter()
            .map(|&(a, b)| rho * pi * (a * a - b * b).powi(2) / 8.0)
            .collect();
        let height = axes.iter().map(|&(_, b)| 2.0 * b).collect();
        let width = axes.iter().map(|&(a, _)| 2.0 * a).collect();
        let displaced = axes.iter().map(|&(a, b)| rho * pi * a * b).collect();
        let perimeter = axes.iter().map(|&(a, b)| ellipse_perimeter(a, b)).collect();
        let (a_tail, b_tail) = half_axes(body, length);
        let nodes = (0..=cells).map(|i| i as f64 * h);
        let (head_length, head_half_width, head_half_height) = head(body);
        Geometry {
            cells,
            length,
            h,
            mass: mu.iter().sum::<f64>() * h,
            mu,
            j,
            ma2,
            ma3,
            ia,
            height,
            width,
            displaced,
            perimeter,
            ma2_tail: rho * pi * b_tail * b_tail,
            ma3_tail: rho * pi * a_tail * a_tail,
            ma1_head: fluid.density
                * hydro.k_axial
                * (2.0 * pi / 3.0)
                * head_length
                * head_half_width
                * head_half_height,
            nose_area: pi * head_half_width * head_half_height,
            sqrt_node: nodes.clone().map(f64::sqrt).collect(),
            pow45_node: nodes.map(|x| libm::pow(x, 0.8)).collect(),
            x_mid,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sections_follow_the_spec_shape() {
        let b = BodyParams::default();
        assert_eq!(half_axes(&b, 0.0), (0.0, 0.0));
        let (a, bb) = half_axes(&b, 0.1);
        assert!((a - 0.04).abs() < 1e-15 && (bb - 0.06).abs() < 1e-15);
        let (a, bb) = half_axes(&b, 1.0);
        assert!((a - 0.01).abs() < 1e-15 && (bb - 0.04).abs() < 1e-15);
        // A circle's perimeter is exact under Ramanujan's formula.
        assert!((ellipse_perimeter(1.0, 1.0) - 2.0 * std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn mass_converges_to_the_analytic_volume() {
        // Head: half ellipsoid (2/3) pi l a b; body: integral of pi a b over a linear taper.
        let b = BodyParams::default();
        let (lh, ah, bh, at, bt) = (0.1, 0.04, 0.06, 0.01, 0.04);
        let lb = 0.9;
        let head = 2.0 / 3.0 * std::f64::consts::PI * lh * ah * bh;
        let taper = std::f64::consts::PI
            * lb
            * (ah * bh + (ah * (bt - bh) + bh * (at - ah)) / 2.0 + (at - ah) * (bt - bh) / 3.0);
        let exact = 1000.0 * (head + taper);
        let g = Geometry::new(&b, &FluidParams::default(), &HydroParams::default(), 4000);
        assert!(
            (g.mass - exact).abs() / exact < 1e-4,
            "{} vs {}",
            g.mass,
            exact
        );
    }
}
