//! The FMI 3.0 modelDescription.xml, from the same data as the FMI 2.0 one
//! ([`ModelDescription::of_fmu`]) plus the array variables of
//! `eelswimmer::fmu::arrays`. Element order follows fmi3ModelDescription.xsd:
//! CoSimulation, UnitDefinitions, LogCategories, DefaultExperiment,
//! ModelVariables, ModelStructure.
//!
//! What differs from FMI 2.0: `instantiationToken` instead of `guid` (the same
//! value: it names the same binary and the same table); one element per type
//! (`<Float64>`, `<Int32>`, `<Boolean>`) holding the attributes that FMI 2.0
//! split between `<ScalarVariable>` and its type element; each array variable
//! with its `<Dimension>` in place of its element rows (which FMI 2.0 keeps as
//! scalars: an FMI 3 name `torque.bending[1]` beside the array
//! `torque.bending` would name one value twice); the independent variable
//! `time` (value reference 0) that FMI 3 requires; the ModelExchange and
//! CoSimulation flags of FMI 3; `derivative` naming the state's value
//! reference (FMI 2: its index); the event indicator as a variable of its
//! own (`event.cycle_sample`, FMI 3 names event indicators by value reference;
//! FMI 2 only counts them); the model structure by value reference
//! (`<Output>`, `<ContinuousStateDerivative>` with the same dependencies as FMI
//! 2's `<Derivatives>`, `<InitialUnknown>`, `<EventIndicator>`).
//!
//! Units reach the variables through `<TypeDefinitions>`: one `<Float64Type>`
//! per unit, named after it, and `declaredType` on each variable. The standard
//! allows `unit` on `<Float64>` directly too, but fmi-sim's reader (crate
//! fmi-schema 0.8, strict about attributes) refuses it there, while every
//! reader knows declared types. For the same reason the states carry no
//! `nominal` attribute (fmi-schema 0.8 refuses it: "unknown field nominal in
//! element FmiFloat64"); fmi3GetNominalsOfContinuousStates answers them.
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesStart, Event};

use eelswimmer::fmu::arrays::{self, ArrayVariable};
use eelswimmer::fmu::exchange;
use eelswimmer::fmu::variables as table;

use crate::rules::{causality_str, variability_str};
use crate::writer::{
    W, close, default_experiment, empty, log_categories, open, real, unit_definitions,
};
use crate::{ModelDescription, ScalarVariable, VarType, rules};

const VEC_WRITE: &str = "writing XML into a Vec<u8> cannot fail";

/// The `<CoSimulation>` flags of FMI 3.0 that we claim true; every other
/// boolean flag of the schema is written false.
pub const CAPABILITIES_TRUE_3: &[&str] = &[
    "canHandleVariableCommunicationStepSize",
    "canGetAndSetFMUState",
    "canSerializeFMUState",
];
/// The `<ModelExchange>` flags of FMI 3.0 that we claim true (the state
/// needs fmi3CompletedIntegratorStep: heading and roll are unwrapped there).
pub const ME_CAPABILITIES_TRUE_3: &[&str] = &[
    "needsCompletedIntegratorStep",
    "canGetAndSetFMUState",
    "canSerializeFMUState",
    "providesDirectionalDerivatives",
];
/// The remaining boolean ModelExchange flags of the FMI 3.0 schema.
pub const ME_CAPABILITIES_FALSE_3: &[&str] = &[
    "needsExecutionTool",
    "canBeInstantiatedOnlyOncePerProcess",
    "providesAdjointDerivatives",
    "providesPerElementDependencies",
    "providesEvaluateDiscreteStates",
];

/// The remaining boolean CoSimulation flags of the FMI 3.0 schema.
pub const CAPABILITIES_FALSE_3: &[&str] = &[
    "needsExecutionTool",
    "canBeInstantiatedOnlyOncePerProcess",
    "providesDirectionalDerivatives",
    "providesAdjointDerivatives",
    "providesPerElementDependencies",
    "providesIntermediateUpdate",
    "mightReturnEarlyFromDoStep",
    "canReturnEarlyAfterIntermediateUpdate",
    "hasEventMode",
    "providesEvaluateDiscreteStates",
];

/// A variable of the FMI 3 description: a scalar, or an array of `dimension`
/// elements (its other attributes are those of its elements).
#[derive(Clone, Debug, PartialEq)]
pub struct Variable3 {
    pub variable: ScalarVariable,
    pub dimension: Option<usize>,
}

