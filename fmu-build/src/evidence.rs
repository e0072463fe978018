//! Reference results inside the FMU, in the layout of the FMI layered standard for
//! reference results and related files, FMI-LS-REF (draft `1.0.0-alpha.1`, see
//! docs/evidence.md): `extra/org.fmi-standard.fmi-ls-ref/` holds the manifest
//! `fmi-ls-manifest.xml`, one experiments file (`default.exp`, type
//! `application/x-ma-ls-experiments`) with the default experiment, its stimuli
//! (`default_in.csv`) and its reference outputs (`default_ref.csv`).
//!
//! The references are recorded from the packaged FMU itself, through its C API
//! ([`crate::runner::record`]); [`rerun`] replays an experiment from what an archive
//! holds, which is how the tests check them. CSV files follow the FMI cross-check
//! convention (first column `time`, quoted variable names, one row a time).
use std::collections::BTreeMap;

use eelswimmer::fmu::variables::{self, Causality, DEFAULT_EXPERIMENT, Variable};
use model_description::format_real;
use quick_xml::events::{BytesDecl, Event};
use quick_xml::{Writer, XmlVersion};

use crate::archive::read_entry;
use crate::runner::{LoadedFmu, Recorder, Recording};
use crate::runner3::LoadedFmu3;

/// The folder of FMI-LS-REF in the archive.
pub const LS_REF_DIR: &str = "extra/org.fmi-standard.fmi-ls-ref";
pub const LS_REF_NAME: &str = "org.fmi-standard.fmi-ls-ref";
pub const LS_REF_VERSION: &str = "1.0.0-alpha.1";
/// Fixed by the schema of the manifest.
pub const LS_REF_DESCRIPTION: &str =
    "Layered Standard providing information on related files included in an FMU.";
const LS_NAMESPACE: &str = "http://fmi-standard.org/fmi-ls-manifest";
pub const MANIFEST: &str = "fmi-ls-manifest.xml";
pub const EXPERIMENTS: &str = "default.exp";
/// The experiments type FMI-LS-REF's text names; the format's own draft
/// (MA-HS-Experiments) names the other one, which [`archived_experiments`] reads too.
pub const EXPERIMENTS_TYPE: &str = "application/x-ma-ls-experiments";
pub const EXPERIMENTS_TYPE_MA_HS: &str = "application/x-ma-hs-experiments";
pub const STIMULI: &str = "default_in.csv";
pub const REFERENCES: &str = "default_ref.csv";
/// The documentation the layered standard recommends beside the FMU's own.
pub const DOC_ENTRY: &str = "documentation/fmi-ls-ref.txt";
/// One reference row every this many communication steps: 0.1 s of the default
/// experiment, 201 rows of every output, well under the 1 MB the FMI cross-check
/// allows a reference file, so that one file serves both.
pub const REFERENCE_EVERY: u64 = 10;

/// The archive path of a file of the layered standard's folder.
pub fn entry(file: &str) -> String {
    format!("{LS_REF_DIR}/{file}")
}

/// What the references record: every output of the variable table, in table order
/// (new outputs join by themselves).
pub fn reference_variables() -> Vec<&'static Variable> {
    with_causality(Causality::Output)
}

/// What the stimuli set: every input of the variable table.
pub fn stimulus_variables() -> Vec<&'static Variable> {
    with_causality(Causality::Input)
}

fn with_causality(causality: Causality) -> Vec<&'static Variable> {
    variables::variables()
        .iter()
        .filter(|v| v.causality == causality)
        .collect()
}

/// One `<Experiment>` of an experiments file.
#[derive(Clone, Debug, PartialEq)]
pub struct Experiment {
    pub name: String,
    pub description: String,
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub tolerance: Option<f64>,
    /// Paths relative to the experiments file.
    pub stimuli: Option<String>,
    pub references: Option<String>,
}

