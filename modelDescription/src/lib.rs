//! modelDescription.xml: generated from `eelswimmer::fmu::variables`, and read back.
//!
//! The flow is table -> [`ModelDescription`] (plain data, [`ModelDescription::from_table`])
//! -> XML ([`ModelDescription::to_xml`]) and XML -> [`ModelDescription`] ([`parse`]), so a
//! packaged file can be compared with the table field by field. Every FMI rule that
//! decides an attribute (which `initial` a causality/variability pair gets, which
//! variables are initial unknowns) lives in [`rules`], once.
mod reader;
pub mod rules;
mod writer;
pub mod writer3;

use std::collections::BTreeMap;

pub use eelswimmer::fmu::variables::{Causality, VarType, Variability};
pub use reader::{ReadError, parse, read_file};
pub use rules::Initial;
pub use writer::real as format_real;
pub use writer3::model_description3_xml;

use eelswimmer::fmu::variables::{self as table, Variable};

/// The `generationTool` attribute (no date: the file is reproducible).
pub const GENERATION_TOOL: &str =
    concat!("EelSwimmer model-description ", env!("CARGO_PKG_VERSION"));

/// The capability flags of `<CoSimulation>` (docs/fmu-interface.md §3.1): the ones we claim are
/// true, every other flag the FMI 2.0 schema defines is written as false. The
/// directional derivatives are those of Model Exchange, at the communication point.
pub const CAPABILITIES_TRUE: &[&str] = &[
    "canHandleVariableCommunicationStepSize",
    "canGetAndSetFMUstate",
    "canSerializeFMUstate",
    "canNotUseMemoryManagementFunctions",
    "providesDirectionalDerivative",
];
/// The remaining boolean CoSimulation flags of the FMI 2.0 schema.
pub const CAPABILITIES_FALSE: &[&str] = &[
    "needsExecutionTool",
    "canInterpolateInputs",
    "canRunAsynchronuously",
    "canBeInstantiatedOnlyOncePerProcess",
];

/// The capability flags of `<ModelExchange>` claimed true; every other flag of
/// the FMI 2.0 schema is written as false.
pub const ME_CAPABILITIES_TRUE: &[&str] = &[
    "canGetAndSetFMUstate",
    "canSerializeFMUstate",
    "canNotUseMemoryManagementFunctions",
    "providesDirectionalDerivative",
];
/// The remaining boolean ModelExchange flags of the FMI 2.0 schema.
pub const ME_CAPABILITIES_FALSE: &[&str] = &[
    "needsExecutionTool",
    "completedIntegratorStepNotNeeded",
    "canBeInstantiatedOnlyOncePerProcess",
];

/// Everything the modelDescription.xml says, as plain data.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelDescription {
    pub fmi_version: String,
    pub model_name: String,
    pub description: String,
    pub guid: String,
    pub generation_tool: String,
    pub variable_naming_convention: String,
    pub number_of_event_indicators: u32,
    pub model_exchange: Option<ModelExchange>,
    pub co_simulation: CoSimulation,
    pub units: Vec<UnitDefinition>,
    pub log_categories: Vec<LogCategory>,
    pub default_experiment: DefaultExperiment,
    pub variables: Vec<ScalarVariable>,
    /// `<Outputs>`: each output's 1-based index into `variables` (FMI 2.0
    /// section 2.2.8) and the indices of the states and inputs it depends on.
    pub outputs: Vec<Unknown>,
    /// `<Derivatives>`: the derivative's index and the indices it depends on.
    pub derivatives: Vec<Unknown>,
    pub initial_unknowns: Vec<usize>,
}

