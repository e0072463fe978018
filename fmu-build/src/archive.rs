//! The .fmu archive (docs/fmu-interface.md §4): a zip with fixed entry order,
//! timestamps and permissions, deflate, no ZIP64, so the same inputs give the same bytes.
use std::io::{Cursor, Read, Write};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipArchive, ZipWriter};

pub const SO_ENTRY: &str = "binaries/linux64/EelSwimmer.so";
pub const XML_ENTRY: &str = "modelDescription.xml";
pub const DOC_ENTRY: &str = "documentation/index.html";
/// The entries, in the order they are written (the [`Contents::extra`] ones follow).
pub const ENTRIES: [&str; 3] = [XML_ENTRY, SO_ENTRY, DOC_ENTRY];

/// What goes into the archive.
pub struct Contents<'a> {
    pub model_description: &'a str,
    pub shared_library: &'a [u8],
    /// The other platforms' libraries (entry, bytes), written after linux64's.
    pub other_libraries: &'a [(String, &'a [u8])],
    pub documentation: &'a str,
    /// Further files (archive path, bytes; mode 0644), written after [`ENTRIES`] in
    /// this order: the icon, the shipped body profiles (`crate::profiles`) and the
    /// reference results (`crate::evidence`).
    pub extra: &'a [(String, Vec<u8>)],
}

/// The .fmu bytes. Timestamps are the zip epoch (1980-01-01 00:00), the library is
/// 0755 and the rest 0644, whatever the files on disk say.
pub fn package(c: &Contents) -> zip::result::ZipResult<Vec<u8>> {
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .compression_level(Some(9))
        .last_modified_time(DateTime::DEFAULT)
        .large_file(false);
    for name in ENTRIES {
        let (bytes, mode) = match name {
            SO_ENTRY => (c.shared_library, 0o755),
            XML_ENTRY => (c.model_description.as_bytes(), 0o644),
            _ => (c.documentation.as_bytes(), 0o644),
        };
        zip.start_file(name, options.unix_permissions(mode))?;
        zip.write_all(bytes)?;
        if name == SO_ENTRY {
            for (entry, library) in c.other_libraries {
                zip.start_file(entry.as_str(), options.unix_permissions(0o755))?;
                zip.write_all(library)?;
            }
        }
    }
    for (name, bytes) in c.extra {
        zip.start_file(name.as_str(), options.unix_permissions(0o644))?;
        zip.write_all(bytes)?;
    }
    Ok(zip.finish()?.into_inner())
}

/// One entry of an .fmu held in memory.
pub fn read_entry(fmu: &[u8], name: &str) -> zip::result::ZipResult<Vec<u8>> {
    let mut archive = ZipArchive::new(Cursor::new(fmu))?;
    let mut entry = archive.by_name(name)?;
    let mut bytes = Vec::with_capacity(entry.size() as usize);
    entry.read_to_end(&mut bytes)?;
    Ok(bytes)
}

/// Name, compression method and unix mode of every entry, in archive order.
pub fn listing(
    fmu: &[u8],
) -> zip::result::ZipResult<Vec<(String, CompressionMethod, Option<u32>)>> {
    let mut archive = ZipArchive::new(Cursor::new(fmu))?;
    (0..archive.len())
        .map(|i| {
            let e = archive.by_index(i)?;
            Ok((e.name()?.into_owned(), e.compression(), e.unix_mode()))
        })
        .collect()
}