/// The DefaultExperiment of modelDescription.xml with the default parameters and
/// inputs; its tolerance is the integrator's own (`solver.rel_tol`), which the FMU
/// uses whatever tolerance an importer passes to fmi2SetupExperiment.
pub fn default_experiment() -> Experiment {
    let (start_time, stop_time, step_size) = DEFAULT_EXPERIMENT;
    Experiment {
        name: "default".to_owned(),
        description: "The DefaultExperiment of modelDescription.xml: default parameters, \
                      inputs held at their start values"
            .to_owned(),
        start_time,
        stop_time,
        step_size,
        tolerance: start_value("solver.rel_tol"),
        stimuli: Some(STIMULI.to_owned()),
        references: Some(REFERENCES.to_owned()),
    }
}

fn start_value(name: &str) -> Option<f64> {
    variables::variables()
        .iter()
        .find(|v| v.name == name)
        .and_then(variables::start_value)
}

/// A time series: named columns after `time`, one row per instant.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub names: Vec<String>,
    /// Each row is the time, then one value per name.
    pub rows: Vec<Vec<f64>>,
}

impl Series {
    /// The values at `t`, linear between rows (a repeated time is a jump: the later
    /// row wins) and held beyond the first and last rows.
    pub fn values_at(&self, t: f64) -> Vec<f64> {
        let after = self.rows.partition_point(|r| r[0] <= t);
        match (after, self.rows.len()) {
            (0, _) => self.rows[0][1..].to_vec(),
            (i, n) if i == n => self.rows[n - 1][1..].to_vec(),
            (i, _) => {
                let (a, b) = (&self.rows[i - 1], &self.rows[i]);
                let w = (t - a[0]) / (b[0] - a[0]);
                (1..a.len()).map(|j| a[j] + w * (b[j] - a[j])).collect()
            }
        }
    }

    /// The column of `name`, if any.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.names.iter().position(|n| n == name)? + 1;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }

    /// CSV text: quoted names, values in their shortest exact decimal form, one
    /// column per scalar (the FMI 2.0 archive's convention).
    pub fn to_csv(&self) -> String {
        self.to_csv_as(Columns::Scalars)
    }

    /// CSV text with the columns laid out as `columns` says.
    pub fn to_csv_as(&self, columns: Columns) -> String {
        let groups = match columns {
            Columns::Scalars => self.names.iter().map(|n| (n.clone(), 1)).collect(),
            Columns::Arrays => array_columns(&self.names),
        };
        let quoted = |name: &str| format!("\"{name}\"");
        let header: Vec<String> = std::iter::once(quoted("time"))
            .chain(groups.iter().map(|(name, _)| quoted(name)))
            .collect();
        let mut text = header.join(",") + "\n";
        for row in &self.rows {
            let mut fields = vec![format_real(row[0])];
            let mut at = 1;
            for (_, width) in &groups {
                let cell: Vec<String> = row[at..at + width]
                    .iter()
                    .map(|&x| format_real(x))
                    .collect();
                fields.push(cell.join(" "));
                at += width;
            }
            text += &(fields.join(",") + "\n");
        }
        text
    }