/// An `<Unknown>` with its dependencies (None: the attribute is absent, so it
/// depends on every known).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unknown {
    pub index: usize,
    pub dependencies: Option<Vec<usize>>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ModelExchange {
    pub model_identifier: String,
    pub flags: BTreeMap<String, bool>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct CoSimulation {
    pub model_identifier: String,
    /// Every boolean capability attribute, by name.
    pub flags: BTreeMap<String, bool>,
    pub max_output_derivative_order: u32,
}

/// A unit with its SI base-unit exponents (only those used by the table).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnitDefinition {
    pub name: String,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogCategory {
    pub name: String,
    pub description: String,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// One `<ScalarVariable>`. Values of every type are held as f64 (integers and
/// booleans are exact in f64; a boolean is 0 or 1), as in the variable table.
#[derive(Clone, Debug, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub description: String,
    pub start: Option<f64>,
    /// The start value of a String variable (`start` is then None).
    pub start_text: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub unit: Option<String>,
    /// For a derivative: the 1-based index of its state.
    pub derivative: Option<usize>,
}

impl ScalarVariable {
    /// The row of the table as it must appear in the XML.
    pub fn from_row(v: &Variable) -> Self {
        let initial = rules::initial_for(v.causality, v.variability);
        ScalarVariable {
            name: v.name.to_owned(),
            value_reference: v.value_reference,
            var_type: v.var_type,
            causality: v.causality,
            variability: v.variability,
            initial,
            description: v.description.to_owned(),
            start: rules::start_allowed(v.causality, initial)
                .then(|| table::start_value(v))
                .flatten(),
            start_text: rules::start_allowed(v.causality, initial)
                .then(|| table::start_text(v))
                .flatten(),
            min: v.min,
            max: v.max,
            unit: v.unit.map(str::to_owned),
            derivative: None,
        }
    }
}

fn flags(on: &[&str], off: &[&str]) -> BTreeMap<String, bool> {
    on.iter()
        .map(|f| (f.to_string(), true))
        .chain(off.iter().map(|f| (f.to_string(), false)))
        .collect()
}

/// The 1-based index of the row with `Access::State { index }` for each state.
fn state_indices(rows: &[Variable]) -> BTreeMap<usize, usize> {
    rows.iter()
        .enumerate()
        .filter_map(|(i, v)| match v.access {
            table::Access::State { index } => Some((index, i + 1)),
            _ => None,
        })
        .collect()
}

/// The 1-based index of the Real row with value reference `vr`.
fn index_of(rows: &[Variable], vr: u32) -> usize {
    rows.iter()
        .position(|v| v.var_type == VarType::Real && v.value_reference == vr)
        .map(|i| i + 1)
        .expect("a dependency is a row of the table")
}

/// Value references of knowns as sorted 1-based indices.
fn dependency_indices(rows: &[Variable], knowns: Vec<u32>) -> Vec<usize> {
    let mut deps: Vec<usize> = knowns.into_iter().map(|vr| index_of(rows, vr)).collect();
    deps.sort_unstable();
    deps
}

/// `<Derivatives>`: every derivative row, with the indices of what it depends on.
fn derivative_unknowns(rows: &[Variable]) -> Vec<Unknown> {
    rows.iter()
        .enumerate()
        .filter_map(|(i, v)| match v.access {
            table::Access::Derivative { index } => Some(Unknown {
                index: i + 1,
                dependencies: Some(dependency_indices(
                    rows,
                    eelswimmer::fmu::exchange::derivative_dependencies(index),
                )),
            }),
            _ => None,
        })
        .collect()
}

/// `<Outputs>`: every output row in index order, with the indices of the
/// states and inputs it depends on (`fmu::exchange::output_dependencies`).
fn output_unknowns(rows: &[Variable]) -> Vec<Unknown> {
    rows.iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| Unknown {
            index: i + 1,
            dependencies: eelswimmer::fmu::exchange::output_dependencies(v.value_reference)
                .map(|knowns| dependency_indices(rows, knowns)),
        })
        .collect()
}

impl ModelDescription {
    /// The description of the published FMU: the crate's variable table and GUID.
    pub fn of_fmu() -> Self {
        Self::from_table(table::variables(), table::guid())
    }

    /// The description of any variable table (tests pass modified tables).
    pub fn from_table(rows: &[Variable], guid: &str) -> Self {
        let states = state_indices(rows);
        let variables: Vec<ScalarVariable> = rows
            .iter()
            .map(|row| ScalarVariable {
                derivative: match row.access {
                    table::Access::Derivative { index } => states.get(&index).copied(),
                    _ => None,
                },
                ..ScalarVariable::from_row(row)
            })
            .collect();
        let has_states = !states.is_empty();
        let (start_time, stop_time, step_size) = table::DEFAULT_EXPERIMENT;
        ModelDescription {
            fmi_version: "2.0".to_owned(),
            model_name: table::MODEL_NAME.to_owned(),
            description: table::MODEL_DESCRIPTION.to_owned(),
            guid: guid.to_owned(),
            generation_tool: GENERATION_TOOL.to_owned(),
            variable_naming_convention: "structured".to_owned(),
            number_of_event_indicators: if has_states { 1 } else { 0 },
            model_exchange: has_states.then(|| ModelExchange {
                model_identifier: table::MODEL_IDENTIFIER.to_owned(),
                flags: flags(ME_CAPABILITIES_TRUE, ME_CAPABILITIES_FALSE),
            }),
            co_simulation: CoSimulation {
                model_identifier: table::MODEL_IDENTIFIER.to_owned(),
                flags: flags(CAPABILITIES_TRUE, CAPABILITIES_FALSE),
                max_output_derivative_order: 0,
            },
            units: table::UNITS
                .iter()
                .map(|u| UnitDefinition {
                    name: u.name.to_owned(),
                    kg: u.kg,
                    m: u.m,
                    s: u.s,
                    rad: u.rad,
                })
                .collect(),
            log_categories: table::LOG_CATEGORIES
                .iter()
                .map(|(name, description)| LogCategory {
                    name: name.to_string(),
                    description: description.to_string(),
                })
                .collect(),
            default_experiment: DefaultExperiment {
                start_time,
                stop_time,
                step_size,
            },
            outputs: output_unknowns(rows),
            derivatives: derivative_unknowns(rows),
            initial_unknowns: rules::initial_unknown_indices(&variables),
            variables,
        }
    }

    /// The modelDescription.xml text (UTF-8, deterministic: same data, same bytes).
    pub fn to_xml(&self) -> String {
        writer::write(self)
    }

    /// The variable with a given name.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.name == name)
    }
}

/// The modelDescription.xml of the published FMU.
pub fn model_description_xml() -> String {
    ModelDescription::of_fmu().to_xml()
}

#[cfg(test)]
mod tests;
