//! The FMI 3.0 archive, `target/fmu/fmi3/EelSwimmer.fmu`: the same shared
//! library as the FMI 2.0 archive (it exports both versions' symbols, named
//! `fmi2...` and `fmi3...`), under FMI 3's platform name, with the FMI 3.0
//! modelDescription.xml, the same documentation, and the icon as
//! `terminalsAndIcons/icon.png`. Written like the FMI 2 archive (fixed entry
//! order, zip-epoch timestamps, fixed modes), so the same inputs give the same bytes.
use std::io::{Cursor, Write};
use std::path::{Path, PathBuf};

use model_description::{ModelDescription, model_description3_xml};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::{docs, icon};

pub const XML_ENTRY: &str = "modelDescription.xml";
/// FMI 3.0 names platforms `<arch>-<os>` (section 2.5.1.1).
pub const SO_ENTRY: &str = "binaries/x86_64-linux/EelSwimmer.so";
pub const DOC_ENTRY: &str = "documentation/index.html";
pub const ICON_ENTRY: &str = "terminalsAndIcons/icon.png";
/// The entries, in the order they are written.
pub const ENTRIES: [&str; 4] = [XML_ENTRY, SO_ENTRY, DOC_ENTRY, ICON_ENTRY];

/// Where the FMI 3 archive goes beside the FMI 2 one at `fmi2_path`.
pub fn path_beside(fmi2_path: &Path) -> PathBuf {
    fmi2_path
        .with_file_name("fmi3")
        .join(fmi2_path.file_name().unwrap_or("EelSwimmer.fmu".as_ref()))
}

/// The FMI 3 .fmu bytes for a given shared library.
pub fn fmu3_bytes(shared_library: &[u8]) -> Result<Vec<u8>, String> {
    let xml = model_description3_xml();
    let documentation = docs::index_html(&ModelDescription::of_fmu());
    let icon = icon::model_png();
    let profiles = crate::profiles::entries()?;
    let mut contents: Vec<(&str, &[u8], u32)> = vec![
        (XML_ENTRY, xml.as_bytes(), 0o644),
        (SO_ENTRY, shared_library, 0o755),
        (DOC_ENTRY, documentation.as_bytes(), 0o644),
        (ICON_ENTRY, &icon, 0o644),
    ];
    contents.extend(
        profiles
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

/// Writes the FMI 3 archive for `shared_library` to `out`; returns its bytes.
pub fn write(out: &Path, shared_library: &[u8]) -> Result<Vec<u8>, String> {
    let fmu = fmu3_bytes(shared_library)?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::write(out, &fmu).map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(fmu)
}