    /// Reads CSV text written by [`Series::to_csv_as`] or by another tool in the
    /// cross-check convention; a cell of several values separated by spaces (an
    /// array variable, as fmpy writes one) becomes the columns `name[1]`,
    /// `name[2]`, ... of its elements.
    pub fn from_csv(text: &str) -> Result<Series, String> {
        let mut r = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let header = r.headers().map_err(|e| format!("CSV header: {e}"))?.clone();
        if header.get(0) != Some("time") {
            return Err(format!(
                "CSV: the first column is {:?}, not \"time\"",
                header.get(0).unwrap_or("")
            ));
        }
        let mut widths: Option<Vec<usize>> = None;
        let mut rows = Vec::new();
        for (i, record) in r.records().enumerate() {
            let record = record.map_err(|e| format!("CSV row {}: {e}", i + 1))?;
            let cells = record
                .iter()
                .map(|f| {
                    f.split_whitespace()
                        .map(|v| {
                            v.parse::<f64>()
                                .map_err(|e| format!("CSV row {}: {f:?}: {e}", i + 1))
                        })
                        .collect::<Result<Vec<f64>, String>>()
                })
                .collect::<Result<Vec<Vec<f64>>, String>>()?;
            let row_widths: Vec<usize> = cells.iter().map(Vec::len).collect();
            if *widths.get_or_insert_with(|| row_widths.clone()) != row_widths {
                return Err(format!(
                    "CSV row {}: the cells hold {row_widths:?} values, the first row's {:?}",
                    i + 1,
                    widths.unwrap_or_default()
                ));
            }
            rows.push(cells.concat());
        }
        let widths = widths.unwrap_or_else(|| vec![1; header.len()]);
        let names = header
            .iter()
            .zip(&widths)
            .skip(1)
            .flat_map(|(name, &width)| match width {
                1 => vec![name.to_owned()],
                n => (1..=n).map(|k| format!("{name}[{k}]")).collect(),
            })
            .collect();
        Ok(Series { names, rows })
    }
}

/// How a CSV lays out the elements of the FMU's array variables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Columns {
    /// One column per element, `name[k]`: the FMI 2.0 archive, whose model
    /// description declares the elements as scalars.
    Scalars,
    /// One column per array, its elements separated by spaces in each cell:
    /// the FMI 3.0 archive, whose model description declares the arrays
    /// (the layout fmpy reads and writes for an FMI 3 array).
    Arrays,
}

/// The columns of `names` with each run of an array's elements, in order,
/// gathered under the array's name: (column name, values in it).
fn array_columns(names: &[String]) -> Vec<(String, usize)> {
    let mut columns = Vec::new();
    let mut i = 0;
    while i < names.len() {
        let array = eelswimmer::fmu::arrays::arrays().iter().find(|a| {
            let elements = a.elements.iter().map(|v| v.name);
            names.len() >= i + a.elements.len()
                && elements.eq(names[i..i + a.elements.len()].iter().map(String::as_str))
        });
        match array {
            Some(a) => {
                columns.push((a.name.to_owned(), a.elements.len()));
                i += a.elements.len();
            }
            None => {
                columns.push((names[i].clone(), 1));
                i += 1;
            }
        }
    }
    columns
}

/// The stimuli of the default experiment: every input at its start value, at the
/// start and stop times.
pub fn default_stimuli(e: &Experiment) -> Series {
    let inputs = stimulus_variables();
    let values: Vec<f64> = inputs
        .iter()
        .map(|v| variables::start_value(v).expect("inputs have start values"))
        .collect();
    let row = |t: f64| std::iter::once(t).chain(values.iter().copied()).collect();
    Series {
        names: inputs.iter().map(|v| v.name.to_owned()).collect(),
        rows: vec![row(e.start_time), row(e.stop_time)],
    }
}

/// Runs experiment `e` on `fmu` with `stimuli` and records `outputs` at the start
/// and after every `every`-th step.
pub fn run(
    fmu: &dyn Recorder,
    e: &Experiment,
    stimuli: &Series,
    outputs: &[&'static Variable],
    every: u64,
) -> Result<Series, String> {
    let vrs = stimuli
        .names
        .iter()
        .map(|n| input_value_reference(n))
        .collect::<Result<Vec<u32>, String>>()?;
    let inputs = |t: f64| vrs.iter().copied().zip(stimuli.values_at(t)).collect();
    let rows = fmu.record(&Recording {
        start: e.start_time,
        stop: e.stop_time,
        step: e.step_size,
        inputs: &inputs,
        outputs,
        every,
    })?;
    Ok(Series {
        names: outputs.iter().map(|v| v.name.to_owned()).collect(),
        rows,
    })
}

fn input_value_reference(name: &str) -> Result<u32, String> {
    variables::variables()
        .iter()
        .find(|v| v.name == name && v.causality == Causality::Input)
        .map(|v| v.value_reference)
        .ok_or_else(|| format!("stimulus {name:?} is not an input of the FMU"))
}

fn output_variable(name: &str) -> Result<&'static Variable, String> {
    variables::variables()
        .iter()
        .find(|v| v.name == name && v.causality == Causality::Output)
        .ok_or_else(|| format!("reference {name:?} is not an output of the FMU"))
}

