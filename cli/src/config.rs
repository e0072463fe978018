//! The run description: parameters, initial gait inputs and a schedule of input
//! changes, read from a TOML file that mirrors the model structs.
//!
//! ```toml
//! [body]            # = Params.body, likewise [fluid] [hydro] [gait] [solver] [initial]
//! length = 1.0
//! profile = "anguilliform"  # optional: a shipped profile's name or a CSV path
//!                           # (relative to this file), as the FMU's body.profile
//! [inputs]          # = GaitInputs at t = 0
//! amplitude = 0.08
//! [[schedule]]      # from t = 5 s on; the inputs not named keep their values
//! time = 5.0
//! turn_curvature = 0.5
//! ```
use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use eelswimmer::fmu::variables::{self, Access};
use eelswimmer::model::params::{
    BodyParams, FluidParams, GaitParams, HydroParams, InitialParams, SolverParams,
};
use eelswimmer::model::profile::BodyProfile;
use eelswimmer::{GaitInputs, Params};
use serde::Deserialize;

/// The file as written; unknown keys anywhere are errors that name the key.
#[derive(Debug, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct ConfigFile {
    /// BodyParams' fields, and `profile` as the FMU's String parameter
    /// body.profile takes it (a name or a path, not the table itself).
    body: toml::Table,
    fluid: FluidParams,
    hydro: HydroParams,
    gait: GaitParams,
    solver: SolverParams,
    initial: InitialParams,
    inputs: GaitInputs,
    schedule: Vec<toml::Table>,
}

/// The profiles shipped with the FMU (`profiles/` of the repository), built
/// into the command so that a name works wherever it runs.
pub const SHIPPED_PROFILES: &[(&str, &str)] = &[
    (
        "anguilliform",
        include_str!("../../profiles/anguilliform.csv"),
    ),
    (
        "paper_default",
        include_str!("../../profiles/paper_default.csv"),
    ),
];

/// The table `value` names: a shipped profile (a bare name, as for the FMU's
/// body.profile) or a CSV file, a relative path taken from `base`.
pub fn load_profile(value: &str, base: &Path) -> Result<Option<BodyProfile>> {
    if value.is_empty() {
        return Ok(None);
    }
    let profile = if eelswimmer::fmu::profiles::is_shipped_name(value) {
        let (_, text) = SHIPPED_PROFILES
            .iter()
            .find(|(name, _)| *name == value)
            .ok_or_else(|| {
                let names: Vec<&str> = SHIPPED_PROFILES.iter().map(|(n, _)| *n).collect();
                anyhow!(
                    "body.profile = '{value}': no shipped profile of that name (shipped: {})",
                    names.join(", ")
                )
            })?;
        BodyProfile::parse(value, text)
    } else {
        BodyProfile::read(&base.join(value))
    };
    Ok(Some(
        profile.map_err(|e| anyhow!("body.profile = '{value}': {e}"))?,
    ))
}

/// A change of some gait inputs at a time, as written (resolved against the
/// communication grid by [`resolve_schedule`]).
#[derive(Clone, Debug, PartialEq)]
pub struct InputChange {
    pub time: f64,
    /// GaitInputs field names and their new values.
    pub fields: toml::Table,
}

/// Everything a run needs besides its stop time and interval.
#[derive(Clone, Debug, Default)]
pub struct RunConfig {
    pub params: Params,
    pub inputs: GaitInputs,
    pub schedule: Vec<InputChange>,
}

