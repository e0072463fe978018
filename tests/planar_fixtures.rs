//! Pins the planar swimmer: four runs of the packaged FMU through the FMI 2.0 C API
//! are compared with CSV fixtures recorded from the planar core before the 3-D core
//! replaced it (docs/model.md §3-D 9.1 "planar reduction").
//!
//! Each case runs 10 s in 0.05 s communication steps at `solver.rel_tol` = 1e-14 and
//! `solver.abs_tol` = 1e-16 (the declared minima); a fixture holds the time and every output at each of the
//! 201 communication points (t = 0 included), header = variable names.
//!
//! The rule, per case and per recorded column (outputs matched by *name* through the
//! variable table, so outputs added later are ignored and a recorded one that has gone
//! is a failure):
//! - Real outputs and the time: with `scale` = the largest |old| of that column over the
//!   whole run, every row must satisfy `|new - old| <= 1e-9 * max(scale, TINY)`. Relative
//!   to the column's scale rather than to each value, because most signals cross zero.
//!   A component of a vector (`head.x`, `head.y`; `head.vx`, `head.vy`; `tail.*`,
//!   `com.*`) takes the largest norm of its vector as scale: the error of `head.y` is part
//!   of the position's error, and a swimmer heading along x has a tiny `head.y` column.
//! - Integer outputs (cycle.count): equal at every row.
//! - Discrete outputs (the cycle outputs) of a row are compared with the recorded row, or
//!   with the next or previous recorded row if that one has the new run's cycle count: the
//!   paper's periods are whole numbers of communication steps, so every cycle boundary lies
//!   on a communication point to within round-off and may be counted in either step (see
//!   `discrete_rows`). Continuous outputs are always compared row by row.
//!
//! Re-recording overwrites the fixtures, so it is an ignored test that also needs an
//! environment variable; run it only from the planar core:
//! `EELSWIMMER_RECORD_FIXTURES=1 cargo test --release --test planar_fixtures -- --ignored record`
mod common;

use common::*;
use eelswimmer::fmu::variables::{Causality, VarType, Variability, Variable, variables};
use std::path::PathBuf;

/// Relative tolerance of every continuous Real column, against the column's largest |value|.
const REL_TOL: f64 = 1e-9;
/// Relative tolerance of the discrete cycle outputs (`cycle.*`, Real). Each is computed
/// once per cycle from sums over the accepted steps of that cycle, and at rel_tol 1e-14
/// round-off decides whether a trial step is accepted (about a quarter are rejected), so
/// the step sequence itself is not reproducible from one error control to another: with
/// the frame-invariant error control (docs/model.md, "Error control") law 2's cycle
/// efficiency moves by 1.7e-9 of its scale, and the same build moves it by 2.2e-9 when
/// the communication points are formed as a running sum instead of k h. The continuous
/// outputs are held to `REL_TOL`.
const DISCRETE_REL_TOL: f64 = 5e-9;
/// Floor of a column's scale, in its own unit: an output that is identically zero in
/// the fixture must stay within 1e-9 * TINY of zero.
const TINY: f64 = 1e-12;
const STEP: f64 = 0.05;
const STEPS: usize = 200;
const STOP: f64 = STEP * STEPS as f64;
const TIME: &str = "time";
const CYCLE_COUNT: &str = "cycle.count";

/// Tight integrator tolerances (the declared minima are 1e-14 and 1e-16).
const TIGHT: &[(&str, f64)] = &[("solver.rel_tol", 1e-14), ("solver.abs_tol", 1e-16)];

/// One fixture: what is set before initialisation and which inputs change later.
struct Case {
    name: &'static str,
    start: &'static [(&'static str, f64)],
    /// (communication point, input, new value), set just before the step from that point.
    changes: &'static [(f64, &'static str, f64)],
}

/// The paper's initial gait (table 1), set explicitly so that the case does not
/// depend on the start values.
const PAPER_INITIAL: Case = Case {
    name: "paper_initial",
    start: &[
        ("gait.law", 1.0),
        ("gait.amplitude", 0.08),
        ("gait.alpha", 3.0),
        ("gait.wavelength", 1.0),
        ("gait.frequency", 1.0 / 0.75),
    ],
    changes: &[],
};

/// The paper's optimised gait (table 1), T = 0.65 s.
const PAPER_OPTIMISED: Case = Case {
    name: "paper_optimised",
    start: &[
        ("gait.law", 1.0),
        ("gait.amplitude", 0.06),
        ("gait.alpha", 3.4),
        ("gait.wavelength", 0.52),
        ("gait.frequency", 1.0 / 0.65),
    ],
    changes: &[],
};

