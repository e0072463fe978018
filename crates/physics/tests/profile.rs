//! Tabulated body profiles (docs/model.md §2.4): the geometry of a table equals
//! the parametric body's at the table's rows, the paper's default body as a
//! table swims like the parametric one, and the shipped anguilliform body swims.
use eel_physics::geometry::{Geometry, half_axes};
use eel_physics::params::{BodyParams, FluidParams, HydroParams};
use eel_physics::profile::BodyProfile;
use eel_physics::{GaitInputs, ModelError, Params, Swimmer};

const PAPER_DEFAULT: &str = include_str!("../../../profiles/paper_default.csv");
const ANGUILLIFORM: &str = include_str!("../../../profiles/anguilliform.csv");

/// Relative agreement of the paper_default table with the parametric body in
/// the swimmer's outputs after 6 s of the paper's initial gait (measured:
/// 3.5e-4 on the body mass, 1.1e-4 on the cycle mean speed, 1.2e-4 on the mean
/// fluid power, 1.3e-4 on the nose's distance from its start; the table's head
/// is 16 chords of the half-ellipse, which lose a little of its volume).
const DEFAULT_TABLE_TOLERANCE: f64 = 1e-3;

fn with_profile(profile: BodyProfile) -> Params {
    let mut p = Params::default();
    p.body.profile = Some(profile);
    p
}

/// The parametric body's sections at `s` (with L = 1) as a table.
fn table_of_parametric(s: &[f64]) -> BodyProfile {
    let body = BodyParams::default();
    let (half_width, half_height) = s.iter().map(|&x| half_axes(&body, x)).unzip();
    BodyProfile {
        source: "the parametric body".into(),
        s: s.to_vec(),
        half_width,
        half_height,
    }
}

#[test]
fn geometry_from_a_table_equals_the_parametric_body_at_the_tables_rows() {
    let cells = 100;
    let h = 1.0 / cells as f64;
    // Rows at every cell midpoint, at the end of the head and at both ends.
    let mut s: Vec<f64> = (0..cells).map(|i| (i as f64 + 0.5) * h).collect();
    s.extend([0.0, 0.1, 1.0]);
    s.sort_by(f64::total_cmp);
    let tabulated = with_profile(table_of_parametric(&s));
    let parametric = Params::default();
    let geometry = |p: &Params| {
        Geometry::new(
            &p.body,
            &FluidParams::default(),
            &HydroParams::default(),
            cells,
        )
    };
    let (t, p) = (geometry(&tabulated), geometry(&parametric));
    assert_eq!(t.x_mid, p.x_mid);
    assert_eq!(t.mu, p.mu);
    assert_eq!(t.j, p.j);
    assert_eq!(t.ma2, p.ma2);
    assert_eq!(t.ma3, p.ma3);
    assert_eq!(t.ia, p.ia);
    assert_eq!(t.height, p.height);
    assert_eq!(t.width, p.width);
    assert_eq!(t.displaced, p.displaced);
    assert_eq!(t.perimeter, p.perimeter);
    assert_eq!(t.mass, p.mass);
    assert_eq!((t.ma2_tail, t.ma3_tail), (p.ma2_tail, p.ma3_tail));
    // The largest section is the end of the head: M_a1 and S are those of docs/model.md (2.3).
    assert_eq!(t.ma1_head, p.ma1_head);
    assert_eq!(t.nose_area, p.nose_area);
}

#[test]
fn between_rows_the_table_is_interpolated_not_the_parametric_body() {
    // Two rows only: a cone from the nose to the tail, whatever the parametric fields say.
    let cone = BodyProfile::parse("cone", "s,half_width,half_height\n0,0,0\n1,0.1,0.2\n").unwrap();
    let p = with_profile(cone);
    let (a, b) = half_axes(&p.body, 0.25);
    assert!(
        (a - 0.025).abs() < 1e-15 && (b - 0.05).abs() < 1e-15,
        "{a} {b}"
    );
    let g = Geometry::new(&p.body, &p.fluid, &p.hydro, 100);
    // The largest section is the tail: the "head" is the whole body.
    let expected_ma1 = 1000.0 * 0.32 * (2.0 * std::f64::consts::PI / 3.0) * 1.0 * 0.1 * 0.2;
    assert!((g.ma1_head - expected_ma1).abs() < 1e-12 * expected_ma1);
}