impl RunConfig {
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read config {}", path.display()))?;
        let base = path.parent().unwrap_or(Path::new("."));
        Self::from_toml_in(&text, base).with_context(|| format!("in config {}", path.display()))
    }

    /// A configuration whose relative paths (a body profile) start from the
    /// working directory.
    #[cfg(test)]
    pub fn from_toml(text: &str) -> Result<Self> {
        Self::from_toml_in(text, Path::new("."))
    }

    fn from_toml_in(text: &str, base: &Path) -> Result<Self> {
        let file: ConfigFile = toml::from_str(text)?;
        let mut table = file.body;
        let profile = match table.remove("profile") {
            None => String::new(),
            Some(toml::Value::String(p)) => p,
            Some(other) => bail!("[body] profile must be a string (a name or a path), not {other}"),
        };
        let mut body: BodyParams = table.try_into().context("in [body]")?;
        body.profile = load_profile(&profile, base)?;
        let schedule = file
            .schedule
            .into_iter()
            .enumerate()
            .map(|(i, entry)| {
                input_change(entry).with_context(|| format!("[[schedule]] entry {}", i + 1))
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(RunConfig {
            params: Params {
                body,
                fluid: file.fluid,
                hydro: file.hydro,
                gait: file.gait,
                solver: file.solver,
                initial: file.initial,
            },
            inputs: file.inputs,
            schedule,
        })
    }
}

fn input_change(mut entry: toml::Table) -> Result<InputChange> {
    let time = match entry.remove("time") {
        Some(toml::Value::Float(t)) => t,
        Some(toml::Value::Integer(t)) => t as f64,
        Some(other) => bail!("`time` must be a number of seconds, not {other}"),
        None => bail!("missing `time`"),
    };
    // Checks the field names and value types now, so a bad entry fails before the run.
    apply_fields(GaitInputs::default(), &entry)?;
    Ok(InputChange {
        time,
        fields: entry,
    })
}

/// `inputs` with the named fields replaced; GaitInputs' own serde definition
/// decides which names exist, so they are written down only once.
fn apply_fields(inputs: GaitInputs, fields: &toml::Table) -> Result<GaitInputs> {
    let mut merged = toml::Table::try_from(inputs)?;
    merged.extend(fields.iter().map(|(k, v)| (k.clone(), v.clone())));
    Ok(merged.try_into()?)
}

/// A schedule change placed on the communication grid: its inputs are set at
/// t = step * interval, before the step that starts there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Switch {
    pub step: u64,
    pub inputs: GaitInputs,
}

/// How far a schedule time may sit from a grid point, relative to the larger of
/// the time and the interval: decimal times such as 0.3 are not exact multiples
/// of 0.1 in binary, but are meant to be.
const GRID_TOLERANCE: f64 = 1e-9;

/// The index of the grid point `time` lies on, or None if it lies between points.
pub fn grid_index(time: f64, interval: f64) -> Option<u64> {
    let k = (time / interval).round();
    let on_grid = (k * interval - time).abs() <= GRID_TOLERANCE * time.abs().max(interval);
    (time.is_finite() && time >= 0.0 && on_grid).then_some(k as u64)
}

/// Places the changes on the grid in time order (file order among equal
/// times), each building on the inputs before it; every resulting set of inputs
/// is checked as the model and the FMU would check it.
pub fn resolve_schedule(
    initial: GaitInputs,
    changes: &[InputChange],
    interval: f64,
) -> Result<Vec<Switch>> {
    let mut ordered: Vec<&InputChange> = changes.iter().collect();
    ordered.sort_by(|a, b| a.time.total_cmp(&b.time));
    let mut inputs = initial;
    ordered
        .into_iter()
        .map(|change| {
            let context = || format!("[[schedule]] entry at time = {}", change.time);
            let step = grid_index(change.time, interval)
                .ok_or_else(|| {
                    anyhow!(
                        "time = {} s is not a non-negative multiple of the interval {} s",
                        change.time,
                        interval
                    )
                })
                .with_context(context)?;
            inputs = apply_fields(inputs, &change.fields).with_context(context)?;
            check_inputs(&inputs).with_context(context)?;
            Ok(Switch { step, inputs })
        })
        .collect()
}

/// The model's validation, then the declared min/max of the FMU's variable
/// table, so that every run `eel simulate` accepts the FMU accepts too.
pub fn check_inputs(inputs: &GaitInputs) -> Result<()> {
    inputs.validate()?;
    for v in variables::variables() {
        if let Access::Input { get, .. } = v.access {
            check_range(v, get(inputs))?;
        }
    }
    Ok(())
}

/// As [`check_inputs`], for the parameters.
pub fn check_params(params: &Params) -> Result<()> {
    params.validate()?;
    for v in variables::variables() {
        if let Access::Parameter { get, .. } = v.access {
            check_range(v, get(params))?;
        }
    }
    Ok(())
}

