//! The shipped body profiles (docs/model.md §2.4): every `profiles/*.csv` of the
//! repository, packed as `resources/profiles/NAME.csv` in both archives, where
//! the FMU finds a `body.profile` given by name (`eelswimmer::fmu::profiles`).
//! Each file is checked by the model's own parser first, so a broken table
//! fails the build rather than an importer's run.
use std::path::{Path, PathBuf};

use eelswimmer::model::profile::BodyProfile;

/// The repository's `profiles/` folder.
pub fn source_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(eelswimmer::fmu::profiles::FOLDER)
}

/// The archive entries (name, bytes), sorted by name.
pub fn entries() -> Result<Vec<(String, Vec<u8>)>, String> {
    let dir = source_dir();
    let listing = std::fs::read_dir(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut paths: Vec<PathBuf> = listing
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|path| {
            BodyProfile::read(path).map_err(|e| e.to_string())?;
            let name = path.file_name().expect("a file").to_string_lossy();
            let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
            Ok((format!("resources/profiles/{name}"), bytes))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_profiles_are_packed_under_resources() {
        let names: Vec<String> = entries().unwrap().into_iter().map(|(n, _)| n).collect();
        for expected in [
            "resources/profiles/anguilliform.csv",
            "resources/profiles/paper_default.csv",
        ] {
            assert!(names.iter().any(|n| n == expected), "{names:?}");
        }
    }
}