/// Replays experiment `e` on `fmu` and returns what the FMU gives at the instants of
/// `references`, for the same columns. Every step is recorded, then the rows at the
/// reference instants are kept: the communication points are computed the same way
/// as when the references were made, so their times match exactly.
pub fn rerun(
    fmu: &dyn Recorder,
    e: &Experiment,
    stimuli: &Series,
    references: &Series,
) -> Result<Series, String> {
    let outputs = references
        .names
        .iter()
        .map(|n| output_variable(n))
        .collect::<Result<Vec<_>, String>>()?;
    let all = run(fmu, e, stimuli, &outputs, 1)?;
    let rows = references
        .rows
        .iter()
        .map(|r| {
            all.rows
                .iter()
                .find(|a| a[0] == r[0])
                .cloned()
                .ok_or_else(|| format!("no communication point at t = {}", r[0]))
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(Series {
        names: all.names,
        rows,
    })
}

/// The files of the layered standard for an FMI 2.0 FMU whose bytes (without
/// them) are `fmu`: the FMU is loaded and runs the default experiment. Archive
/// paths and contents, sorted by path.
pub fn entries(fmu: &[u8]) -> Result<Vec<(String, Vec<u8>)>, String> {
    entries_recorded_by(
        &LoadedFmu::open(fmu)?,
        documentation("binaries/linux64", "fmi2SetupExperiment"),
        Columns::Scalars,
    )
}

/// As [`entries`], for an FMI 3.0 FMU: recorded through FMI 3.0 by the library
/// that archive ships, its arrays one column each ([`Columns::Arrays`]).
pub fn entries3(fmu: &[u8]) -> Result<Vec<(String, Vec<u8>)>, String> {
    entries_recorded_by(
        &LoadedFmu3::open(fmu)?,
        documentation("binaries/x86_64-linux", "fmi3EnterInitializationMode"),
        Columns::Arrays,
    )
}

fn entries_recorded_by(
    loaded: &dyn Recorder,
    documentation: String,
    columns: Columns,
) -> Result<Vec<(String, Vec<u8>)>, String> {
    let e = default_experiment();
    let stimuli = default_stimuli(&e);
    let references = run(
        loaded,
        &e,
        &stimuli,
        &reference_variables(),
        REFERENCE_EVERY,
    )?;
    let mut files = vec![
        (entry(MANIFEST), manifest_xml().into_bytes()),
        (entry(EXPERIMENTS), experiments_xml(&[e]).into_bytes()),
        (entry(STIMULI), stimuli.to_csv_as(columns).into_bytes()),
        (
            entry(REFERENCES),
            references.to_csv_as(columns).into_bytes(),
        ),
        (DOC_ENTRY.to_owned(), documentation.into_bytes()),
    ];
    files.sort();
    Ok(files)
}

/// One `<Related>` file of the manifest.
#[derive(Clone, Debug, PartialEq)]
pub struct Related {
    pub mime_type: String,
    pub source: String,
    pub role: String,
    pub description: String,
}

/// What the manifest lists: the experiments file, and the stimuli and references
/// it names (so that a tool that knows no experiments format still finds them).
pub fn related_files() -> Vec<Related> {
    let file = |mime: &str, source: &str, role: &str, description: &str| Related {
        mime_type: mime.to_owned(),
        source: source.to_owned(),
        role: role.to_owned(),
        description: description.to_owned(),
    };
    vec![
        file(
            EXPERIMENTS_TYPE,
            EXPERIMENTS,
            "experiment/smoke-test",
            "The default experiment, to rerun and compare with its reference results",
        ),
        file(
            "text/csv",
            STIMULI,
            "testcase",
            "Stimuli of the default experiment: every input at its start value",
        ),
        file(
            "text/csv",
            REFERENCES,
            "result",
            "Reference results of the default experiment: every output, every 0.1 s, \
             recorded from this FMU",
        ),
    ]
}

pub fn manifest_xml() -> String {
    xml_document(|w| {
        w.create_element("fmiReferences")
            .with_attributes([
                ("xmlns:fmi-ls", LS_NAMESPACE),
                ("fmi-ls:fmi-ls-name", LS_REF_NAME),
                ("fmi-ls:fmi-ls-version", LS_REF_VERSION),
                ("fmi-ls:fmi-ls-description", LS_REF_DESCRIPTION),
            ])
            .write_inner_content(|w| {
                for r in related_files() {
                    w.create_element("Related")
                        .with_attributes([
                            ("type", r.mime_type.as_str()),
                            ("source", r.source.as_str()),
                            ("role", r.role.as_str()),
                            ("description", r.description.as_str()),
                        ])
                        .write_empty()?;
                }
                Ok(())
            })?;
        Ok(())
    })
}

pub fn experiments_xml(experiments: &[Experiment]) -> String {
    xml_document(|w| {
        w.create_element("Experiments")
            .with_attributes([
                ("name", variables::MODEL_NAME),
                (
                    "description",
                    "Experiments to validate EelSwimmer.fmu in an importer",
                ),
            ])
            .write_inner_content(|w| {
                for e in experiments {
                    let (start, stop, step) = (
                        format_real(e.start_time),
                        format_real(e.stop_time),
                        format_real(e.step_size),
                    );
                    let mut attributes = vec![
                        ("name", e.name.clone()),
                        ("description", e.description.clone()),
                        ("startTime", start),
                        ("stopTime", stop),
                        ("stepSize", step),
                    ];
                    if let Some(tol) = e.tolerance {
                        attributes.push(("tolerance", format_real(tol)));
                    }
                    w.create_element("Experiment")
                        .with_attributes(attributes.iter().map(|(k, v)| (*k, v.as_str())))
                        .write_inner_content(|w| {
                            for (element, source) in
                                [("Stimuli", &e.stimuli), ("References", &e.references)]
                            {
                                if let Some(source) = source {
                                    w.create_element(element)
                                        .with_attribute(("source", source.as_str()))
                                        .write_empty()?;
                                }
                            }
                            Ok(())
                        })?;
                }
                Ok(())
            })?;
        Ok(())
    })
}

fn xml_document(body: impl FnOnce(&mut Writer<Vec<u8>>) -> std::io::Result<()>) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .and_then(|()| body(&mut w))
        .expect("writing XML to memory");
    let mut xml = String::from_utf8(w.into_inner()).expect("XML is UTF-8");
    xml.push('\n');
    xml
}

/// documentation/fmi-ls-ref.txt of an archive whose host library is under
/// `binaries` and whose importers pass a tolerance to `setup`.
fn documentation(binaries: &str, setup: &str) -> String {
    let e = default_experiment();
    format!(
        "Reference results of EelSwimmer.fmu (FMI-LS-REF {LS_REF_VERSION})\n\
         \n\
         {LS_REF_DIR}/{EXPERIMENTS} describes one experiment, \"{name}\": the\n\
         DefaultExperiment of modelDescription.xml (start {start} s, stop {stop} s,\n\
         communication step {step} s) with the default parameters and every input held\n\
         at its start value ({STIMULI}).\n\
         \n\
         {REFERENCES} holds every output of the FMU every {every} communication steps,\n\
         recorded from this very FMU ({binaries}) when it was packaged. Columns are\n\
         the FMI variable names, the first is time; values are in the variables' units.\n\
         \n\
         The FMU is deterministic: on linux64 a rerun whose communication points are\n\
         computed as start + k * step gives the references bit for bit. fmpy 0.3.32,\n\
         whose communication points differ in the last bit, reproduces them within\n\
         7e-14 of each signal's range (measured; its test allows 1e-9). Another\n\
         platform's binary or another master may differ by more rounding: choose the\n\
         tolerance to suit; the FMI cross-check's band is 10 % of the range.\n\
         The tolerance attribute of the experiment is the integrator's own\n\
         (solver.rel_tol); the FMU ignores the tolerance passed to {setup}.\n",
        name = e.name,
        start = e.start_time,
        stop = e.stop_time,
        step = e.step_size,
        every = REFERENCE_EVERY,
    )
}

/// An XML element's local name and its attributes (by their qualified names).
type Element = (String, BTreeMap<String, String>);

/// Start and empty elements of an XML document, in document order.
fn elements(xml: &str) -> Result<Vec<Element>, String> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut found = Vec::new();
    loop {
        match reader.read_event() {
            Ok(Event::Start(e)) | Ok(Event::Empty(e)) => {
                let name = AsRef::<str>::as_ref(&e.local_name()).to_owned();
                let mut attributes = BTreeMap::new();
                for a in e.attributes() {
                    let a = a.map_err(|err| format!("XML attribute: {err}"))?;
                    let value = a
                        .normalized_value(XmlVersion::Implicit1_0)
                        .map_err(|err| format!("XML attribute value: {err}"))?;
                    attributes.insert(AsRef::<str>::as_ref(&a.key).to_owned(), value.into_owned());
                }
                found.push((name, attributes));
            }
            Ok(Event::Eof) => return Ok(found),
            Ok(_) => {}
            Err(e) => return Err(format!("XML: {e}")),
        }
    }
}

