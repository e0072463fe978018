use super::*;
use eelswimmer::fmu::variables::{guid, guid_of, start_text, start_value, variables};

fn packaged() -> ModelDescription {
    parse(&model_description_xml()).expect("our own XML parses")
}

#[test]
fn table_to_xml_to_parsed_round_trips_exactly() {
    assert_eq!(packaged(), ModelDescription::of_fmu());
}

#[test]
fn parsed_variables_equal_the_table_row_by_row() {
    let md = packaged();
    assert_eq!(md.variables.len(), variables().len());
    for (row, v) in variables().iter().zip(&md.variables) {
        assert_eq!(v.name, row.name);
        assert_eq!(v.value_reference, row.value_reference, "{}", row.name);
        assert_eq!(v.var_type, row.var_type, "{}", row.name);
        assert_eq!(v.causality, row.causality, "{}", row.name);
        assert_eq!(v.variability, row.variability, "{}", row.name);
        assert_eq!(
            v.unit.as_deref(),
            row.unit.filter(|_| row.var_type == VarType::Real)
        );
        assert_eq!(v.description, row.description);
        let bounded = !matches!(row.var_type, VarType::Boolean | VarType::String);
        assert_eq!(v.min, row.min.filter(|_| bounded), "{}", row.name);
        assert_eq!(v.max, row.max.filter(|_| bounded), "{}", row.name);
        match row.causality {
            Causality::Output | Causality::Local => assert_eq!(v.start, None, "{}", row.name),
            _ if row.var_type == VarType::String => {
                assert_eq!(v.start, None, "{}", row.name);
                assert_eq!(v.start_text, start_text(row), "{}", row.name);
                assert!(v.start_text.is_some(), "{}", row.name);
            }
            _ => {
                let start = start_value(row).expect("parameters and inputs have a start");
                assert_eq!(
                    v.start.map(f64::to_bits),
                    Some(start.to_bits()),
                    "{}",
                    row.name
                );
            }
        }
    }
    assert_eq!(md.guid, guid());
}

#[test]
fn initial_follows_the_standard_for_each_causality() {
    for v in packaged().variables {
        match v.causality {
            Causality::Parameter => {
                assert_eq!(v.initial, Some(Initial::Exact), "{}", v.name);
                let has_start = match v.var_type {
                    VarType::String => v.start_text.is_some(),
                    _ => v.start.is_some(),
                };
                assert!(has_start, "{}", v.name);
            }
            Causality::Input => {
                assert_eq!(v.initial, None, "{}", v.name);
                assert!(v.start.is_some(), "{}", v.name);
            }
            Causality::Output | Causality::Local => {
                assert_eq!(v.initial, Some(Initial::Calculated), "{}", v.name);
                assert_eq!(v.start, None, "{}", v.name);
            }
        }
    }
}

#[test]
fn every_output_is_listed_in_outputs_and_initial_unknowns_in_index_order() {
    let md = packaged();
    let outputs: Vec<usize> = (1..=md.variables.len())
        .filter(|&i| md.variables[i - 1].causality == Causality::Output)
        .collect();
    // 30 planar outputs and the 29 of the 3-D model (docs/model.md §3-D 10).
    assert_eq!(outputs.len(), 59);
    let listed: Vec<usize> = md.outputs.iter().map(|u| u.index).collect();
    assert_eq!(listed, outputs);
    let locals: Vec<usize> = (1..=md.variables.len())
        .filter(|&i| md.variables[i - 1].causality == Causality::Local)
        .collect();
    let mut initial_unknowns = [outputs, locals].concat();
    initial_unknowns.sort_unstable();
    assert_eq!(md.initial_unknowns, initial_unknowns);
}

#[test]
fn model_exchange_declares_every_state_its_derivative_and_one_event_indicator() {
    let md = packaged();
    let me = md.model_exchange.as_ref().expect("<ModelExchange>");
    assert_eq!(me.model_identifier, md.co_simulation.model_identifier);
    let claimed: Vec<&str> = me
        .flags
        .iter()
        .filter(|(_, on)| **on)
        .map(|(k, _)| k.as_str())
        .collect();
    let mut expected = ME_CAPABILITIES_TRUE.to_vec();
    expected.sort();
    assert_eq!(claimed, expected);
    assert_eq!(md.number_of_event_indicators, 1);
    let n = eelswimmer::fmu::exchange::STATES;
    assert_eq!(md.derivatives.len(), n);
    for (k, d) in md.derivatives.iter().enumerate() {
        let der = &md.variables[d.index - 1];
        let state = &md.variables[der.derivative.expect("a derivative attribute") - 1];
        assert_eq!(der.name, format!("der({})", state.name));
        assert_eq!(state.value_reference, 300 + k as u32);
        assert_eq!(der.value_reference, 400 + k as u32);
        assert_knowns_are_states_or_inputs(&md, d, &der.name);
    }
}