/// The FMI 3 variables: the table's rows in order (the Model Exchange states
/// and derivatives included), each array in place of its first element and its
/// other elements left out.
pub fn variables3(md: &ModelDescription) -> Vec<Variable3> {
    let mut out = Vec::with_capacity(md.variables.len());
    for v in &md.variables {
        match array_of(v.value_reference) {
            None => out.push(Variable3 {
                variable: v.clone(),
                dimension: None,
            }),
            Some(a) if a.element_references[0] == v.value_reference => out.push(Variable3 {
                variable: ScalarVariable {
                    name: a.name.to_owned(),
                    value_reference: a.value_reference,
                    description: a.description.to_owned(),
                    ..v.clone()
                },
                dimension: Some(a.elements.len()),
            }),
            Some(_) => {}
        }
    }
    out
}

fn array_of(element_reference: u32) -> Option<&'static ArrayVariable> {
    arrays::arrays()
        .iter()
        .find(|a| a.element_references.contains(&element_reference))
}

/// The FMI 3.0 modelDescription.xml of the published FMU.
pub fn model_description3_xml() -> String {
    write3(&ModelDescription::of_fmu())
}

/// The FMI 3.0 text for `md` (deterministic: same data, same bytes).
pub fn write3(md: &ModelDescription) -> String {
    let vars = variables3(md);
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .expect(VEC_WRITE);
    let root = BytesStart::new("fmiModelDescription").with_attributes([
        ("fmiVersion", "3.0"),
        ("modelName", md.model_name.as_str()),
        ("instantiationToken", md.guid.as_str()),
        ("description", md.description.as_str()),
        ("generationTool", md.generation_tool.as_str()),
        (
            "variableNamingConvention",
            md.variable_naming_convention.as_str(),
        ),
    ]);
    w.write_event(Event::Start(root)).expect(VEC_WRITE);
    if md.model_exchange.is_some() {
        model_exchange(&mut w);
    }
    co_simulation(&mut w);
    unit_definitions(&mut w, &md.units);
    type_definitions(&mut w, &vars);
    log_categories(&mut w, md);
    default_experiment(&mut w, md);
    model_variables(&mut w, md, &vars);
    model_structure(&mut w, md, &vars);
    close(&mut w, "fmiModelDescription");
    let mut bytes = w.into_inner();
    bytes.push(b'\n');
    String::from_utf8(bytes).expect("quick-xml writes the UTF-8 it is given")
}

fn model_exchange(w: &mut W) {
    let mut attrs = vec![("modelIdentifier", table::MODEL_IDENTIFIER.to_owned())];
    attrs.extend(
        ME_CAPABILITIES_TRUE_3
            .iter()
            .map(|f| (*f, "true".to_owned())),
    );
    attrs.extend(
        ME_CAPABILITIES_FALSE_3
            .iter()
            .map(|f| (*f, "false".to_owned())),
    );
    empty(w, "ModelExchange", &attrs);
}

fn co_simulation(w: &mut W) {
    let mut attrs = vec![("modelIdentifier", table::MODEL_IDENTIFIER.to_owned())];
    attrs.extend(CAPABILITIES_TRUE_3.iter().map(|f| (*f, "true".to_owned())));
    attrs.extend(
        CAPABILITIES_FALSE_3
            .iter()
            .map(|f| (*f, "false".to_owned())),
    );
    attrs.push(("maxOutputDerivativeOrder", "0".to_owned()));
    empty(w, "CoSimulation", &attrs);
}

/// The units of the Float64 variables, each once, in order of first use.
fn float_units(vars: &[Variable3]) -> Vec<&str> {
    let mut units: Vec<&str> = Vec::new();
    for v in vars.iter().map(|v| &v.variable) {
        if v.var_type == VarType::Real
            && let Some(unit) = v.unit.as_deref()
            && !units.contains(&unit)
        {
            units.push(unit);
        }
    }
    units
}

fn type_definitions(w: &mut W, vars: &[Variable3]) {
    open(w, "TypeDefinitions");
    for unit in ["s"]
        .into_iter()
        .chain(float_units(vars))
        .collect::<std::collections::BTreeSet<_>>()
    {
        empty(
            w,
            "Float64Type",
            &[("name", unit.to_owned()), ("unit", unit.to_owned())],
        );
    }
    close(w, "TypeDefinitions");
}