/// The initial gait turning from the start, with a frequency step at 5 s so that an
/// input change at a communication point is pinned too.
const TURNING: Case = Case {
    name: "turning",
    start: &[
        ("gait.law", 1.0),
        ("gait.amplitude", 0.08),
        ("gait.alpha", 3.0),
        ("gait.wavelength", 1.0),
        ("gait.frequency", 1.0 / 0.75),
        ("gait.turn_curvature", 0.5),
    ],
    changes: &[(5.0, "gait.frequency", 1.0)],
};

/// A curvature-wave gait; gait.amplitude keeps its start value (unused by law 2).
const LAW2: Case = Case {
    name: "law2",
    start: &[
        ("gait.law", 2.0),
        ("gait.curvature_amplitude", 4.0),
        ("gait.alpha", 0.0),
        ("gait.wavelength", 0.8),
        ("gait.frequency", 1.0),
    ],
    changes: &[],
};

const CASES: [&Case; 4] = [&PAPER_INITIAL, &PAPER_OPTIMISED, &TURNING, &LAW2];

/// Columns and rows of one run; integers are held exactly as f64.
struct Table {
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.names.iter().position(|n| n == name)?;
        Some(self.rows.iter().map(|row| row[j]).collect())
    }
}

fn variable(name: &str) -> &'static Variable {
    variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name} in the variable table"))
}

fn is_integer(name: &str) -> bool {
    name != TIME && variable(name).var_type == VarType::Integer
}

fn outputs() -> Vec<&'static Variable> {
    variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect()
}

fn set(inst: &Instance, name: &str, value: f64) {
    let v = variable(name);
    let vrs = [v.value_reference];
    let status = match v.var_type {
        VarType::Real => inst.set_real(&vrs, &[value]),
        VarType::Integer => inst.set_integer(&vrs, &[value as i32]),
        VarType::Boolean => inst.set_boolean(&vrs, &[i32::from(value != 0.0)]),
        VarType::String => panic!("{name} is a String: a number cannot be set"),
    };
    assert_eq!(status, OK, "set {name} = {value:?}: {}", inst.log.dump());
}

/// The time and every output, in the order of `outputs()`.
fn read_row(inst: &Instance, outputs: &[&Variable]) -> Vec<f64> {
    let (status, time) = inst.real_status(LAST_SUCCESSFUL_TIME);
    assert_eq!(status, OK);
    let values = outputs.iter().map(|v| match v.var_type {
        VarType::Real => inst.reals(&[v.value_reference])[0],
        _ => {
            let (status, value) = inst.get_integer(&[v.value_reference]);
            assert_eq!(status, OK, "get {}: {}", v.name, inst.log.dump());
            f64::from(value[0])
        }
    });
    std::iter::once(time).chain(values).collect()
}

/// Runs a case through the C API of the packaged FMU.
fn run(case: &Case) -> Table {
    let inst = Instance::new();
    assert_eq!(inst.setup(0.0, Some(STOP)), OK);
    for (name, value) in TIGHT.iter().chain(case.start) {
        set(&inst, name, *value);
    }
    assert_eq!(inst.enter_init(), OK, "{}", inst.log.dump());
    assert_eq!(inst.exit_init(), OK, "{}", inst.log.dump());
    let outputs = outputs();
    let mut rows = vec![read_row(&inst, &outputs)];
    for k in 0..STEPS {
        let t = k as f64 * STEP;
        for (_, name, value) in case.changes.iter().filter(|c| (c.0 - t).abs() < STEP / 2.0) {
            set(&inst, name, *value);
        }
        let status = inst.do_step(t, STEP);
        assert_eq!(
            status,
            OK,
            "{}: step from t = {t}: {}",
            case.name,
            inst.log.dump()
        );
        rows.push(read_row(&inst, &outputs));
    }
    let names = std::iter::once(TIME.to_string())
        .chain(outputs.iter().map(|v| v.name.to_string()))
        .collect();
    Table { names, rows }
}

fn fixture_path(case: &Case) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/planar")
        .join(format!("{}.csv", case.name))
}

/// `{:?}` prints the shortest decimal that parses back to the same f64.
fn format_value(name: &str, value: f64) -> String {
    if is_integer(name) {
        format!("{}", value as i64)
    } else {
        format!("{value:?}")
    }
}

fn to_csv(table: &Table) -> String {
    let mut csv = table.names.join(",") + "\n";
    for row in &table.rows {
        let fields: Vec<String> = table
            .names
            .iter()
            .zip(row)
            .map(|(name, value)| format_value(name, *value))
            .collect();
        csv += &(fields.join(",") + "\n");
    }
    csv
}

