//! The FMI 3.0 archive, `target/fmu/fmi3/EelSwimmer.fmu`: the same shared
//! libraries as the FMI 2.0 archive, one build per platform (each exports both
//! versions' symbols, named `fmi2...` and `fmi3...`), under FMI 3's platform
//! folders ([`Platform::fmi3_folders`]), with the FMI 3.0
//! modelDescription.xml, the same documentation with the platforms under
//! their FMI 3 names, the icon as `terminalsAndIcons/icon.png`, the shipped
//! profiles, and the reference results of FMI-LS-REF recorded through FMI 3.0
//! from this archive's library ([`crate::evidence::entries3`]). Written
//! like the FMI 2 archive (fixed entry order, zip-epoch timestamps, fixed
//! modes), so the same inputs give the same bytes.
use std::io::{Cursor, Write};
use std::path::{Path, PathBuf};

use model_description::{ModelDescription, model_description3_xml};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::targets::{self, Library, Platform};
use crate::{docs, icon};

pub const XML_ENTRY: &str = "modelDescription.xml";
/// FMI 3.0 names platforms `<arch>-<os>` (section 2.5.1.1).
pub const SO_ENTRY: &str = "binaries/x86_64-linux/EelSwimmer.so";
pub const DOC_ENTRY: &str = "documentation/index.html";
pub const ICON_ENTRY: &str = "terminalsAndIcons/icon.png";
/// The entries of an archive with the linux64 library alone, in the order they
/// are written (the other platforms' libraries follow linux64's).
pub const ENTRIES: [&str; 4] = [XML_ENTRY, SO_ENTRY, DOC_ENTRY, ICON_ENTRY];

/// Where the FMI 3 archive goes beside the FMI 2 one at `fmi2_path`.
pub fn path_beside(fmi2_path: &Path) -> PathBuf {
    fmi2_path
        .with_file_name("fmi3")
        .join(fmi2_path.file_name().unwrap_or("EelSwimmer.fmu".as_ref()))
}

/// The FMI 3 .fmu bytes for the libraries of several platforms (linux64 first,
/// as [`crate::fmu_bytes_for`] takes them); the documentation lists exactly these.
pub fn fmu3_bytes(libraries: &[Library]) -> Result<Vec<u8>, String> {
    match libraries.first() {
        Some(first) if first.platform == Platform::Linux64 => {}
        _ => return Err("the linux64 library must come first".to_owned()),
    }
    let xml = model_description3_xml();
    let documentation = docs::index_html_with_platforms(
        &ModelDescription::of_fmu(),
        &targets::platforms_html3(libraries),
    );
    let icon = icon::model_png();
    let binaries: Vec<(String, &[u8])> = libraries
        .iter()
        .flat_map(|l| {
            l.platform
                .fmi3_entries()
                .into_iter()
                .map(|entry| (entry, l.bytes.as_slice()))
        })
        .collect();
    let mut contents: Vec<(&str, &[u8], u32)> = vec![(XML_ENTRY, xml.as_bytes(), 0o644)];
    contents.extend(binaries.iter().map(|(e, b)| (e.as_str(), *b, 0o755)));
    contents.push((DOC_ENTRY, documentation.as_bytes(), 0o644));
    contents.push((ICON_ENTRY, &icon, 0o644));
    let profiles = crate::profiles::entries()?;
    contents.extend(
        profiles
            .iter()
            .map(|(n, b)| (n.as_str(), b.as_slice(), 0o644)),
    );
    // The reference results, recorded by running this archive's own library
    // through FMI 3.0 (packaged without them first: same library, same results).
    let without_evidence = package(&contents).map_err(|e| format!("zip: {e}"))?;
    let evidence = crate::evidence::entries3(&without_evidence)?;
    contents.extend(
        evidence
            .iter()
            .map(|(n, b)| (n.as_str(), b.as_slice(), 0o644)),
    );
    package(&contents).map_err(|e| format!("zip: {e}"))
}

fn package(contents: &[(&str, &[u8], u32)]) -> zip::result::ZipResult<Vec<u8>> {
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .compression_level(Some(9))
        .last_modified_time(DateTime::DEFAULT)
        .large_file(false);
    for (name, bytes, mode) in contents {
        zip.start_file(*name, options.unix_permissions(*mode))?;
        zip.write_all(bytes)?;
    }
    Ok(zip.finish()?.into_inner())
}

/// Writes the FMI 3 archive for `libraries` to `out`; returns its bytes.
pub fn write(out: &Path, libraries: &[Library]) -> Result<Vec<u8>, String> {
    let fmu = fmu3_bytes(libraries)?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::write(out, &fmu).map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(fmu)
}
