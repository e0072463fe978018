//! An FMU with several platforms' libraries: where each goes, in which order, and
//! a documentation that lists exactly the libraries inside (packaging only: the
//! other platforms' libraries here are stand-in bytes, tests/cross/run.sh runs the
//! real ones; linux64's is the real one, since packaging runs it to record the
//! reference results).
mod common;

use common::{assert_modes, pinned_library};
use fmu_build::archive::{DOC_ENTRY, XML_ENTRY, listing, read_entry};
use fmu_build::targets::{Library, Platform};

fn library(platform: Platform) -> Library {
    let bytes = if platform == Platform::Linux64 {
        linux64_library()
    } else {
        format!("library for {}", platform.name()).into_bytes()
    };
    pinned_library(platform, bytes)
}

/// The host's release build of the library, built once for all tests.
fn linux64_library() -> Vec<u8> {
    static LIBRARY: std::sync::OnceLock<Vec<u8>> = std::sync::OnceLock::new();
    LIBRARY
        .get_or_init(|| {
            let path = fmu_build::cdylib::build_release_cdylib().expect("release build");
            std::fs::read(path).expect("built library is readable")
        })
        .clone()
}

fn fmu_of(platforms: &[Platform]) -> Vec<u8> {
    let libraries: Vec<Library> = platforms.iter().map(|&p| library(p)).collect();
    fmu_build::fmu_bytes_for(&libraries).unwrap()
}

fn documentation(fmu: &[u8]) -> String {
    String::from_utf8(read_entry(fmu, DOC_ENTRY).unwrap()).unwrap()
}

#[test]
fn every_library_goes_to_its_platform_folder_after_linux64_with_mode_0755() {
    let fmu = fmu_of(&Platform::ALL);
    let entries = listing(&fmu).unwrap();
    let names: Vec<&str> = entries.iter().map(|(n, _, _)| n.as_str()).collect();
    // The core entries first; the icon and the reference results follow them
    // (fmu-build/tests/evidence.rs checks those).
    assert_eq!(
        names[..6],
        [
            XML_ENTRY,
            "binaries/linux64/EelSwimmer.so",
            "binaries/win64/EelSwimmer.dll",
            "binaries/aarch64-linux/EelSwimmer.so",
            "binaries/darwin64/EelSwimmer.dylib",
            DOC_ENTRY,
        ]
    );
    assert!(names[6..].iter().all(|n| !n.starts_with("binaries/")));
    assert_modes(&entries, |name| name.starts_with("binaries/"));
    for p in Platform::ALL {
        assert_eq!(read_entry(&fmu, &p.entry()).unwrap(), library(p).bytes);
    }
}

#[test]
fn the_documentation_lists_only_the_platforms_inside() {
    let all = documentation(&fmu_of(&Platform::ALL));
    let some = documentation(&fmu_of(&[Platform::Linux64, Platform::Win64]));
    for p in Platform::ALL {
        let row = format!("<code>{}</code>", p.entry());
        assert!(all.contains(&row), "{row} missing from the full FMU's page");
        let inside = matches!(p, Platform::Linux64 | Platform::Win64);
        assert_eq!(
            some.contains(&row),
            inside,
            "{row} in the two-platform page"
        );
    }
    assert!(all.contains("untested"), "darwin64 is said to be untested");
}

#[test]
fn the_linux64_library_must_come_first() {
    let err = fmu_build::fmu_bytes_for(&[library(Platform::Win64)]).unwrap_err();
    assert!(err.contains("linux64"), "{err}");
    assert!(fmu_build::fmu_bytes_for(&[]).is_err());
}

#[test]
fn a_multi_platform_fmu_is_reproducible() {
    assert_eq!(fmu_of(&Platform::ALL), fmu_of(&Platform::ALL));
}