fn swim(params: Params, until: f64) -> Swimmer {
    let mut s = Swimmer::new(params, GaitInputs::default()).unwrap();
    s.advance_to(until).unwrap();
    s
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn the_paper_default_table_swims_like_the_parametric_body() {
    let table = BodyProfile::parse("paper_default", PAPER_DEFAULT).unwrap();
    let t = swim(with_profile(table), 6.0);
    let p = swim(Params::default(), 6.0);
    let (ct, cp) = (t.last_cycle().unwrap(), p.last_cycle().unwrap());
    let (ot, op) = (t.outputs(), p.outputs());
    let distance = |o: &eel_physics::Outputs| o.head_x.hypot(o.head_y);
    let errors = [
        ("mass", relative(t.body_mass(), p.body_mass())),
        ("cycle mean speed", relative(ct.mean_speed, cp.mean_speed)),
        ("cycle mean power", relative(ct.mean_power, cp.mean_power)),
        ("distance", relative(distance(ot), distance(op))),
        (
            "head added mass",
            relative(t.head_added_mass(), p.head_added_mass()),
        ),
        (
            "tail added mass",
            relative(t.tail_added_mass(), p.tail_added_mass()),
        ),
    ];
    for (what, e) in errors {
        println!("{what}: relative difference {e:.2e}");
        assert!(e < DEFAULT_TABLE_TOLERANCE, "{what}: {e}");
    }
    // Not the same body either: the chords of the head are seen.
    assert_ne!(t.body_mass(), p.body_mass());
}

#[test]
fn the_anguilliform_body_swims_forward_on_its_tail_fin() {
    let table = BodyProfile::parse("anguilliform", ANGUILLIFORM).unwrap();
    let head = table.head();
    println!("anguilliform head: {head:?}");
    assert!(head.s > 0.2 && head.s < 0.4, "{head:?}");
    let params = with_profile(table);
    let s = swim(params.clone(), 6.0);
    let cycle = s.last_cycle().unwrap();
    println!(
        "anguilliform: mass {} kg, cycle mean speed {} m/s, St {}",
        s.body_mass(),
        cycle.mean_speed,
        cycle.strouhal
    );
    assert!(cycle.mean_speed > 0.05, "{}", cycle.mean_speed);
    assert!(s.tail_added_mass() > 0.0);
    // Without the tail force the same body is slower: the fin's height propels it.
    let mut no_tail = params;
    no_tail.hydro.tail_force = false;
    let slow = swim(no_tail, 6.0);
    assert!(slow.last_cycle().unwrap().mean_speed < cycle.mean_speed);
}

#[test]
fn a_bad_table_in_the_parameters_is_refused_by_the_swimmer() {
    let mut table = BodyProfile::parse("paper_default", PAPER_DEFAULT).unwrap();
    table.half_height[3] = -1.0;
    let err = Swimmer::new(with_profile(table), GaitInputs::default()).unwrap_err();
    assert!(matches!(err, ModelError::InvalidProfile(_)), "{err}");
    let message = err.to_string();
    assert!(
        message.contains("body.profile")
            && message.contains("paper_default")
            && message.contains("row 4")
            && message.contains("negative"),
        "{message}"
    );
}

#[test]
fn with_a_table_the_parametric_shape_fields_are_ignored() {
    let table = BodyProfile::parse("paper_default", PAPER_DEFAULT).unwrap();
    let mut p = with_profile(table);
    let reference = swim(p.clone(), 1.0);
    p.body.head_length = 5.0; // invalid for the parametric body, unused here
    p.body.tail_half_width = -1.0;
    let ignored = swim(p, 1.0);
    assert_eq!(reference.outputs(), ignored.outputs());
}