/// The `<Related>` files of a manifest, checked to be the FMI-LS-REF one.
pub fn parse_manifest(xml: &str) -> Result<Vec<Related>, String> {
    let elements = elements(xml)?;
    let root = elements.first().ok_or("manifest: no root element")?;
    let name = root.1.get("fmi-ls:fmi-ls-name").map(String::as_str);
    if root.0 != "fmiReferences" || name != Some(LS_REF_NAME) {
        return Err(format!(
            "manifest: root <{}> with fmi-ls-name {name:?} is not FMI-LS-REF",
            root.0
        ));
    }
    elements
        .iter()
        .filter(|(n, _)| n == "Related")
        .map(|(_, a)| {
            let get = |k: &str| a.get(k).cloned().unwrap_or_default();
            let source = a
                .get("source")
                .ok_or("manifest: <Related> without source")?;
            Ok(Related {
                mime_type: a
                    .get("type")
                    .cloned()
                    .unwrap_or_else(|| "application/octet-stream".to_owned()),
                source: source.clone(),
                role: get("role"),
                description: get("description"),
            })
        })
        .collect()
}

/// The experiments of an experiments file, in either draft's form: times as
/// attributes of `<Experiment>` (FMI-LS-REF's schema) or on its
/// `<TransientSimulation>` child (MA-HS-Experiments' schema).
pub fn parse_experiments(xml: &str) -> Result<Vec<Experiment>, String> {
    let mut experiments: Vec<Experiment> = Vec::new();
    for (name, a) in elements(xml)? {
        let number = |k: &str| -> Result<Option<f64>, String> {
            a.get(k)
                .map(|s| s.parse::<f64>().map_err(|e| format!("{k}={s:?}: {e}")))
                .transpose()
        };
        match name.as_str() {
            "Experiment" => experiments.push(Experiment {
                name: a.get("name").cloned().unwrap_or_default(),
                description: a.get("description").cloned().unwrap_or_default(),
                start_time: number("startTime")?.unwrap_or(DEFAULT_EXPERIMENT.0),
                stop_time: number("stopTime")?.unwrap_or(DEFAULT_EXPERIMENT.1),
                step_size: number("stepSize")?.unwrap_or(DEFAULT_EXPERIMENT.2),
                tolerance: number("tolerance")?,
                stimuli: None,
                references: None,
            }),
            // MA-HS-Experiments' form: the times on a child element.
            "TransientSimulation" => {
                let e = experiments
                    .last_mut()
                    .ok_or("<TransientSimulation> outside an <Experiment>")?;
                e.start_time = number("startTime")?.unwrap_or(e.start_time);
                e.stop_time = number("stopTime")?.unwrap_or(e.stop_time);
                e.step_size = number("stepSize")?.unwrap_or(e.step_size);
            }
            "Stimuli" | "References" => {
                let e = experiments
                    .last_mut()
                    .ok_or_else(|| format!("<{name}> outside an <Experiment>"))?;
                let source = a.get("source").cloned();
                if name == "Stimuli" {
                    e.stimuli = source;
                } else {
                    e.references = source;
                }
            }
            _ => {}
        }
    }
    Ok(experiments)
}

