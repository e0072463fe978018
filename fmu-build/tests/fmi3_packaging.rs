//! The FMI 3.0 archive: reproducible bytes, its layout, the same libraries as
//! the FMI 2.0 archive under FMI 3's platform folders, and its documentation
//! page listing exactly those (packaging only: the other platforms' libraries
//! here are stand-in bytes; tests/cross/run.sh runs the real ones). Its
//! reference results are checked in tests/evidence.rs.
mod common;

use common::{assert_modes, pinned_library as library, profile_entry_names};
use fmu_build::archive::{listing, read_entry};
use fmu_build::fmi3::{DOC_ENTRY, ENTRIES, ICON_ENTRY, SO_ENTRY, XML_ENTRY, fmu3_bytes};
use fmu_build::targets::{Library, Platform};
use model_description::model_description3_xml;

fn shared_library() -> Vec<u8> {
    let path = fmu_build::cdylib::build_release_cdylib().expect("release build of the library");
    std::fs::read(path).expect("built library is readable")
}

/// The FMI-LS-REF files, after the profiles, sorted by path.
const EVIDENCE: [&str; 5] = [
    "documentation/fmi-ls-ref.txt",
    "extra/org.fmi-standard.fmi-ls-ref/default.exp",
    "extra/org.fmi-standard.fmi-ls-ref/default_in.csv",
    "extra/org.fmi-standard.fmi-ls-ref/default_ref.csv",
    "extra/org.fmi-standard.fmi-ls-ref/fmi-ls-manifest.xml",
];

#[test]
fn the_fmi3_archive_is_reproducible_and_laid_out_for_fmi3() {
    let so = shared_library();
    let libraries = [library(Platform::Linux64, so.clone())];
    let fmu = fmu3_bytes(&libraries).unwrap();
    assert_eq!(
        fmu,
        fmu3_bytes(&libraries).unwrap(),
        "same inputs, same bytes"
    );
    let entries = listing(&fmu).unwrap();
    let names: Vec<&str> = entries.iter().map(|(n, _, _)| n.as_str()).collect();
    let profiles = profile_entry_names();
    let mut expected: Vec<&str> = ENTRIES.to_vec();
    expected.extend(profiles.iter().map(String::as_str));
    expected.extend(EVIDENCE);
    assert_eq!(names, expected);
    assert_modes(&entries, |name| name == SO_ENTRY);
    assert_eq!(read_entry(&fmu, SO_ENTRY).unwrap(), so);
    assert_eq!(
        read_entry(&fmu, XML_ENTRY).unwrap(),
        model_description3_xml().into_bytes()
    );
    assert_eq!(
        read_entry(&fmu, ICON_ENTRY).unwrap(),
        fmu_build::icon::model_png()
    );
    // The FMI 2 page with the platforms under their FMI 3 folder names.
    let page = String::from_utf8(read_entry(&fmu, DOC_ENTRY).unwrap()).unwrap();
    assert!(page.contains("<code>binaries/x86_64-linux/EelSwimmer.so</code>"));
    assert!(!page.contains("binaries/linux64"));
}

#[test]
fn every_platform_goes_to_its_fmi3_folder_after_linux64_and_the_page_lists_exactly_them() {
    // linux64's is the real one: the reference results are recorded by running it.
    let stand_in = |p: Platform| format!("library for {}", p.name()).into_bytes();
    let so = shared_library();
    let libraries: Vec<Library> = Platform::ALL
        .iter()
        .map(|&p| match p {
            Platform::Linux64 => library(p, so.clone()),
            _ => library(p, stand_in(p)),
        })
        .collect();
    let fmu = fmu3_bytes(&libraries).unwrap();
    let entries = listing(&fmu).unwrap();
    let names: Vec<&str> = entries.iter().map(|(n, _, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            XML_ENTRY,
            "binaries/x86_64-linux/EelSwimmer.so",
            "binaries/x86_64-windows/EelSwimmer.dll",
            "binaries/aarch64-linux/EelSwimmer.so",
            "binaries/aarch64-darwin/EelSwimmer.dylib",
            "binaries/x86_64-darwin/EelSwimmer.dylib",
            DOC_ENTRY,
            ICON_ENTRY,
            "resources/profiles/anguilliform.csv",
            "resources/profiles/paper_default.csv",
            EVIDENCE[0],
            EVIDENCE[1],
            EVIDENCE[2],
            EVIDENCE[3],
            EVIDENCE[4],
        ]
    );
    assert_modes(&entries, |name| name.starts_with("binaries/"));
    // Each library is the one built for its platform (the universal macOS one twice).
    assert_eq!(
        read_entry(&fmu, "binaries/x86_64-windows/EelSwimmer.dll").unwrap(),
        stand_in(Platform::Win64)
    );
    assert_eq!(
        read_entry(&fmu, "binaries/aarch64-linux/EelSwimmer.so").unwrap(),
        stand_in(Platform::Aarch64Linux)
    );
    assert_eq!(
        read_entry(&fmu, "binaries/x86_64-darwin/EelSwimmer.dylib").unwrap(),
        read_entry(&fmu, "binaries/aarch64-darwin/EelSwimmer.dylib").unwrap()
    );
    let page = String::from_utf8(read_entry(&fmu, DOC_ENTRY).unwrap()).unwrap();
    for name in &names[1..6] {
        assert!(page.contains(&format!("<code>{name}</code>")), "{name}");
    }
    // A subset lists only its own.
    let two = fmu3_bytes(&libraries[..2]).unwrap();
    let page = String::from_utf8(read_entry(&two, DOC_ENTRY).unwrap()).unwrap();
    assert!(page.contains("x86_64-windows") && !page.contains("aarch64-linux"));
    assert!(fmu3_bytes(&libraries[1..]).is_err(), "linux64 comes first");
}

#[test]
fn the_fmi3_archive_goes_beside_the_fmi2_one() {
    let fmi2 = fmu_build::default_fmu_path();
    assert_eq!(
        fmu_build::default_fmu3_path(),
        fmi2.parent().unwrap().join("fmi3").join("EelSwimmer.fmu")
    );
}
