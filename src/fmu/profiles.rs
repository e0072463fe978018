//! `body.profile` (docs/model.md §2.4): the String parameter's value resolved to a
//! section table. Empty: the parametric body. A bare name (no path separator,
//! no `.csv` ending): a profile shipped inside the FMU, read from
//! `resources/profiles/NAME.csv` of the folder the importer unpacked (the
//! resource location given at instantiation). Anything else: the path of a CSV
//! file, relative paths taken from the importer's working directory.
use std::path::{Path, PathBuf};

use crate::fmi2::core::model::Resources;
use crate::model::profile::BodyProfile;

/// The folder of the shipped profiles inside `resources/`.
pub const FOLDER: &str = "profiles";

/// Whether `value` names a shipped profile rather than a file.
pub fn is_shipped_name(value: &str) -> bool {
    !value.contains(['/', '\\']) && !value.to_ascii_lowercase().ends_with(".csv")
}

/// The table `value` names (None for ""), or why it cannot be had; the
/// message names the parameter, the value, and the table's own problem.
pub fn resolve(value: &str, resources: &Resources) -> Result<Option<BodyProfile>, String> {
    if value.is_empty() {
        return Ok(None);
    }
    let refused = |why: String| format!("body.profile = '{value}': {why}");
    let path = if is_shipped_name(value) {
        let folder = resources.as_ref().map_err(|reason| {
            refused(format!(
                "a shipped profile's name, but the FMU's resources cannot be found ({reason})"
            ))
        })?;
        let path = folder.join(FOLDER).join(format!("{value}.csv"));
        if !path.is_file() {
            return Err(refused(format!(
                "no shipped profile of that name ({} does not exist; shipped: {})",
                path.display(),
                shipped_names(&folder.join(FOLDER)).join(", ")
            )));
        }
        path
    } else {
        PathBuf::from(value)
    };
    let mut profile = BodyProfile::read(&path).map_err(|e| refused(e.to_string()))?;
    // Messages about a shipped table name it as the user did.
    if is_shipped_name(value) {
        profile.source = value.to_owned();
    }
    Ok(Some(profile))
}

/// The names of the `.csv` files in `folder`, sorted ("none" if there are none).
fn shipped_names(folder: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(folder)
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().into_string().ok()?;
            name.strip_suffix(".csv").map(str::to_owned)
        })
        .collect();
    names.sort();
    if names.is_empty() {
        names.push("none".into());
    }
    names
}