fn parse_value(name: &str, field: &str, line: usize) -> f64 {
    fn parsed<T: std::str::FromStr>(name: &str, field: &str, line: usize) -> T
    where
        T::Err: std::fmt::Display,
    {
        field
            .parse()
            .unwrap_or_else(|e| panic!("line {line}, {name}: {field:?}: {e}"))
    }
    if is_integer(name) {
        parsed::<i64>(name, field, line) as f64
    } else {
        parsed::<f64>(name, field, line)
    }
}

fn read_fixture(case: &Case) -> Table {
    let path = fixture_path(case);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (record it, see the module doc)", path.display()));
    let mut lines = text.lines();
    let names: Vec<String> = lines
        .next()
        .expect("a header line")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .enumerate()
        .map(|(i, line)| {
            let fields: Vec<&str> = line.split(',').collect();
            assert_eq!(
                fields.len(),
                names.len(),
                "{}: line {}",
                path.display(),
                i + 2
            );
            names
                .iter()
                .zip(fields)
                .map(|(name, field)| parse_value(name, field, i + 2))
                .collect()
        })
        .collect();
    Table { names, rows }
}

/// How one column of a new run compares with the fixture.
struct ColumnReport {
    name: String,
    /// Largest |new - old| / max(scale, TINY) over the rows (0 if equal throughout).
    worst: f64,
    /// First row outside the tolerance: (time, old, new, error, tolerance).
    first_failure: Option<(f64, f64, f64, f64, f64)>,
    failures: usize,
    /// Rows compared.
    rows: usize,
}