/// The FMI 3 element of a type.
pub fn type_element3(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

fn model_variables(w: &mut W, md: &ModelDescription, vars: &[Variable3]) {
    open(w, "ModelVariables");
    empty(
        w,
        "Float64",
        &[
            ("name", "time".to_owned()),
            ("valueReference", arrays::TIME_VALUE_REFERENCE.to_string()),
            ("description", "Simulation time".to_owned()),
            ("causality", "independent".to_owned()),
            ("variability", "continuous".to_owned()),
            ("declaredType", "s".to_owned()),
        ],
    );
    for v in vars {
        let attrs = attributes(md, &v.variable);
        let element = type_element3(v.variable.var_type);
        match v.dimension {
            // FMI 3.0 gives a String's start as child elements <Start value=".."/>.
            None if v.variable.var_type == VarType::String => {
                let start = BytesStart::new(element)
                    .with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())));
                w.write_event(Event::Start(start)).expect(VEC_WRITE);
                if let Some(text) = &v.variable.start_text {
                    empty(w, "Start", &[("value", text.clone())]);
                }
                close(w, element);
            }
            None => empty(w, element, &attrs),
            Some(n) => {
                let attrs = with_array_start(attrs, v.variable.value_reference);
                let start = BytesStart::new(element)
                    .with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())));
                w.write_event(Event::Start(start)).expect(VEC_WRITE);
                empty(w, "Dimension", &[("start", n.to_string())]);
                close(w, element);
            }
        }
    }
    if md.model_exchange.is_some() {
        empty(
            w,
            "Float64",
            &[
                ("name", arrays::EVENT_INDICATOR_NAME.to_owned()),
                (
                    "valueReference",
                    arrays::EVENT_INDICATOR_VALUE_REFERENCE.to_string(),
                ),
                (
                    "description",
                    arrays::EVENT_INDICATOR_DESCRIPTION.to_owned(),
                ),
                ("causality", "local".to_owned()),
                ("variability", "continuous".to_owned()),
            ],
        );
    }
    close(w, "ModelVariables");
}

