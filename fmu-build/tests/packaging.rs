//! The packaged .fmu: reproducible bytes, the archive layout of docs/fmu-interface.md §4, and
//! a modelDescription.xml that reads back equal to the variable table.
use std::sync::OnceLock;

mod common;

use common::profile_entry_names;

use eelswimmer::fmu::variables;
use fmu_build::archive::{DOC_ENTRY, ENTRIES, SO_ENTRY, XML_ENTRY, listing, read_entry};
use fmu_build::evidence::{
    DOC_ENTRY as EVIDENCE_DOC, EXPERIMENTS, MANIFEST, REFERENCES, STIMULI, entry,
};
use fmu_build::icon;
use model_description::{ModelDescription, parse};
use zip::CompressionMethod;

/// The release library, built once per test process (cargo's cache makes it cheap).
fn shared_library() -> &'static [u8] {
    static SO: OnceLock<Vec<u8>> = OnceLock::new();
    SO.get_or_init(|| {
        let path = fmu_build::cdylib::build_release_cdylib().expect("release build of the library");
        std::fs::read(path).expect("built library is readable")
    })
}

fn fmu() -> &'static [u8] {
    static FMU: OnceLock<Vec<u8>> = OnceLock::new();
    FMU.get_or_init(|| fmu_build::fmu_bytes(shared_library()).expect("packaging"))
}

#[test]
fn packaging_twice_gives_identical_bytes() {
    let again = fmu_build::fmu_bytes(shared_library()).unwrap();
    assert_eq!(fmu(), again.as_slice());
}

#[test]
fn written_file_equals_the_packaged_bytes() {
    let out = std::env::temp_dir().join(format!("eelswimmer-pkg-test-{}", std::process::id()));
    let path = out.join("sub").join("EelSwimmer.fmu");
    let written = fmu_build::build_and_package(&path).unwrap();
    let on_disk = std::fs::read(&path).unwrap();
    std::fs::remove_dir_all(&out).unwrap();
    assert_eq!(written, on_disk);
    assert_eq!(on_disk.as_slice(), fmu());
}

#[test]
fn archive_holds_the_entries_then_the_icon_the_profiles_and_the_evidence_deflated_with_fixed_modes()
{
    let entries = listing(fmu()).unwrap();
    let names: Vec<&str> = entries.iter().map(|(n, _, _)| n.as_str()).collect();
    let mut evidence: Vec<String> = [MANIFEST, EXPERIMENTS, STIMULI, REFERENCES]
        .iter()
        .map(|f| entry(f))
        .chain([EVIDENCE_DOC.to_owned()])
        .collect();
    evidence.sort();
    let profiles = profile_entry_names();
    let mut expected: Vec<&str> = ENTRIES.to_vec();
    expected.push(icon::ENTRY);
    expected.extend(profiles.iter().map(String::as_str));
    expected.extend(evidence.iter().map(String::as_str));
    assert_eq!(names, expected);
    for (name, method, mode) in &entries {
        assert_eq!(*method, CompressionMethod::Deflated, "{name}");
        assert!(!name.contains('\\'), "{name}");
        let expected = if name == SO_ENTRY { 0o755 } else { 0o644 };
        assert_eq!(mode.map(|m| m & 0o777), Some(expected), "{name}");
    }
    assert_eq!(read_entry(fmu(), SO_ENTRY).unwrap(), shared_library());
}

#[test]
fn archive_uses_no_zip64_records() {
    // ZIP64 end of central directory record and locator signatures.
    let zip64 = [b"PK\x06\x06", b"PK\x06\x07"];
    for sig in zip64 {
        assert!(
            !fmu().windows(4).any(|w| w == sig),
            "ZIP64 signature {sig:?} found"
        );
    }
}

#[test]
fn packaged_model_description_reads_back_equal_to_the_table() {
    let xml = String::from_utf8(read_entry(fmu(), XML_ENTRY).unwrap()).unwrap();
    let md = parse(&xml).unwrap();
    assert_eq!(md, ModelDescription::of_fmu());
    assert_eq!(md.guid, variables::guid());
    let names: Vec<&str> = md.variables.iter().map(|v| v.name.as_str()).collect();
    let table: Vec<&str> = variables::variables().iter().map(|v| v.name).collect();
    assert_eq!(names, table);
}

#[test]
fn documentation_lists_every_variable_and_the_guid() {
    let html = String::from_utf8(read_entry(fmu(), DOC_ENTRY).unwrap()).unwrap();
    for v in variables::variables() {
        assert!(
            html.contains(&format!("<code>{}</code>", v.name)),
            "{} missing",
            v.name
        );
    }
    assert!(html.contains(variables::guid()));
    assert!(html.contains("simulate_fmu"));
}
