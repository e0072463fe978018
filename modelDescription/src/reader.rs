//! XML -> ModelDescription, with quick-xml. Reads what [`crate::writer`] writes and
//! any FMI 2.0 co-simulation description of the same shape; an attribute we need
//! that is missing or malformed is an error naming element and attribute.
use std::collections::BTreeMap;
use std::path::Path;

use quick_xml::Reader;
use quick_xml::XmlVersion;
use quick_xml::events::{BytesStart, Event};

use crate::rules::{Initial, parse_causality, parse_variability};
use crate::{
    CoSimulation, DefaultExperiment, LogCategory, ModelDescription, ModelExchange, ScalarVariable,
    UnitDefinition, Unknown, VarType,
};

#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("cannot read {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("malformed XML: {0}")]
    Xml(#[from] quick_xml::Error),
    #[error("malformed attribute: {0}")]
    Attr(#[from] quick_xml::events::attributes::AttrError),
    #[error("<{element}>: attribute {attribute} is missing")]
    Missing {
        element: String,
        attribute: &'static str,
    },
    #[error("<{element}>: attribute {attribute}=\"{value}\" is not valid")]
    Invalid {
        element: String,
        attribute: String,
        value: String,
    },
    #[error("<{0}> outside the element it belongs to")]
    Misplaced(String),
    #[error("no <{0}> element")]
    Absent(&'static str),
}

/// Reads a modelDescription.xml file.
pub fn read_file(path: &Path) -> Result<ModelDescription, ReadError> {
    let text = std::fs::read_to_string(path).map_err(|source| ReadError::Io {
        path: path.display().to_string(),
        source,
    })?;
    parse(&text)
}

/// Parses modelDescription.xml text.
pub fn parse(xml: &str) -> Result<ModelDescription, ReadError> {
    let mut reader = Reader::from_str(xml);
    reader.config_mut().trim_text(true);
    let mut p = Partial::default();
    let mut path: Vec<String> = Vec::new();
    loop {
        match reader.read_event()? {
            Event::Start(e) => {
                p.element(&e, &path)?;
                path.push(name_of(&e));
            }
            Event::Empty(e) => p.element(&e, &path)?,
            Event::End(_) => {
                path.pop();
            }
            Event::Eof => break,
            _ => {}
        }
    }
    p.finish()
}

fn name_of(e: &BytesStart) -> String {
    AsRef::<str>::as_ref(&e.local_name()).to_owned()
}

/// The attributes of one element, unescaped.
struct Attrs {
    element: String,
    map: BTreeMap<String, String>,
}

impl Attrs {
    fn of(e: &BytesStart) -> Result<Self, ReadError> {
        let mut map = BTreeMap::new();
        for a in e.attributes() {
            let a = a?;
            let key = AsRef::<str>::as_ref(&a.key.local_name()).to_owned();
            let value = a.normalized_value(XmlVersion::Implicit1_0)?.into_owned();
            map.insert(key, value);
        }
        Ok(Attrs {
            element: name_of(e),
            map,
        })
    }

    fn get(&self, attribute: &'static str) -> Option<&str> {
        self.map.get(attribute).map(String::as_str)
    }

    fn required(&self, attribute: &'static str) -> Result<&str, ReadError> {
        self.get(attribute).ok_or_else(|| ReadError::Missing {
            element: self.element.clone(),
            attribute,
        })
    }

    fn invalid(&self, attribute: &str, value: &str) -> ReadError {
        ReadError::Invalid {
            element: self.element.clone(),
            attribute: attribute.to_owned(),
            value: value.to_owned(),
        }
    }

    fn parsed<T: std::str::FromStr>(&self, attribute: &'static str) -> Result<T, ReadError> {
        let s = self.required(attribute)?;
        s.parse().map_err(|_| self.invalid(attribute, s))
    }

    fn optional_value(
        &self,
        attribute: &'static str,
        t: VarType,
    ) -> Result<Option<f64>, ReadError> {
        self.get(attribute)
            .map(|s| value_of(t, s).ok_or_else(|| self.invalid(attribute, s)))
            .transpose()
    }

    fn exponent(&self, attribute: &'static str) -> Result<i32, ReadError> {
        match self.get(attribute) {
            None => Ok(0),
            Some(s) => s.parse().map_err(|_| self.invalid(attribute, s)),
        }
    }
}

/// A value of an FMI type as f64 (booleans 0/1; xs:boolean also allows 0/1).
fn value_of(t: VarType, s: &str) -> Option<f64> {
    match t {
        VarType::Real => s.parse::<f64>().ok(),
        VarType::String => None,
        VarType::Integer => s.parse::<i64>().ok().map(|i| i as f64),
        VarType::Boolean => match s {
            "true" | "1" => Some(1.0),
            "false" | "0" => Some(0.0),
            _ => None,
        },
    }
}

fn parse_bool(a: &Attrs, attribute: &str, s: &str) -> Result<bool, ReadError> {
    match s {
        "true" | "1" => Ok(true),
        "false" | "0" => Ok(false),
        _ => Err(a.invalid(attribute, s)),
    }
}

/// What has been read so far.
#[derive(Default)]
struct Partial {
    root: Option<Attrs>,
    model_exchange: Option<ModelExchange>,
    co_simulation: Option<CoSimulation>,
    units: Vec<UnitDefinition>,
    log_categories: Vec<LogCategory>,
    default_experiment: Option<DefaultExperiment>,
    variables: Vec<ScalarVariable>,
    outputs: Vec<Unknown>,
    derivatives: Vec<Unknown>,
    initial_unknowns: Vec<usize>,
}

impl Partial {
    fn element(&mut self, e: &BytesStart, path: &[String]) -> Result<(), ReadError> {
        let a = Attrs::of(e)?;
        let parent = path.last().map(String::as_str).unwrap_or("");
        match a.element.as_str() {
            "fmiModelDescription" => self.root = Some(a),
            "ModelExchange" => self.model_exchange = Some(model_exchange(&a)?),
            "CoSimulation" => self.co_simulation = Some(co_simulation(&a)?),
            "Unit" => self.units.push(UnitDefinition {
                name: a.required("name")?.to_owned(),
                kg: 0,
                m: 0,
                s: 0,
                rad: 0,
            }),
            "BaseUnit" => {
                let u = self
                    .units
                    .last_mut()
                    .filter(|_| parent == "Unit")
                    .ok_or_else(|| ReadError::Misplaced(a.element.clone()))?;
                u.kg = a.exponent("kg")?;
                u.m = a.exponent("m")?;
                u.s = a.exponent("s")?;
                u.rad = a.exponent("rad")?;
            }
            "Category" => self.log_categories.push(LogCategory {
                name: a.required("name")?.to_owned(),
                description: a.get("description").unwrap_or("").to_owned(),
            }),
            "DefaultExperiment" => {
                self.default_experiment = Some(DefaultExperiment {
                    start_time: a.parsed("startTime")?,
                    stop_time: a.parsed("stopTime")?,
                    step_size: a.parsed("stepSize")?,
                })
            }
            "ScalarVariable" => self.variables.push(scalar_variable(&a)?),
            "Real" | "Integer" | "Boolean" | "String" if parent == "ScalarVariable" => {
                let v = self
                    .variables
                    .last_mut()
                    .ok_or_else(|| ReadError::Misplaced(a.element.clone()))?;
                type_attributes(v, &a)?;
            }
            "Unknown" => {
                let index: usize = a.parsed("index")?;
                match parent {
                    "Outputs" => self.outputs.push(Unknown {
                        index,
                        dependencies: dependencies(&a)?,
                    }),
                    "InitialUnknowns" => self.initial_unknowns.push(index),
                    "Derivatives" => self.derivatives.push(Unknown {
                        index,
                        dependencies: dependencies(&a)?,
                    }),
                    _ => {}
                }
            }
            _ => {}
        }
        Ok(())
    }

    fn finish(self) -> Result<ModelDescription, ReadError> {
        let root = self.root.ok_or(ReadError::Absent("fmiModelDescription"))?;
        Ok(ModelDescription {
            fmi_version: root.required("fmiVersion")?.to_owned(),
            model_name: root.required("modelName")?.to_owned(),
            description: root.get("description").unwrap_or("").to_owned(),
            guid: root.required("guid")?.to_owned(),
            generation_tool: root.get("generationTool").unwrap_or("").to_owned(),
            variable_naming_convention: root
                .get("variableNamingConvention")
                .unwrap_or("flat")
                .to_owned(),
            number_of_event_indicators: match root.get("numberOfEventIndicators") {
                None => 0,
                Some(_) => root.parsed("numberOfEventIndicators")?,
            },
            model_exchange: self.model_exchange,
            co_simulation: self
                .co_simulation
                .ok_or(ReadError::Absent("CoSimulation"))?,
            units: self.units,
            log_categories: self.log_categories,
            default_experiment: self
                .default_experiment
                .ok_or(ReadError::Absent("DefaultExperiment"))?,
            variables: self.variables,
            outputs: self.outputs,
            derivatives: self.derivatives,
            initial_unknowns: self.initial_unknowns,
        })
    }
}

/// The `dependencies` attribute: indices separated by white space (absent: None).
fn dependencies(a: &Attrs) -> Result<Option<Vec<usize>>, ReadError> {
    a.get("dependencies")
        .map(|s| {
            s.split_whitespace()
                .map(|t| t.parse().map_err(|_| a.invalid("dependencies", s)))
                .collect()
        })
        .transpose()
}

fn model_exchange(a: &Attrs) -> Result<ModelExchange, ReadError> {
    let mut flags = BTreeMap::new();
    for (k, v) in &a.map {
        if k != "modelIdentifier" {
            flags.insert(k.clone(), parse_bool(a, k, v)?);
        }
    }
    Ok(ModelExchange {
        model_identifier: a.required("modelIdentifier")?.to_owned(),
        flags,
    })
}

fn co_simulation(a: &Attrs) -> Result<CoSimulation, ReadError> {
    let mut flags = BTreeMap::new();
    for (k, v) in &a.map {
        if k == "modelIdentifier" || k == "maxOutputDerivativeOrder" {
            continue;
        }
        flags.insert(k.clone(), parse_bool(a, k, v)?);
    }
    Ok(CoSimulation {
        model_identifier: a.required("modelIdentifier")?.to_owned(),
        flags,
        max_output_derivative_order: match a.get("maxOutputDerivativeOrder") {
            None => 0,
            Some(_) => a.parsed("maxOutputDerivativeOrder")?,
        },
    })
}

fn scalar_variable(a: &Attrs) -> Result<ScalarVariable, ReadError> {
    let causality = a.get("causality").unwrap_or("local");
    let variability = a.get("variability").unwrap_or("continuous");
    let initial = a
        .get("initial")
        .map(|s| Initial::parse(s).ok_or_else(|| a.invalid("initial", s)))
        .transpose()?;
    Ok(ScalarVariable {
        name: a.required("name")?.to_owned(),
        value_reference: a.parsed("valueReference")?,
        // Set by the type element that follows.
        var_type: VarType::Real,
        causality: parse_causality(causality).ok_or_else(|| a.invalid("causality", causality))?,
        variability: parse_variability(variability)
            .ok_or_else(|| a.invalid("variability", variability))?,
        initial,
        description: a.get("description").unwrap_or("").to_owned(),
        start: None,
        start_text: None,
        min: None,
        max: None,
        unit: None,
        derivative: None,
    })
}

fn type_attributes(v: &mut ScalarVariable, a: &Attrs) -> Result<(), ReadError> {
    v.var_type = match a.element.as_str() {
        "Integer" => VarType::Integer,
        "Boolean" => VarType::Boolean,
        "String" => VarType::String,
        _ => VarType::Real,
    };
    if v.var_type == VarType::String {
        v.start_text = a.get("start").map(str::to_owned);
        return Ok(());
    }
    v.start = a.optional_value("start", v.var_type)?;
    v.min = a.optional_value("min", v.var_type)?;
    v.max = a.optional_value("max", v.var_type)?;
    v.unit = a.get("unit").map(str::to_owned);
    v.derivative = a
        .get("derivative")
        .map(|s| s.parse().map_err(|_| a.invalid("derivative", s)))
        .transpose()?;
    Ok(())
}
