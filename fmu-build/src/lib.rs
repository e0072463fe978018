//! Builds and packages EelSwimmer.fmu (docs/fmu-interface.md §4) and runs it.
//!
//! - [`cdylib`]: `cargo build --release -p eelswimmer --lib`.
//! - [`archive`]: the reproducible zip.
//! - [`docs`]: documentation/index.html from the variable table.
//! - [`runner`], [`runner3`]: load a packaged FMU and drive it through the
//!   FMI 2.0 or the FMI 3.0 C API.
//! - [`fmi3`]: the FMI 3.0 archive beside it (`fmi3/EelSwimmer.fmu`), same libraries.
//! - [`icon`], [`evidence`]: model.png and the reference results inside the FMU;
//!   [`osp`], [`cross_check`]: the OSP model description and the cross-check folder
//!   beside it (docs/evidence.md).
//! - [`targets`]: the platforms' libraries (cross builds).
//! - [`profiles`]: the shipped body profiles, under `resources/profiles/`.
pub mod archive;
pub mod cdylib;
pub mod cross_check;
pub mod docs;
pub mod evidence;
pub mod fmi3;
pub mod icon;
pub mod osp;
pub mod profiles;
pub mod runner;
pub mod runner3;
pub mod targets;

use std::path::{Path, PathBuf};

use model_description::ModelDescription;
use targets::{Library, Linkage, Platform, Selection};

/// Where `cargo run -p fmu-build` writes the FMU (importer tests look there too).
pub fn default_fmu_path() -> PathBuf {
    cdylib::target_dir().join("fmu").join("EelSwimmer.fmu")
}

/// The .fmu bytes for a given shared library: the modelDescription.xml and the
/// documentation both come from the variable table; the reference results are
/// recorded by running the FMU packaged without them (same library, same results).
pub fn fmu_bytes(shared_library: &[u8]) -> Result<Vec<u8>, String> {
    fmu_bytes_for(&host_library(shared_library))
}

/// The host's linux64 library alone, as a platform list.
fn host_library(shared_library: &[u8]) -> [Library; 1] {
    [Library {
        platform: Platform::Linux64,
        linkage: Linkage::Host,
        bytes: shared_library.to_vec(),
    }]
}

/// The .fmu bytes for the libraries of several platforms (linux64 first); the
/// documentation lists exactly these.
pub fn fmu_bytes_for(libraries: &[Library]) -> Result<Vec<u8>, String> {
    let (linux64, others) = match libraries.split_first() {
        Some((first, others)) if first.platform == Platform::Linux64 => (first, others),
        _ => return Err("the linux64 library must come first".to_owned()),
    };
    let others: Vec<(String, &[u8])> = others
        .iter()
        .map(|l| (l.entry(), l.bytes.as_slice()))
        .collect();
    let md = ModelDescription::of_fmu();
    let xml = md.to_xml();
    let documentation = docs::index_html_with_platforms(&md, &targets::platforms_html(libraries));
    let package = |extra: &[(String, Vec<u8>)]| {
        archive::package(&archive::Contents {
            model_description: &xml,
            shared_library: &linux64.bytes,
            other_libraries: &others,
            documentation: &documentation,
            extra,
        })
        .map_err(|e| format!("zip: {e}"))
    };
    let mut extra = vec![(icon::ENTRY.to_owned(), icon::model_png())];
    extra.extend(profiles::entries()?);
    extra.extend(evidence::entries(&package(&extra)?)?);
    package(&extra)
}

/// Where `cargo run -p fmu-build` writes the FMI 3.0 FMU.
pub fn default_fmu3_path() -> PathBuf {
    fmi3::path_beside(&default_fmu_path())
}

/// Builds the library in release and writes the .fmu to `out`, and the FMI 3.0
/// .fmu beside it ([`fmi3::path_beside`]); returns the FMI 2.0 bytes.
pub fn build_and_package(out: &Path) -> Result<Vec<u8>, String> {
    let so_path = cdylib::build_release_cdylib()?;
    let so = std::fs::read(&so_path).map_err(|e| format!("{}: {e}", so_path.display()))?;
    let libraries = host_library(&so);
    write_fmu(out, fmu_bytes_for(&libraries)?, &libraries)
}

/// Builds the selected platforms' libraries and writes the .fmu to `out`; returns its bytes.
pub fn build_and_package_for(out: &Path, selection: &Selection) -> Result<Vec<u8>, String> {
    let libraries = targets::build(selection)?;
    let fmu = fmu_bytes_for(&libraries)?;
    write_fmu(out, fmu, &libraries)
}

/// Writes the FMI 2.0 .fmu, the FMI 3.0 one beside it (the same `libraries`,
/// under FMI 3's folder names) and the OSP model description.
fn write_fmu(out: &Path, fmu: Vec<u8>, libraries: &[Library]) -> Result<Vec<u8>, String> {
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::write(out, &fmu).map_err(|e| format!("{}: {e}", out.display()))?;
    fmi3::write(&fmi3::path_beside(out), libraries)?;
    let osp = out.with_file_name(osp::FILE_NAME);
    std::fs::write(
        &osp,
        osp::model_description(eelswimmer::fmu::variables::variables()),
    )
    .map_err(|e| format!("{}: {e}", osp.display()))?;
    Ok(fmu)
}