/// The unknown's dependencies are declared, sorted, unique, and each a
/// continuous state or an input (the knowns of FMI 2.0 section 2.2.8).
fn assert_knowns_are_states_or_inputs(md: &ModelDescription, u: &Unknown, name: &str) {
    let deps = u.dependencies.as_ref().expect("dependencies declared");
    assert!(
        deps.windows(2).all(|w| w[0] < w[1]),
        "{name}: sorted, unique"
    );
    for &i in deps {
        let known = &md.variables[i - 1];
        let is_state = md
            .derivatives
            .iter()
            .any(|d| md.variables[d.index - 1].derivative == Some(i));
        assert!(
            is_state || known.causality == Causality::Input,
            "{name} depends on {}",
            known.name
        );
    }
}

#[test]
fn every_output_declares_its_dependencies_and_the_discrete_ones_none() {
    let md = packaged();
    for u in &md.outputs {
        let v = &md.variables[u.index - 1];
        assert_knowns_are_states_or_inputs(&md, u, &v.name);
        let deps = u.dependencies.as_ref().expect("declared");
        assert_eq!(
            deps.is_empty(),
            v.variability == Variability::Discrete,
            "{}: {deps:?}",
            v.name
        );
    }
    let xml = md.to_xml();
    assert!(
        xml.contains(r#"dependencies="""#),
        "the cycle metrics' empty lists"
    );
}

#[test]
fn capability_flags_are_exactly_the_declared_ones() {
    let cs = packaged().co_simulation;
    assert_eq!(cs.model_identifier, "EelSwimmer");
    let claimed: Vec<&str> = cs
        .flags
        .iter()
        .filter(|(_, on)| **on)
        .map(|(k, _)| k.as_str())
        .collect();
    let mut expected = CAPABILITIES_TRUE.to_vec();
    expected.sort();
    assert_eq!(claimed, expected);
    assert_eq!(
        cs.flags.len(),
        CAPABILITIES_TRUE.len() + CAPABILITIES_FALSE.len()
    );
}

#[test]
fn header_defaults_and_units_are_declared() {
    let md = packaged();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.variable_naming_convention, "structured");
    assert_eq!(
        md.default_experiment,
        DefaultExperiment {
            start_time: 0.0,
            stop_time: 20.0,
            step_size: 0.01
        }
    );
    let watt = md.units.iter().find(|u| u.name == "W").unwrap();
    assert_eq!((watt.kg, watt.m, watt.s, watt.rad), (1, 2, -3, 0));
    for v in &md.variables {
        if let Some(u) = &v.unit {
            assert!(
                md.units.iter().any(|d| &d.name == u),
                "{}: unit {u}",
                v.name
            );
        }
    }
    assert_eq!(
        md.log_categories.len(),
        eelswimmer::fmu::variables::LOG_CATEGORIES.len()
    );
}

#[test]
fn xml_is_reproducible_and_carries_no_timestamp() {
    let a = model_description_xml();
    assert_eq!(a, model_description_xml());
    assert!(!a.contains("generationDateAndTime"));
}

#[test]
fn changing_one_row_changes_the_guid_and_the_xml() {
    let mut rows = variables().to_vec();
    assert_eq!(guid_of(&rows), guid());
    let row = rows
        .iter_mut()
        .find(|v| v.name == "gait.amplitude")
        .unwrap();
    row.max = Some(0.6);
    let changed = guid_of(&rows);
    assert_ne!(changed, guid());
    let md = parse(&ModelDescription::from_table(&rows, &changed).to_xml()).unwrap();
    assert_eq!(md.guid, changed);
    assert_eq!(md.variable("gait.amplitude").unwrap().max, Some(0.6));
}

#[test]
fn real_text_parses_back_to_the_same_bits() {
    for x in [
        0.0,
        1.0,
        -0.5,
        1e-9,
        1e-16,
        5e5,
        1e12,
        1.0 / 0.75,
        0.036,
        1.98,
        -1e6,
    ] {
        let s = writer::real(x);
        assert_eq!(
            s.parse::<f64>().unwrap().to_bits(),
            x.to_bits(),
            "{x} -> {s}"
        );
    }
    assert_eq!(writer::real(1e-9), "1e-9");
    assert_eq!(writer::real(1000.0), "1000");
}

#[test]
fn malformed_value_reference_is_an_error_naming_the_attribute() {
    let xml = model_description_xml().replacen("valueReference=\"1\"", "valueReference=\"x\"", 1);
    let err = parse(&xml).unwrap_err().to_string();
    assert!(
        err.contains("valueReference") && err.contains("\"x\""),
        "{err}"
    );
}

#[test]
fn the_string_parameter_is_written_as_each_version_wants() {
    let xml = model_description_xml();
    let row = xml
        .find(r#"name="body.profile""#)
        .expect("body.profile is declared");
    let element = &xml[row..row + xml[row..].find("</ScalarVariable>").unwrap()];
    assert!(element.contains(r#"<String start=""/>"#), "{element}");
    let xml3 = model_description3_xml();
    let row = xml3
        .find(r#"<String name="body.profile""#)
        .expect("FMI 3 declares it");
    let element = &xml3[row..row + xml3[row..].find("</String>").unwrap()];
    // FMI 3.0 gives a String's start as a child element, never as an attribute.
    assert!(element.contains(r#"<Start value=""/>"#), "{element}");
    assert!(!element.contains(" start="), "{element}");
}
