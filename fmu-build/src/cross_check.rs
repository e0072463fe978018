//! The FMU as an exporter's entry of the FMI cross-check
//! (`fmus/2.0/cs/linux64/<tool>/<version>/<model>/` for the FMI 2.0 archive,
//! `fmus/3.0/cs/x86_64-linux/...` for the FMI 3.0 one, as fmpy's
//! `fmpy.cross_check.validate_vendor_repo` walks them): the FMU, its stimuli
//! `<model>_in.csv` and reference results `<model>_ref.csv`, taken from the FMU's own
//! FMI-LS-REF folder, the experiment options `<model>_ref.opt` and a ReadMe.txt.
use std::path::{Path, PathBuf};

use eelswimmer::fmu::variables::MODEL_NAME;
use model_description::format_real;

use crate::archive::read_entry;
use crate::evidence;

/// The exporting tool's name and version in the cross-check paths.
pub const TOOL: &str = "EelSwimmer-fmu-build";
pub const TOOL_VERSION: &str = env!("CARGO_PKG_VERSION");

/// Which archive a folder is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    /// The FMI version and the platform as the cross-check's paths name them.
    fn folders(self) -> (&'static str, &'static str) {
        match self {
            Version::Fmi2 => ("2.0", "linux64"),
            Version::Fmi3 => ("3.0", "x86_64-linux"),
        }
    }
}

/// Where under `root` the model's folder for `version` goes.
pub fn model_dir(root: &Path, version: Version) -> PathBuf {
    let (fmi, platform) = version.folders();
    root.join("fmus")
        .join(fmi)
        .join("cs")
        .join(platform)
        .join(TOOL)
        .join(TOOL_VERSION)
        .join(MODEL_NAME)
}

/// `<model>_ref.opt`: the lines fmpy's `read_ref_opt_file` requires, from the
/// default experiment.
pub fn ref_opt(e: &evidence::Experiment) -> String {
    let tolerance = e.tolerance.unwrap_or(1e-6);
    format!(
        "StartTime, {}\nStopTime, {}\nStepSize, {}\nRelTol, {}\n",
        format_real(e.start_time),
        format_real(e.stop_time),
        format_real(e.step_size),
        format_real(tolerance)
    )
}

fn readme(e: &evidence::Experiment, version: Version) -> String {
    let (fmi, platform) = version.folders();
    format!(
        "{MODEL_NAME}: a self-propelled eel-like swimmer (Lighthill's elongated-body theory\n\
         with viscous corrections), FMI {fmi} co-simulation, {platform}.\n\
         \n\
         Experiment: the FMU's DefaultExperiment, {start} s to {stop} s, communication step\n\
         {step} s, default parameters, inputs held at their start values ({model}_in.csv).\n\
         {model}_ref.csv: every output every 0.1 s, recorded from this FMU by fmu-build;\n\
         the same files are inside the FMU under {dir}/.\n",
        start = e.start_time,
        stop = e.stop_time,
        step = e.step_size,
        model = MODEL_NAME,
        dir = evidence::LS_REF_DIR,
    )
}

/// Writes the model's folder under `root` for the packaged `fmu` of `version`;
/// returns the folder.
pub fn write(root: &Path, fmu: &[u8], version: Version) -> Result<PathBuf, String> {
    let dir = model_dir(root, version);
    if dir.exists() {
        std::fs::remove_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let from_fmu = |file: &str| {
        let path = evidence::entry(file);
        read_entry(fmu, &path).map_err(|e| format!("{path}: {e}"))
    };
    let e = evidence::default_experiment();
    let files: [(String, Vec<u8>); 5] = [
        (format!("{MODEL_NAME}.fmu"), fmu.to_vec()),
        (format!("{MODEL_NAME}_in.csv"), from_fmu(evidence::STIMULI)?),
        (
            format!("{MODEL_NAME}_ref.csv"),
            from_fmu(evidence::REFERENCES)?,
        ),
        (format!("{MODEL_NAME}_ref.opt"), ref_opt(&e).into_bytes()),
        ("ReadMe.txt".to_owned(), readme(&e, version).into_bytes()),
    ];
    for (name, bytes) in files {
        let path = dir.join(name);
        std::fs::write(&path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(dir)
}