/// An experiment as an archive holds it: the experiment and its series.
pub struct ArchivedExperiment {
    pub experiment: Experiment,
    pub stimuli: Series,
    pub references: Series,
}

/// Reads, from an .fmu's bytes alone, every experiment its FMI-LS-REF manifest lists
/// (sources resolved relative to the manifest's folder, as the standard says).
pub fn archived_experiments(fmu: &[u8]) -> Result<Vec<ArchivedExperiment>, String> {
    let text = |path: &str| -> Result<String, String> {
        let bytes = read_entry(fmu, path).map_err(|e| format!("{path}: {e}"))?;
        String::from_utf8(bytes).map_err(|e| format!("{path}: {e}"))
    };
    let mut found = Vec::new();
    for related in parse_manifest(&text(&entry(MANIFEST))?)? {
        if ![EXPERIMENTS_TYPE, EXPERIMENTS_TYPE_MA_HS].contains(&related.mime_type.as_str()) {
            continue;
        }
        for experiment in parse_experiments(&text(&entry(&related.source))?)? {
            let series = |source: &Option<String>| -> Result<Series, String> {
                let source = source.as_deref().ok_or_else(|| {
                    format!("experiment {:?}: a source is missing", experiment.name)
                })?;
                Series::from_csv(&text(&entry(source))?)
            };
            found.push(ArchivedExperiment {
                stimuli: series(&experiment.stimuli)?,
                references: series(&experiment.references)?,
                experiment,
            });
        }
    }
    Ok(found)
}

/// Where `actual` differs from `reference` (same columns expected): the first
/// differing value of each column, as "name at t = ...: actual vs reference".
/// Values are compared bit for bit: the FMU is deterministic, so a rerun of the same
/// binary must reproduce its references exactly.
pub fn differences(actual: &Series, reference: &Series) -> Vec<String> {
    if actual.names != reference.names || actual.rows.len() != reference.rows.len() {
        return vec![format!(
            "shape: {} columns x {} rows vs {} x {}",
            actual.names.len(),
            actual.rows.len(),
            reference.names.len(),
            reference.rows.len()
        )];
    }
    let mut found = Vec::new();
    for (j, name) in reference.names.iter().enumerate() {
        let first = actual
            .rows
            .iter()
            .zip(&reference.rows)
            .find(|(a, r)| a[j + 1].to_bits() != r[j + 1].to_bits() || a[0] != r[0]);
        if let Some((a, r)) = first {
            found.push(format!(
                "{name} at t = {}: {} vs {}",
                r[0],
                a[j + 1],
                r[j + 1]
            ));
        }
    }
    found
}