/// An array's `start` holds every element's start value, in element order (FMI 3.0
/// section 2.4.7.5: an array's start values are listed in row-major order), where a
/// scalar's holds one; arrays without a start (outputs) are left as they are.
fn with_array_start(
    mut attrs: Vec<(&'static str, String)>,
    value_reference: u32,
) -> Vec<(&'static str, String)> {
    let array = arrays::find(value_reference).expect("a Dimension belongs to an array variable");
    if let Some((_, start)) = attrs.iter_mut().find(|(k, _)| *k == "start") {
        let values: Vec<String> = array
            .elements
            .iter()
            .map(|e| {
                real(table::start_value(e).expect("the elements of an array with a start have one"))
            })
            .collect();
        *start = values.join(" ");
    }
    attrs
}

/// The value reference of the row with 1-based index `index` of `md`.
fn value_reference_at(md: &ModelDescription, index: usize) -> u32 {
    md.variables[index - 1].value_reference
}

/// Common attributes, then the type's, in schema order. Only floats have a
/// unit (through their declared type); Boolean has no bounds.
fn attributes(md: &ModelDescription, v: &ScalarVariable) -> Vec<(&'static str, String)> {
    let mut attrs = vec![
        ("name", v.name.clone()),
        ("valueReference", v.value_reference.to_string()),
        ("description", v.description.clone()),
        ("causality", causality_str(v.causality).to_owned()),
        ("variability", variability_str(v.variability).to_owned()),
    ];
    if v.var_type == VarType::Real
        && let Some(unit) = &v.unit
    {
        attrs.push(("declaredType", unit.clone()));
    }
    if let Some(initial) = v.initial {
        attrs.push(("initial", initial.as_str().to_owned()));
    }
    let value = |x: f64| crate::writer::value_text(v.var_type, x);
    if !matches!(v.var_type, VarType::Boolean | VarType::String) {
        attrs.extend(v.min.map(|x| ("min", value(x))));
        attrs.extend(v.max.map(|x| ("max", value(x))));
    }
    attrs.extend(v.start.map(|x| ("start", value(x))));
    attrs.extend(
        v.derivative
            .map(|i| ("derivative", value_reference_at(md, i).to_string())),
    );
    attrs
}

/// The model structure by value reference: outputs, the state derivatives
/// with the dependencies of the FMI 2 description (`fmu::exchange`, as value
/// references), initial unknowns (the FMI 2 rules applied to the FMI 3 list:
/// outputs, states and derivatives) and the event indicator.
fn model_structure(w: &mut W, md: &ModelDescription, vars: &[Variable3]) {
    let scalars: Vec<ScalarVariable> = vars.iter().map(|v| v.variable.clone()).collect();
    open(w, "ModelStructure");
    for i in rules::output_indices(&scalars) {
        let vr = scalars[i - 1].value_reference;
        let mut attrs = vec![("valueReference", vr.to_string())];
        if let Some(deps) = output_dependencies(vr) {
            let refs: Vec<String> = deps.iter().map(u32::to_string).collect();
            attrs.push(("dependencies", refs.join(" ")));
        }
        empty(w, "Output", &attrs);
    }
    for d in &md.derivatives {
        let mut attrs = vec![(
            "valueReference",
            value_reference_at(md, d.index).to_string(),
        )];
        if let Some(deps) = &d.dependencies {
            let knowns = fmi3_knowns(deps.iter().map(|&i| value_reference_at(md, i)));
            let refs: Vec<String> = knowns.iter().map(u32::to_string).collect();
            attrs.push(("dependencies", refs.join(" ")));
        }
        empty(w, "ContinuousStateDerivative", &attrs);
    }
    for i in rules::initial_unknown_indices(&scalars) {
        let vr = scalars[i - 1].value_reference;
        let deps = initial_dependencies(vr)
            .unwrap_or_else(|| panic!("initial unknown {vr} has no declared dependencies"));
        let refs: Vec<String> = deps.iter().map(u32::to_string).collect();
        empty(
            w,
            "InitialUnknown",
            &[
                ("valueReference", vr.to_string()),
                ("dependencies", refs.join(" ")),
            ],
        );
    }
    if md.model_exchange.is_some() {
        let vr = arrays::EVENT_INDICATOR_VALUE_REFERENCE.to_string();
        empty(w, "EventIndicator", &[("valueReference", vr)]);
    }
    close(w, "ModelStructure");
}

/// An FMI 3 output's dependencies, by value reference: the union of its
/// elements' (for an array) as the FMI 2 description declares them, each known
/// that is an array's element named by its array.
fn output_dependencies(vr: u32) -> Option<Vec<u32>> {
    over_elements(vr, exchange::output_dependencies)
}

/// An FMI 3 initial unknown's dependencies on inputs and parameters
/// (`fmu::exchange::initial_dependencies`), an array's the union of its
/// elements', array elements named by their array.
fn initial_dependencies(vr: u32) -> Option<Vec<u32>> {
    over_elements(vr, exchange::initial_dependencies)
}

/// `of` for the FMI 3 variable `vr`: for an array the union over its elements
/// (FMI 2 value references), translated to FMI 3 knowns.
fn over_elements(vr: u32, of: fn(u32) -> Option<Vec<u32>>) -> Option<Vec<u32>> {
    let elements = match arrays::find(vr) {
        Some(a) => a.element_references.clone(),
        None => vec![vr],
    };
    let mut knowns = Vec::new();
    for e in elements {
        knowns.extend(of(e)?);
    }
    Some(fmi3_knowns(knowns))
}

/// FMI 2 knowns (value references) as FMI 3 names them: an array's element by
/// its array (FMI 3 has no variable for the element), each once, in order.
fn fmi3_knowns(fmi2: impl IntoIterator<Item = u32>) -> Vec<u32> {
    let set: std::collections::BTreeSet<u32> = fmi2
        .into_iter()
        .map(|k| array_of(k).map_or(k, |a| a.value_reference))
        .collect();
    set.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Causality;
    use eelswimmer::fmu::exchange;

    fn fmi3() -> (ModelDescription, Vec<Variable3>) {
        let md = ModelDescription::of_fmu();
        let vars = variables3(&md);
        (md, vars)
    }

    #[test]
    fn arrays_replace_their_elements_and_every_other_row_stays() {
        let (md, vars) = fmi3();
        let arrays: Vec<_> = vars.iter().filter(|v| v.dimension.is_some()).collect();
        let names: Vec<_> = arrays.iter().map(|v| v.variable.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "gait.curvature",
                "torque.bending",
                "torque.pitch_bending",
                "torque.torsion"
            ]
        );
        assert_eq!(arrays[0].dimension, Some(8));
        assert!(arrays[1..].iter().all(|a| a.dimension == Some(9)));
        let locals = |list: &mut dyn Iterator<Item = &ScalarVariable>| {
            list.filter(|v| v.causality == Causality::Local).count()
        };
        let table_locals = locals(&mut md.variables.iter());
        assert_eq!(table_locals, 2 * exchange::STATES, "states and derivatives");
        assert_eq!(locals(&mut vars.iter().map(|v| &v.variable)), table_locals);
        assert_eq!(vars.len(), md.variables.len() - 8 - 3 * 9 + 4);
        assert!(
            !vars
                .iter()
                .any(|v| v.variable.name.starts_with("torque.bending["))
        );
        for name in ["head.x", "body.length", "gait.curvature_amplitude"] {
            let row = vars.iter().find(|v| v.variable.name == name);
            let expected = md.variable(name).expect("a row of the table");
            assert_eq!(row.map(|v| &v.variable), Some(expected), "{name}");
        }
    }

    #[test]
    fn the_xml_declares_fmi3_and_is_reproducible() {
        let xml = model_description3_xml();
        assert_eq!(xml, model_description3_xml());
        assert!(xml.contains(r#"fmiVersion="3.0""#));
        assert!(xml.contains(&format!(r#"instantiationToken="{}""#, table::guid())));
        assert!(!xml.contains("guid="));
        assert!(!xml.contains("<ScalarVariable"));
        assert!(xml.contains(r#"<Dimension start="9"/>"#));
        assert!(xml.contains(r#"name="time" valueReference="0""#));
        assert!(xml.contains(r#"canGetAndSetFMUState="true""#));
        assert!(xml.contains(r#"<Output valueReference="500" dependencies="#));
        assert!(xml.contains(r#"<InitialUnknown valueReference="502" dependencies=""#));
        // An input array starts with every element's start value.
        assert!(xml.contains(r#"name="gait.curvature" valueReference="503""#));
        assert!(
            xml.contains(r#"start="0 0 0 0 0 0 0 0""#),
            "the eight starts"
        );
        assert!(xml.contains(r#"<ModelExchange modelIdentifier="EelSwimmer""#));
        assert!(xml.contains(r#"<EventIndicator valueReference="600"/>"#));
    }

    /// Every state derivative names its state by value reference, in state
    /// order, and carries FMI 2's dependencies translated to value references.
    #[test]
    fn derivatives_name_their_states_and_keep_the_fmi2_dependencies() {
        let xml = model_description3_xml();
        let md = ModelDescription::of_fmu();
        for i in 0..exchange::STATES {
            let (state, derivative) = (
                exchange::FIRST_STATE + i as u32,
                exchange::FIRST_DERIVATIVE + i as u32,
            );
            let needle = format!(r#"valueReference="{derivative}""#);
            let line = xml
                .lines()
                .find(|l| l.contains("<Float64") && l.contains(&needle))
                .expect("a derivative variable");
            assert!(line.contains(&format!(r#"derivative="{state}""#)), "{line}");
            let deps = fmi3_knowns(exchange::derivative_dependencies(i));
            assert!(
                deps.iter().all(|&k| array_of(k).is_none()),
                "no array element"
            );
            let text: Vec<String> = deps.iter().map(u32::to_string).collect();
            let structure = format!(
                r#"<ContinuousStateDerivative valueReference="{derivative}" dependencies="{}"/>"#,
                text.join(" ")
            );
            assert!(xml.contains(&structure), "{structure}");
        }
        assert_eq!(
            xml.matches("<ContinuousStateDerivative").count(),
            md.derivatives.len()
        );
        // In state order: the order of these elements is the state vector's.
        let order: Vec<String> = xml
            .lines()
            .filter(|l| l.contains("<ContinuousStateDerivative"))
            .filter_map(|l| l.split('"').nth(1).map(str::to_owned))
            .collect();
        let expected: Vec<String> = (0..exchange::STATES)
            .map(|i| (exchange::FIRST_DERIVATIVE + i as u32).to_string())
            .collect();
        assert_eq!(order, expected);
    }

    /// Every `<Output>` carries FMI 2's dependencies by value reference, an
    /// array's the union of its elements', an array element named by its array.
    #[test]
    fn outputs_carry_their_dependencies_by_value_reference() {
        let xml = model_description3_xml();
        let head_x = table::variables()
            .iter()
            .find(|v| v.name == "head.x")
            .expect("head.x")
            .value_reference;
        let deps = exchange::output_dependencies(head_x).expect("an output");
        let text: Vec<String> = deps.iter().map(u32::to_string).collect();
        let expected = format!(
            r#"<Output valueReference="{head_x}" dependencies="{}"/>"#,
            text.join(" ")
        );
        assert!(xml.contains(&expected), "{expected}");
        let count = table::variables()
            .iter()
            .find(|v| v.name == "cycle.count")
            .expect("cycle.count")
            .value_reference;
        assert!(xml.contains(&format!(
            r#"<Output valueReference="{count}" dependencies=""/>"#
        )));
        let torques = output_dependencies(500).expect("torque.bending");
        assert!(!torques.is_empty());
        assert!(torques.iter().all(|&k| array_of(k).is_none() || k >= 500));
        assert_eq!(
            xml.matches("<Output ").count(),
            xml.matches("<Output valueReference=").count()
        );
    }
}