fn max_abs(values: &[f64]) -> f64 {
    values.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// The largest norm over the run of the vector whose component `name` is (the
/// columns that share its prefix and have a component suffix x, y, z or vx, vy, vz);
/// None for a scalar output.
fn vector_scale(fixture: &Table, name: &str) -> Option<f64> {
    let (prefix, component) = name.rsplit_once('.')?;
    let family: &[&str] = match component {
        "x" | "y" | "z" => &["x", "y", "z"],
        "vx" | "vy" | "vz" => &["vx", "vy", "vz"],
        _ => return None,
    };
    let columns: Vec<Vec<f64>> = family
        .iter()
        .filter_map(|c| fixture.column(&format!("{prefix}.{c}")))
        .collect();
    let norm_at = |row: usize| columns.iter().map(|c| c[row] * c[row]).sum::<f64>().sqrt();
    Some((0..fixture.rows.len()).map(norm_at).fold(0.0, f64::max))
}

/// Compares one column row by row; `scale` is the largest |old| over the whole run.
fn compare_column(name: &str, scale: f64, times: &[f64], old: &[f64], new: &[f64]) -> ColumnReport {
    let tolerance = if is_integer(name) {
        0.0
    } else if is_discrete(name) {
        DISCRETE_REL_TOL * scale.max(TINY)
    } else {
        REL_TOL * scale.max(TINY)
    };
    let mut report = ColumnReport {
        name: name.to_string(),
        worst: 0.0,
        first_failure: None,
        failures: 0,
        rows: old.len(),
    };
    for ((t, o), n) in times.iter().zip(old).zip(new) {
        let error = (n - o).abs();
        let within = error <= tolerance; // false for NaN
        report.worst = report.worst.max(error / scale.max(TINY));
        if !within {
            report.failures += 1;
            report
                .first_failure
                .get_or_insert((*t, *o, *n, error, tolerance));
            if error.is_nan() {
                report.worst = f64::NAN;
            }
        }
    }
    report
}

/// The result of a comparison: one report per recorded column, the times of the rows
/// whose discrete outputs matched a neighbouring recorded row, and of the rows whose
/// discrete outputs could not be compared (see `discrete_rows`).
struct Comparison {
    columns: Vec<ColumnReport>,
    shifted: Vec<f64>,
    unchecked: Vec<f64>,
}

fn is_discrete(name: &str) -> bool {
    name != TIME && variable(name).variability == Variability::Discrete
}

/// For each row, the recorded row that the discrete outputs (the cycle outputs) of the new
/// run are compared with: the same row, or the next or previous one when the new run has
/// that row's cycle count. Why: with the paper's periods (0.75 s, 0.65 s, 1 s) and 0.05 s
/// steps every cycle boundary falls on a communication point to within round-off (the
/// phase there is within an ulp of 2 pi n), so which of the two steps counts it is decided
/// by the last bit of the integrated phase; a core that integrates the same phase through
/// other steps may count it one step earlier or later. Seen here: `gait.alpha` + 1e-7, or
/// `solver.rel_tol` 1e-13, moved such counts. `None`: the last row counts one more cycle
/// than recorded, i.e. a boundary at the stop time that the recording counted after it
/// (law 2 at 1 Hz ends on one); there is no later row to compare that row with.
/// The continuous outputs are always compared row by row.
fn discrete_rows(old_count: &[f64], new_count: &[f64]) -> Vec<Option<usize>> {
    let has = |k: usize, count: f64| old_count.get(k) == Some(&count);
    let last = old_count.len() - 1;
    new_count
        .iter()
        .enumerate()
        .map(|(k, &count)| {
            if has(k, count) {
                Some(k)
            } else if has(k + 1, count) {
                Some(k + 1)
            } else if k > 0 && has(k - 1, count) {
                Some(k - 1)
            } else if k == last && count == old_count[k] + 1.0 {
                None
            } else {
                Some(k)
            }
        })
        .collect()
}

/// The column's values at the given rows (rows given as `None` left out).
fn pick(column: &[f64], rows: &[Option<usize>]) -> Vec<f64> {
    column
        .iter()
        .zip(rows)
        .filter(|(_, m)| m.is_some())
        .map(|(v, _)| *v)
        .collect()
}

fn compare(old: &Table, new: &Table) -> Result<Comparison, String> {
    if old.rows.len() != new.rows.len() {
        return Err(format!(
            "{} rows recorded, {} now",
            old.rows.len(),
            new.rows.len()
        ));
    }
    let times = old.column(TIME).ok_or("the fixture has no time column")?;
    let rows = match (old.column(CYCLE_COUNT), new.column(CYCLE_COUNT)) {
        (Some(old_count), Some(new_count)) => discrete_rows(&old_count, &new_count),
        _ => (0..old.rows.len()).map(Some).collect(),
    };
    let columns = old
        .names
        .iter()
        .map(|name| {
            let old_column = old.column(name).expect("a column of the fixture");
            let new_column = new
                .column(name)
                .ok_or_else(|| format!("recorded output {name} is no longer an output"))?;
            Ok(if is_discrete(name) {
                let old_aligned: Vec<f64> = rows.iter().flatten().map(|&m| old_column[m]).collect();
                let scale = max_abs(&old_column);
                compare_column(
                    name,
                    scale,
                    &pick(&times, &rows),
                    &old_aligned,
                    &pick(&new_column, &rows),
                )
            } else {
                let scale = vector_scale(old, name).unwrap_or_else(|| max_abs(&old_column));
                compare_column(name, scale, &times, &old_column, &new_column)
            })
        })
        .collect::<Result<_, String>>()?;
    let times_where = |keep: &dyn Fn(usize, Option<usize>) -> bool| {
        rows.iter()
            .enumerate()
            .filter(|&(k, &m)| keep(k, m))
            .map(|(k, _)| times[k])
            .collect()
    };
    Ok(Comparison {
        columns,
        shifted: times_where(&|k, m| m.is_some_and(|m| m != k)),
        unchecked: times_where(&|_, m| m.is_none()),
    })
}

fn describe_failure(r: &ColumnReport) -> Option<String> {
    let (t, old, new, error, tolerance) = r.first_failure?;
    Some(format!(
        "{}: {} of {} rows outside the tolerance; first at t = {t:?}: \
         recorded {old:?}, now {new:?}, error {error:e} > tolerance {tolerance:e}",
        r.name, r.failures, r.rows
    ))
}

fn check(case: &Case) {
    let old = read_fixture(case);
    let new = run(case);
    let comparison = compare(&old, &new).unwrap_or_else(|e| panic!("{}: {e}", case.name));
    let worst = comparison
        .columns
        .iter()
        .max_by(|a, b| a.worst.total_cmp(&b.worst))
        .expect("at least the time column");
    if worst.worst == 0.0 {
        println!("{}: every recorded value reproduced exactly", case.name);
    } else {
        println!(
            "{}: largest error / scale {:e} ({})",
            case.name, worst.worst, worst.name
        );
    }
    if !comparison.unchecked.is_empty() {
        println!(
            "{}: a cycle boundary at the stop time counted in the last step: \
             cycle outputs not compared at t = {:?}",
            case.name, comparison.unchecked
        );
    }
    if !comparison.shifted.is_empty() {
        println!(
            "{}: cycle boundaries counted one step earlier or later at t = {:?}",
            case.name, comparison.shifted
        );
    }
    let failures: Vec<String> = comparison
        .columns
        .iter()
        .filter_map(describe_failure)
        .collect();
    assert!(
        failures.is_empty(),
        "{}: outputs differ from the planar fixture {}:\n{}",
        case.name,
        fixture_path(case).display(),
        failures.join("\n")
    );
}

#[test]
fn paper_initial_gait_matches_the_planar_fixture() {
    check(&PAPER_INITIAL);
}

#[test]
fn paper_optimised_gait_matches_the_planar_fixture() {
    check(&PAPER_OPTIMISED);
}

#[test]
fn turning_gait_with_a_frequency_step_matches_the_planar_fixture() {
    check(&TURNING);
}

#[test]
fn law2_gait_matches_the_planar_fixture() {
    check(&LAW2);
}

fn failed_columns(old: &Table, new: &Table) -> Vec<String> {
    compare(old, new)
        .unwrap()
        .columns
        .iter()
        .filter(|r| r.failures > 0)
        .map(|r| r.name.clone())
        .collect()
}

/// A fixture compares with itself exactly, and a change of one value by twice the
/// tolerance fails in that column only: the comparison can fail.
#[test]
fn the_comparison_rejects_a_change_beyond_the_tolerance() {
    let old = read_fixture(&PAPER_INITIAL);
    let same = compare(&old, &old).unwrap();
    assert!(
        same.columns
            .iter()
            .all(|r| r.worst == 0.0 && r.failures == 0)
    );
    assert!(same.shifted.is_empty() && same.unchecked.is_empty());
    let j = old.names.iter().position(|n| n == "head.y").unwrap();
    let scale = vector_scale(&old, "head.y").unwrap();
    let mut changed = Table {
        names: old.names.clone(),
        rows: old.rows.clone(),
    };
    changed.rows[100][j] += 2.0 * REL_TOL * scale;
    assert_eq!(failed_columns(&old, &changed), ["head.y"]);
}

/// A cycle boundary counted one communication point earlier (the discrete outputs of the
/// next recorded row) passes; a cycle count off by one away from a boundary fails.
#[test]
fn a_cycle_boundary_may_move_across_one_communication_point_only() {
    let old = read_fixture(&PAPER_INITIAL);
    let count = old.names.iter().position(|n| n == CYCLE_COUNT).unwrap();
    let boundary = (1..old.rows.len())
        .find(|&k| old.rows[k][count] != old.rows[k - 1][count])
        .expect("a completed cycle");
    let discrete: Vec<usize> = (0..old.names.len())
        .filter(|&j| is_discrete(&old.names[j]))
        .collect();
    let mut earlier = Table {
        names: old.names.clone(),
        rows: old.rows.clone(),
    };
    for &j in &discrete {
        earlier.rows[boundary - 1][j] = old.rows[boundary][j];
    }
    let comparison = compare(&old, &earlier).unwrap();
    assert!(comparison.columns.iter().all(|r| r.failures == 0));
    assert_eq!(comparison.shifted, [old.rows[boundary - 1][0]]);

    let mut miscounted = Table {
        names: old.names.clone(),
        rows: old.rows.clone(),
    };
    miscounted.rows[boundary + 3][count] += 1.0;
    assert_eq!(failed_columns(&old, &miscounted), [CYCLE_COUNT]);

    // One more cycle in the last row: a boundary at the stop time, not comparable.
    let last = old.rows.len() - 1;
    let mut ends_on_a_boundary = Table {
        names: old.names.clone(),
        rows: old.rows.clone(),
    };
    ends_on_a_boundary.rows[last][count] += 1.0;
    let comparison = compare(&old, &ends_on_a_boundary).unwrap();
    assert!(comparison.columns.iter().all(|r| r.failures == 0));
    assert_eq!(comparison.unchecked, [old.rows[last][0]]);
    ends_on_a_boundary.rows[last][count] += 1.0;
    assert_eq!(failed_columns(&old, &ends_on_a_boundary), [CYCLE_COUNT]);
}

/// The fixture files are exactly what the recorder writes: reading loses nothing.
#[test]
fn the_fixtures_round_trip() {
    for case in CASES {
        let text = std::fs::read_to_string(fixture_path(case)).unwrap();
        assert_eq!(to_csv(&read_fixture(case)), text, "{}", case.name);
    }
}

#[test]
#[ignore = "writes the fixtures: only from the planar core, see the module doc"]
fn record() {
    assert_eq!(
        std::env::var("EELSWIMMER_RECORD_FIXTURES").as_deref(),
        Ok("1"),
        "refusing to overwrite the planar fixtures without EELSWIMMER_RECORD_FIXTURES=1"
    );
    for case in CASES {
        let path = fixture_path(case);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, to_csv(&run(case))).unwrap();
        println!("wrote {}", path.display());
    }
}
