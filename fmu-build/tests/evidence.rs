//! The evidence fmu-build puts inside and beside the FMU (docs/evidence.md): the
//! FMI-LS-REF reference results rerun from the archive alone, model.png, the OSP
//! model description and the cross-check folder; for the FMI 3.0 archive too,
//! its references rerun through FMI 3.0 and its own cross-check folder.
use std::sync::OnceLock;

use eelswimmer::fmu::variables::{self, Causality, Variable};
use fmu_build::archive::{listing, read_entry};
use fmu_build::cross_check::Version;
use fmu_build::evidence::{self, Series};
use fmu_build::runner::LoadedFmu;
use fmu_build::runner3::LoadedFmu3;
use fmu_build::targets::{Library, Linkage, Platform};
use fmu_build::{cross_check, icon, osp};

fn shared_library() -> &'static [u8] {
    static SO: OnceLock<Vec<u8>> = OnceLock::new();
    SO.get_or_init(|| {
        let so = fmu_build::cdylib::build_release_cdylib().expect("release build of the library");
        std::fs::read(so).unwrap()
    })
}

fn fmu() -> &'static [u8] {
    static FMU: OnceLock<Vec<u8>> = OnceLock::new();
    FMU.get_or_init(|| fmu_build::fmu_bytes(shared_library()).expect("packaging"))
}

/// The FMI 3.0 archive of the same library.
fn fmu3() -> &'static [u8] {
    static FMU: OnceLock<Vec<u8>> = OnceLock::new();
    FMU.get_or_init(|| {
        let linux64 = Library {
            platform: Platform::Linux64,
            linkage: Linkage::Host,
            bytes: shared_library().to_vec(),
        };
        fmu_build::fmi3::fmu3_bytes(&[linux64]).expect("packaging")
    })
}

fn entry_text_of(fmu: &[u8], path: &str) -> String {
    String::from_utf8(read_entry(fmu, path).unwrap_or_else(|e| panic!("{path}: {e}"))).unwrap()
}

#[test]
fn reference_results_rerun_from_the_fmu_alone_bit_for_bit() {
    let experiments = evidence::archived_experiments(fmu()).unwrap();
    assert_eq!(experiments.len(), 1);
    let loaded = LoadedFmu::open(fmu()).unwrap();
    for x in &experiments {
        let again = evidence::rerun(&loaded, &x.experiment, &x.stimuli, &x.references).unwrap();
        assert_eq!(
            evidence::differences(&again, &x.references),
            Vec::<String>::new()
        );
    }
    let x = &experiments[0];
    assert_eq!(x.experiment, evidence::default_experiment());
    // Every output, every 0.1 s from 0 to 20 s.
    let outputs: Vec<&str> = evidence::reference_variables()
        .iter()
        .map(|v| v.name)
        .collect();
    assert_eq!(x.references.names, outputs);
    assert_eq!(x.references.rows.len(), 201);
    assert_eq!(x.references.rows[200][0], 20.0);
    // The swimmer has swum: the references are not a trivial run.
    let head_x = x.references.column("head.x").unwrap();
    assert!(head_x[200] > 10.0, "head.x at 20 s = {}", head_x[200]);
}

#[test]
fn a_reference_off_by_one_ulp_is_reported_with_its_variable_and_time() {
    let x = evidence::archived_experiments(fmu()).unwrap().remove(0);
    let mut altered = x.references.clone();
    let j = 1 + altered.names.iter().position(|n| n == "head.y").unwrap();
    altered.rows[37][j] = f64::from_bits(altered.rows[37][j].to_bits() + 1);
    let t = altered.rows[37][0];
    assert_eq!(
        evidence::differences(&x.references, &altered),
        vec![format!(
            "head.y at t = {t}: {} vs {}",
            x.references.rows[37][j], altered.rows[37][j]
        )]
    );
}

#[test]
fn stimuli_hold_every_input_at_its_start_value() {
    let x = evidence::archived_experiments(fmu()).unwrap().remove(0);
    let inputs: Vec<&Variable> = variables::variables()
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .collect();
    assert_eq!(
        x.stimuli.names,
        inputs.iter().map(|v| v.name).collect::<Vec<_>>()
    );
    let starts: Vec<f64> = inputs
        .iter()
        .map(|v| variables::start_value(v).unwrap())
        .collect();
    for t in [0.0, 7.3, 20.0] {
        assert_eq!(x.stimuli.values_at(t), starts);
    }
}

