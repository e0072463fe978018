//! ModelDescription -> XML, with quick-xml. Element order follows the FMI 2.0
//! schema (fmi2ModelDescription.xsd): CoSimulation, UnitDefinitions, LogCategories,
//! DefaultExperiment, ModelVariables, ModelStructure.
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};

use crate::rules::{causality_str, variability_str};
use crate::{ModelDescription, ScalarVariable, UnitDefinition, Unknown, VarType};

/// quick-xml writes into a Vec<u8>, which cannot fail.
const VEC_WRITE: &str = "writing XML into a Vec<u8> cannot fail";

pub fn write(md: &ModelDescription) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .expect(VEC_WRITE);
    let events = md.number_of_event_indicators.to_string();
    let mut root_attrs = vec![
        ("fmiVersion", md.fmi_version.as_str()),
        ("modelName", md.model_name.as_str()),
        ("guid", md.guid.as_str()),
        ("description", md.description.as_str()),
        ("generationTool", md.generation_tool.as_str()),
        (
            "variableNamingConvention",
            md.variable_naming_convention.as_str(),
        ),
    ];
    if md.number_of_event_indicators > 0 {
        root_attrs.push(("numberOfEventIndicators", events.as_str()));
    }
    let root = BytesStart::new("fmiModelDescription").with_attributes(root_attrs);
    w.write_event(Event::Start(root)).expect(VEC_WRITE);
    model_exchange(&mut w, md);
    co_simulation(&mut w, md);
    unit_definitions(&mut w, &md.units);
    log_categories(&mut w, md);
    default_experiment(&mut w, md);
    model_variables(&mut w, &md.variables);
    model_structure(&mut w, md);
    w.write_event(Event::End(BytesEnd::new("fmiModelDescription")))
        .expect(VEC_WRITE);
    let mut bytes = w.into_inner();
    bytes.push(b'\n');
    String::from_utf8(bytes).expect("quick-xml writes the UTF-8 it is given")
}

pub(crate) type W = Writer<Vec<u8>>;

pub(crate) fn empty(w: &mut W, name: &str, attrs: &[(&str, String)]) {
    let e = BytesStart::new(name).with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())));
    w.write_event(Event::Empty(e)).expect(VEC_WRITE);
}

pub(crate) fn open(w: &mut W, name: &str) {
    w.write_event(Event::Start(BytesStart::new(name)))
        .expect(VEC_WRITE);
}

pub(crate) fn close(w: &mut W, name: &str) {
    w.write_event(Event::End(BytesEnd::new(name)))
        .expect(VEC_WRITE);
}

fn model_exchange(w: &mut W, md: &ModelDescription) {
    let Some(me) = &md.model_exchange else {
        return;
    };
    let mut attrs = vec![("modelIdentifier", me.model_identifier.clone())];
    attrs.extend(me.flags.iter().map(|(k, v)| (k.as_str(), v.to_string())));
    empty(w, "ModelExchange", &attrs);
}

fn co_simulation(w: &mut W, md: &ModelDescription) {
    let cs = &md.co_simulation;
    let mut attrs = vec![("modelIdentifier", cs.model_identifier.clone())];
    attrs.extend(cs.flags.iter().map(|(k, v)| (k.as_str(), v.to_string())));
    attrs.push((
        "maxOutputDerivativeOrder",
        cs.max_output_derivative_order.to_string(),
    ));
    empty(w, "CoSimulation", &attrs);
}

pub(crate) fn unit_definitions(w: &mut W, units: &[UnitDefinition]) {
    open(w, "UnitDefinitions");
    for u in units {
        let start = BytesStart::new("Unit").with_attributes([("name", u.name.as_str())]);
        w.write_event(Event::Start(start)).expect(VEC_WRITE);
        // Only non-zero exponents are written (the schema's default is 0).
        let exps: Vec<(&str, String)> = [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)]
            .into_iter()
            .filter(|(_, e)| *e != 0)
            .map(|(k, e)| (k, e.to_string()))
            .collect();
        empty(w, "BaseUnit", &exps);
        close(w, "Unit");
    }
    close(w, "UnitDefinitions");
}