fn check_range(v: &variables::Variable, value: f64) -> Result<()> {
    if v.var_type == variables::VarType::Boolean || v.in_range(value) {
        return Ok(());
    }
    let bound = |b: Option<f64>| b.map_or("unbounded".to_string(), |b| b.to_string());
    bail!(
        "{} = {} is outside the FMU's declared range [{}, {}]",
        v.name,
        value,
        bound(v.min),
        bound(v.max)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_index_accepts_decimal_multiples_and_rejects_points_between() {
        assert_eq!(grid_index(0.3, 0.1), Some(3));
        assert_eq!(grid_index(5.0, 0.01), Some(500));
        assert_eq!(grid_index(0.0, 0.01), Some(0));
        assert_eq!(grid_index(0.005, 0.01), None);
        assert_eq!(grid_index(-0.01, 0.01), None);
        assert_eq!(grid_index(f64::NAN, 0.01), None);
    }

    #[test]
    fn schedule_entries_build_on_the_inputs_before_them_in_time_order() {
        let config = RunConfig::from_toml(
            "[[schedule]]\ntime = 2.0\nalpha = 2.5\n\
             [[schedule]]\ntime = 1\nfrequency = 1\n",
        )
        .unwrap();
        let switches = resolve_schedule(GaitInputs::default(), &config.schedule, 0.5).unwrap();
        assert_eq!(switches.len(), 2);
        assert_eq!(switches[0].step, 2);
        assert_eq!(switches[0].inputs.frequency, 1.0);
        assert_eq!(switches[0].inputs.alpha, GaitInputs::default().alpha);
        assert_eq!(switches[1].step, 4);
        assert_eq!(switches[1].inputs.frequency, 1.0);
        assert_eq!(switches[1].inputs.alpha, 2.5);
    }

    #[test]
    fn a_body_profile_is_loaded_by_name_or_path() {
        let c = RunConfig::from_toml("[body]\nprofile = \"anguilliform\"\n").unwrap();
        let p = c.params.body.profile.expect("a table");
        assert_eq!(p.source, "anguilliform");
        assert_eq!(p.s.first(), Some(&0.0));
        let none = RunConfig::from_toml("[body]\nlength = 2.0\n").unwrap();
        assert_eq!(
            (none.params.body.profile, none.params.body.length),
            (None, 2.0)
        );
        let e = RunConfig::from_toml("[body]\nprofile = \"salmon\"\n").unwrap_err();
        assert!(format!("{e:#}").contains("no shipped profile"), "{e:#}");
        let e = RunConfig::from_toml("[body]\nprofile = \"missing/body.csv\"\n").unwrap_err();
        let e = format!("{e:#}");
        assert!(
            e.contains("missing/body.csv") && e.contains("cannot read"),
            "{e}"
        );
    }

    #[test]
    fn the_built_in_profiles_are_the_shipped_files() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../profiles");
        let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| {
                let name = e.unwrap().file_name().into_string().unwrap();
                name.strip_suffix(".csv").map(str::to_owned)
            })
            .collect();
        on_disk.sort();
        let built_in: Vec<&str> = SHIPPED_PROFILES.iter().map(|(n, _)| *n).collect();
        assert_eq!(on_disk, built_in);
    }

    #[test]
    fn unknown_keys_are_errors_naming_the_key() {
        let top = RunConfig::from_toml("[body]\nlenght = 1.0\n").unwrap_err();
        assert!(format!("{top:#}").contains("lenght"), "{top:#}");
        let entry = RunConfig::from_toml("[[schedule]]\ntime = 1.0\nfrequncy = 1.0\n").unwrap_err();
        assert!(format!("{entry:#}").contains("frequncy"), "{entry:#}");
    }

    #[test]
    fn paper_initial_example_spells_out_exactly_the_model_defaults() {
        let config =
            RunConfig::from_toml(include_str!("../../examples/paper_initial.toml")).unwrap();
        assert_eq!(config.params, Params::default());
        assert_eq!(config.inputs, GaitInputs::default());
        assert!(config.schedule.is_empty());
    }

    #[test]
    fn turning_example_swims_straight_then_adds_a_turn_on_the_default_grid() {
        let config = RunConfig::from_toml(include_str!("../../examples/turning.toml")).unwrap();
        assert_eq!(config.inputs, GaitInputs::default());
        let switches = resolve_schedule(config.inputs, &config.schedule, 0.01).unwrap();
        assert_eq!(switches.len(), 1);
        assert_eq!(switches[0].step, 600);
        assert_eq!(config.inputs.turn_curvature, 0.0);
        assert!(switches[0].inputs.turn_curvature > 0.0);
    }

    #[test]
    fn helix_example_is_law_one_with_equal_amplitudes_a_quarter_period_apart() {
        let config = RunConfig::from_toml(include_str!("../../examples/helix.toml")).unwrap();
        assert_eq!(
            config.params.gait.law,
            eelswimmer::model::GaitLaw::LateralDeflection
        );
        assert_eq!(config.inputs.amplitude, 0.08);
        assert_eq!(config.inputs.pitch_amplitude, 0.08);
        assert_eq!(config.inputs.pitch_phase, std::f64::consts::FRAC_PI_2);
        assert!(config.schedule.is_empty());
    }

    #[test]
    fn dive_example_bends_down_then_up_then_straight() {
        let config = RunConfig::from_toml(include_str!("../../examples/dive.toml")).unwrap();
        let switches = resolve_schedule(config.inputs, &config.schedule, 0.01).unwrap();
        let dives: Vec<f64> = switches.iter().map(|s| s.inputs.dive_curvature).collect();
        assert_eq!(dives, [0.4, -0.4, 0.0]);
        assert_eq!(
            switches.iter().map(|s| s.step).collect::<Vec<_>>(),
            [300, 450, 600]
        );
    }

    #[test]
    fn carling_example_is_law_three_with_a_linear_envelope() {
        let config = RunConfig::from_toml(include_str!("../../examples/carling.toml")).unwrap();
        assert_eq!(
            config.params.gait.law,
            eelswimmer::model::GaitLaw::PolynomialEnvelope
        );
        let i = &config.inputs;
        assert_eq!(
            (i.envelope_c0, i.envelope_c1, i.envelope_c2),
            (0.03125, 1.0, 0.0)
        );
        check_inputs(i).unwrap();
    }

    #[test]
    fn law_four_control_points_are_read_and_scheduled_whole() {
        let config = RunConfig::from_toml(
            "[gait]\nlaw = \"control_points\"\n[inputs]\ncurvature = [1, 2, 3, 4, 5, 6, 7, 8]\n\
             [[schedule]]\ntime = 1.0\ncurvature = [0, 0, 0, 0, 0, 0, 0, -2.5]\n",
        )
        .unwrap();
        assert_eq!(
            config.params.gait.law,
            eelswimmer::model::GaitLaw::ControlPoints
        );
        assert_eq!(
            config.inputs.curvature,
            [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]
        );
        let switches = resolve_schedule(config.inputs, &config.schedule, 0.01).unwrap();
        assert_eq!(switches[0].inputs.curvature[7], -2.5);
        // Seven values are not eight.
        assert!(RunConfig::from_toml("[inputs]\ncurvature = [1, 2, 3, 4, 5, 6, 7]\n").is_err());
        // A singular envelope is refused with its names.
        let bad = GaitInputs {
            envelope_c0: 1.0,
            envelope_c1: -1.0,
            ..GaitInputs::default()
        };
        let e = check_inputs(&bad).unwrap_err().to_string();
        assert!(e.contains("gait.envelope_c1 = -1"), "{e}");
        // Out of the table's range: named by its FMU name.
        let far = GaitInputs {
            curvature: [0.0, 0.0, 0.0, 0.0, 0.0, 60.0, 0.0, 0.0],
            ..GaitInputs::default()
        };
        let e = check_inputs(&far).unwrap_err().to_string();
        assert!(e.contains("gait.curvature[6]") && e.contains("60"), "{e}");
    }

    #[test]
    fn out_of_range_inputs_are_rejected_with_the_variable_name() {
        let inputs = GaitInputs {
            amplitude: 0.7,
            ..GaitInputs::default()
        };
        let e = check_inputs(&inputs).unwrap_err().to_string();
        assert!(e.contains("gait.amplitude") && e.contains("0.7"), "{e}");
    }
}