fn assert_manifest_names_the_layered_standard_and_files_held_by(fmu: &[u8]) {
    let manifest = entry_text_of(fmu, &evidence::entry(evidence::MANIFEST));
    assert!(manifest.contains(r#"fmi-ls:fmi-ls-name="org.fmi-standard.fmi-ls-ref""#));
    assert!(manifest.contains(r#"fmi-ls:fmi-ls-version="1.0.0-alpha.1""#));
    assert!(manifest.contains(&format!(
        r#"fmi-ls:fmi-ls-description="{}""#,
        evidence::LS_REF_DESCRIPTION
    )));
    let related = evidence::parse_manifest(&manifest).unwrap();
    assert_eq!(related, evidence::related_files());
    // Roles from the schema's list (fmi3LayeredStandardReferenceManifest.xsd).
    let roles = ["experiment/smoke-test", "testcase", "result"];
    let names: Vec<String> = listing(fmu)
        .unwrap()
        .into_iter()
        .map(|(n, _, _)| n)
        .collect();
    for r in &related {
        assert!(roles.contains(&r.role.as_str()), "{}", r.role);
        assert!(
            names.contains(&evidence::entry(&r.source)),
            "{} missing",
            r.source
        );
    }
    assert!(names.iter().any(|n| n == evidence::DOC_ENTRY));
}

#[test]
fn manifest_names_the_layered_standard_and_files_the_archive_holds() {
    assert_manifest_names_the_layered_standard_and_files_held_by(fmu());
}

#[test]
fn the_fmi3_archives_manifest_names_the_layered_standard_and_files_it_holds() {
    assert_manifest_names_the_layered_standard_and_files_held_by(fmu3());
}

/// The FMI 3.0 archive holds its own reference results, recorded through FMI
/// 3.0: a rerun of its experiment through fmi3DoStep with its library gives
/// them bit for bit, and they are the FMI 2.0 archive's (the two interfaces
/// compute the same numbers).
#[test]
fn the_fmi3_archives_reference_results_rerun_through_fmi3_bit_for_bit() {
    let experiments = evidence::archived_experiments(fmu3()).unwrap();
    assert_eq!(experiments.len(), 1);
    let loaded = LoadedFmu3::open(fmu3()).unwrap();
    let x = &experiments[0];
    let again = evidence::rerun(&loaded, &x.experiment, &x.stimuli, &x.references).unwrap();
    assert_eq!(
        evidence::differences(&again, &x.references),
        Vec::<String>::new()
    );
    assert_eq!(x.experiment, evidence::default_experiment());
    assert_eq!(x.references.rows.len(), 201);
    let fmi2 = evidence::archived_experiments(fmu()).unwrap().remove(0);
    assert_eq!(x.experiment, fmi2.experiment);
    assert_eq!(x.stimuli, fmi2.stimuli);
    assert_eq!(
        evidence::differences(&x.references, &fmi2.references),
        Vec::<String>::new()
    );
    // In FMI 3's variables: an array is one column.
    let references = entry_text_of(fmu3(), &evidence::entry(evidence::REFERENCES));
    let header = references.lines().next().unwrap();
    assert!(header.contains(r#","torque.bending","#), "{header}");
    assert!(!header.contains("torque.bending[1]"), "{header}");
    let doc = entry_text_of(fmu3(), evidence::DOC_ENTRY);
    assert!(doc.contains("binaries/x86_64-linux") && doc.contains("fmi3EnterInitializationMode"));
}

/// The check above is no formality: a reference the FMI 3.0 library does not
/// reproduce is reported.
#[test]
fn an_fmi3_reference_off_by_one_ulp_is_reported() {
    let x = evidence::archived_experiments(fmu3()).unwrap().remove(0);
    let mut altered = x.references.clone();
    let j = 1 + altered.names.iter().position(|n| n == "head.x").unwrap();
    altered.rows[150][j] = f64::from_bits(altered.rows[150][j].to_bits() + 1);
    let loaded = LoadedFmu3::open(fmu3()).unwrap();
    let again = evidence::rerun(&loaded, &x.experiment, &x.stimuli, &altered).unwrap();
    assert_eq!(evidence::differences(&again, &altered).len(), 1);
}

#[test]
fn csv_round_trips_bit_for_bit_with_quoted_names() {
    let s = Series {
        names: vec!["a.b".into(), "torque.bending[1]".into()],
        rows: vec![vec![0.0, -0.0, 1e-300], vec![0.1, 1.0 / 3.0, -12345.678]],
    };
    let text = s.to_csv();
    assert!(
        text.starts_with("\"time\",\"a.b\",\"torque.bending[1]\"\n0,"),
        "{text}"
    );
    let back = Series::from_csv(&text).unwrap();
    assert_eq!(evidence::differences(&back, &s), Vec::<String>::new());
    assert!(Series::from_csv("\"t\",\"x\"\n0,1\n").is_err());
}

/// The FMI 3 layout: an array's elements in one column, space-separated, and
/// read back as the elements' columns.
#[test]
fn csv_with_array_columns_round_trips_bit_for_bit() {
    let names: Vec<String> = std::iter::once("head.x".to_owned())
        .chain((1..=9).map(|k| format!("torque.bending[{k}]")))
        .collect();
    let row = |t: f64| -> Vec<f64> { (0..11).map(|k| t + k as f64 / 7.0).collect() };
    let s = Series {
        names,
        rows: vec![row(0.0), row(0.5)],
    };
    let text = s.to_csv_as(evidence::Columns::Arrays);
    let first = text.lines().nth(1).unwrap();
    assert!(
        text.starts_with("\"time\",\"head.x\",\"torque.bending\"\n"),
        "{text}"
    );
    assert_eq!(
        first.split(',').nth(2).unwrap().split(' ').count(),
        9,
        "{first}"
    );
    let back = Series::from_csv(&text).unwrap();
    assert_eq!(back.names, s.names);
    assert_eq!(evidence::differences(&back, &s), Vec::<String>::new());
    assert_eq!(s.to_csv_as(evidence::Columns::Scalars), s.to_csv());
}

#[test]
fn model_png_is_a_128_pixel_icon_of_the_body() {
    let png = read_entry(fmu(), icon::ENTRY).unwrap();
    assert_eq!(png, icon::model_png());
    let decoder = png::Decoder::new(std::io::Cursor::new(png));
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size()];
    let frame = reader.next_frame(&mut pixels).unwrap();
    assert_eq!((frame.width, frame.height), (icon::SIZE, icon::SIZE));
    assert_eq!(frame.color_type, png::ColorType::Rgba);
    let opaque = pixels.chunks(4).filter(|p| p[3] == 255).count();
    let n = (icon::SIZE * icon::SIZE) as usize;
    // A slender body: some pixels, far from all; the corners are transparent.
    assert!(opaque > n / 50 && opaque < n / 4, "{opaque} of {n}");
    assert_eq!(pixels[3], 0);
    assert_eq!(pixels[pixels.len() - 1], 0);
    // No ancillary chunks (time, text): the bytes depend on the drawing alone.
    assert!(reader.info().uncompressed_latin1_text.is_empty());
}

/// The table without the named variables (a planar swimmer's table).
fn table_without(names: &[&str]) -> &'static [Variable] {
    let rows: Vec<Variable> = variables::variables()
        .iter()
        .filter(|v| !names.contains(&v.name))
        .copied()
        .collect();
    Box::leak(rows.into_boxed_slice())
}

fn group_members(xml: &str, group: &str) -> Vec<String> {
    let start = xml.find(&format!("name=\"{group}\">")).unwrap();
    let end = start + xml[start..].find("</").unwrap();
    xml[start..end]
        .split("ref=\"")
        .skip(1)
        .map(|s| s[..s.find('"').unwrap()].to_owned())
        .collect()
}

#[test]
fn osp_groups_list_the_table_variables_with_their_units() {
    let xml = osp::model_description(variables::variables());
    assert!(xml.contains(r#"<OspModelDescription xmlns="http://opensimulationplatform.com/MSMI/OSPModelDescription" version="0.1">"#));
    for g in osp::present_groups(variables::variables()) {
        for v in &g.members {
            let unit = v.unit.map(|u| format!(" unit=\"{u}\"")).unwrap_or_default();
            assert!(xml.contains(&format!("<Variable ref=\"{}\"{unit}/>", v.name)));
            assert!(xml.contains(&format!("<Unit name=\"{}\">", v.unit.unwrap())));
        }
    }
    assert_eq!(
        group_members(&xml, "position"),
        ["head.x", "head.y", "head.z"]
    );
    assert_eq!(
        group_members(&xml, "orientation"),
        ["head.roll", "head.pitch", "head.heading"]
    );
    assert_eq!(
        group_members(&xml, "linear_velocity"),
        ["head.vx", "head.vy", "head.vz"]
    );
    assert_eq!(group_members(&xml, "heading"), ["head.heading"]);
    assert_eq!(group_members(&xml, "turn_command"), ["gait.turn_curvature"]);
    assert_eq!(group_members(&xml, "dive_command"), ["gait.dive_curvature"]);
    assert_eq!(
        group_members(&xml, "water_current"),
        ["water.current_x", "water.current_y", "water.current_z"]
    );
}

#[test]
fn osp_groups_list_only_the_variables_the_table_has() {
    let planar = table_without(&[
        "head.z",
        "head.pitch",
        "head.roll",
        "head.vz",
        "gait.dive_curvature",
        "water.current_x",
        "water.current_y",
        "water.current_z",
    ]);
    let xml = osp::model_description(planar);
    assert_eq!(group_members(&xml, "position"), ["head.x", "head.y"]);
    assert_eq!(
        group_members(&xml, "linear_velocity"),
        ["head.vx", "head.vy"]
    );
    assert!(!xml.contains("dive_command") && !xml.contains("water_current"));
}

fn assert_cross_check_folder_holds(fmu: &[u8], version: Version, path: &str) {
    let root = std::env::temp_dir().join(format!(
        "eelswimmer-xc-test-{}-{version:?}",
        std::process::id()
    ));
    let dir = cross_check::write(&root, fmu, version).unwrap();
    let read = |name: &str| std::fs::read(dir.join(name)).unwrap();
    assert!(dir.ends_with(path), "{}", dir.display());
    assert_eq!(read("EelSwimmer.fmu"), fmu);
    let from_fmu = |f: &str| read_entry(fmu, &evidence::entry(f)).unwrap();
    assert_eq!(read("EelSwimmer_ref.csv"), from_fmu(evidence::REFERENCES));
    assert_eq!(read("EelSwimmer_in.csv"), from_fmu(evidence::STIMULI));
    assert!(read("EelSwimmer_ref.csv").len() < 1_000_000);
    assert_eq!(
        String::from_utf8(read("EelSwimmer_ref.opt")).unwrap(),
        "StartTime, 0\nStopTime, 20\nStepSize, 0.01\nRelTol, 1e-6\n"
    );
    assert!(!read("ReadMe.txt").is_empty());
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn cross_check_folder_holds_the_fmu_and_its_own_reference_files() {
    assert_cross_check_folder_holds(
        fmu(),
        Version::Fmi2,
        "fmus/2.0/cs/linux64/EelSwimmer-fmu-build/0.1.0/EelSwimmer",
    );
}

#[test]
fn the_fmi3_cross_check_folder_holds_the_fmi3_fmu_and_its_own_reference_files() {
    assert_cross_check_folder_holds(
        fmu3(),
        Version::Fmi3,
        "fmus/3.0/cs/x86_64-linux/EelSwimmer-fmu-build/0.1.0/EelSwimmer",
    );
}

#[test]
fn experiments_read_in_either_drafts_form() {
    let attributes = evidence::experiments_xml(&[evidence::default_experiment()]);
    assert_eq!(
        evidence::parse_experiments(&attributes).unwrap(),
        vec![evidence::default_experiment()]
    );
    let child = r#"<Experiments name="x"><Experiment name="a" tolerance="1e-4">
        <TransientSimulation startTime="1" stopTime="3" stepSize="0.5"/>
        <Stimuli source="in.csv"/><References source="ref.csv"/></Experiment></Experiments>"#;
    let e = evidence::parse_experiments(child).unwrap().remove(0);
    assert_eq!((e.start_time, e.stop_time, e.step_size), (1.0, 3.0, 0.5));
    assert_eq!(e.tolerance, Some(1e-4));
    assert_eq!(e.stimuli.as_deref(), Some("in.csv"));
    assert_eq!(e.references.as_deref(), Some("ref.csv"));
}
