//! The FMI 3.0 archive: reproducible bytes, its layout, the same library as the
//! FMI 2.0 archive and its documentation page (without the FMI 2 platforms table).
use fmu_build::archive::{listing, read_entry};
use fmu_build::fmi3::{DOC_ENTRY, ENTRIES, ICON_ENTRY, SO_ENTRY, XML_ENTRY, fmu3_bytes};
use model_description::model_description3_xml;

fn shared_library() -> Vec<u8> {
    let path = fmu_build::cdylib::build_release_cdylib().expect("release build of the library");
    std::fs::read(path).expect("built library is readable")
}

#[test]
fn the_fmi3_archive_is_reproducible_and_laid_out_for_fmi3() {
    let so = shared_library();
    let fmu = fmu3_bytes(&so).unwrap();
    assert_eq!(fmu, fmu3_bytes(&so).unwrap(), "same inputs, same bytes");
    let entries = listing(&fmu).unwrap();
    let names: Vec<&str> = entries.iter().map(|(n, _, _)| n.as_str()).collect();
    let profiles: Vec<String> = fmu_build::profiles::entries()
        .unwrap()
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    let mut expected: Vec<&str> = ENTRIES.to_vec();
    expected.extend(profiles.iter().map(String::as_str));
    assert_eq!(names, expected);
    for (name, _, mode) in &entries {
        let expected = if name == SO_ENTRY { 0o755 } else { 0o644 };
        assert_eq!(mode.map(|m| m & 0o777), Some(expected), "{name}");
    }
    assert_eq!(read_entry(&fmu, SO_ENTRY).unwrap(), so);
    assert_eq!(
        read_entry(&fmu, XML_ENTRY).unwrap(),
        model_description3_xml().into_bytes()
    );
    assert_eq!(
        read_entry(&fmu, ICON_ENTRY).unwrap(),
        fmu_build::icon::model_png()
    );
    // The FMI 2 page without its platforms table, whose folder names are FMI 2's.
    let page = fmu_build::docs::index_html(&model_description::ModelDescription::of_fmu());
    assert_eq!(read_entry(&fmu, DOC_ENTRY).unwrap(), page.into_bytes());
}

#[test]
fn the_fmi3_archive_goes_beside_the_fmi2_one() {
    let fmi2 = fmu_build::default_fmu_path();
    assert_eq!(
        fmu_build::default_fmu3_path(),
        fmi2.parent().unwrap().join("fmi3").join("EelSwimmer.fmu")
    );
}