pub(crate) fn log_categories(w: &mut W, md: &ModelDescription) {
    open(w, "LogCategories");
    for c in &md.log_categories {
        empty(
            w,
            "Category",
            &[
                ("name", c.name.clone()),
                ("description", c.description.clone()),
            ],
        );
    }
    close(w, "LogCategories");
}

pub(crate) fn default_experiment(w: &mut W, md: &ModelDescription) {
    let d = &md.default_experiment;
    empty(
        w,
        "DefaultExperiment",
        &[
            ("startTime", real(d.start_time)),
            ("stopTime", real(d.stop_time)),
            ("stepSize", real(d.step_size)),
        ],
    );
}

fn model_variables(w: &mut W, vars: &[ScalarVariable]) {
    open(w, "ModelVariables");
    for (i, v) in vars.iter().enumerate() {
        w.write_event(Event::Comment(quick_xml::events::BytesText::new(&format!(
            " index {} ",
            i + 1
        ))))
        .expect(VEC_WRITE);
        let mut attrs = vec![
            ("name", v.name.clone()),
            ("valueReference", v.value_reference.to_string()),
            ("description", v.description.clone()),
            ("causality", causality_str(v.causality).to_owned()),
            ("variability", variability_str(v.variability).to_owned()),
        ];
        if let Some(initial) = v.initial {
            attrs.push(("initial", initial.as_str().to_owned()));
        }
        let start = BytesStart::new("ScalarVariable")
            .with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())));
        w.write_event(Event::Start(start)).expect(VEC_WRITE);
        empty(w, type_element(v.var_type), &type_attributes(v));
        close(w, "ScalarVariable");
    }
    close(w, "ModelVariables");
}

pub(crate) fn type_element(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

/// The attributes of `<Real>`, `<Integer>`, `<Boolean>` or `<String>`, in
/// schema order. `unit` exists only on Real in FMI 2.0; Boolean and String
/// have neither unit nor bounds.
fn type_attributes(v: &ScalarVariable) -> Vec<(&'static str, String)> {
    let value = |x: f64| value_text(v.var_type, x);
    let mut attrs = Vec::new();
    if v.var_type == VarType::Real
        && let Some(unit) = &v.unit
    {
        attrs.push(("unit", unit.clone()));
    }
    attrs.extend(v.derivative.map(|i| ("derivative", i.to_string())));
    if !matches!(v.var_type, VarType::Boolean | VarType::String) {
        attrs.extend(v.min.map(|x| ("min", value(x))));
        attrs.extend(v.max.map(|x| ("max", value(x))));
    }
    attrs.extend(v.start.map(|x| ("start", value(x))));
    attrs.extend(v.start_text.clone().map(|t| ("start", t)));
    attrs
}

/// A number as the XML writes it (a String variable has no number).
pub(crate) fn value_text(t: VarType, x: f64) -> String {
    match t {
        VarType::Real | VarType::String => real(x),
        VarType::Integer => format!("{}", x as i64),
        VarType::Boolean => (x != 0.0).to_string(),
    }
}

/// Shortest text that parses back to the same f64; exponent form for very small or
/// large magnitudes so that 1e-9 does not become 0.000000001.
pub fn real(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && !(1e-3..1e7).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

fn model_structure(w: &mut W, md: &ModelDescription) {
    open(w, "ModelStructure");
    dependent_unknowns(w, "Outputs", &md.outputs);
    dependent_unknowns(w, "Derivatives", &md.derivatives);
    unknowns(w, "InitialUnknowns", &md.initial_unknowns);
    close(w, "ModelStructure");
}

fn unknowns(w: &mut W, list: &str, indices: &[usize]) {
    if indices.is_empty() {
        return;
    }
    open(w, list);
    for i in indices {
        empty(w, "Unknown", &[("index", i.to_string())]);
    }
    close(w, list);
}

fn dependent_unknowns(w: &mut W, list: &str, unknowns: &[Unknown]) {
    if unknowns.is_empty() {
        return;
    }
    open(w, list);
    for u in unknowns {
        let mut attrs = vec![("index", u.index.to_string())];
        if let Some(deps) = &u.dependencies {
            let text: Vec<String> = deps.iter().map(usize::to_string).collect();
            attrs.push(("dependencies", text.join(" ")));
        }
        empty(w, "Unknown", &attrs);
    }
    close(w, list);
}
