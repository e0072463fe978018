//! `body.profile` through the FMI 2 C API of the packaged FMU (docs/model.md §2.4):
//! the String round trip (set, get, FMU state save, restore and serialisation),
//! a shipped profile found through fmuResourceLocation, bad tables refused at
//! fmi2ExitInitializationMode with the file, the line and the problem, and the
//! instance usable again after a reset.
mod common;

use std::ffi::{CString, c_char, c_int};
use std::path::{Path, PathBuf};

use common::*;

/// The packaged FMU unpacked into a fresh directory; its `resources` folder.
fn unpacked_resources() -> PathBuf {
    let fmu = packaged_fmu();
    let file = std::fs::File::open(&fmu).unwrap_or_else(|e| panic!("{}: {e}", fmu.display()));
    let mut archive = zip::ZipArchive::new(file).expect("the FMU is a zip archive");
    let dir = scratch_dir("unpacked");
    archive.extract(&dir).expect("unpack the FMU");
    dir.join("resources")
}

fn scratch_dir(what: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "eelswimmer-profile-{what}-{}-{:?}",
        std::process::id(),
        std::thread::current().id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A co-simulation instance told that its resources are at `resources` (a file URI).
fn instance_with_resources(resources: &Path) -> Instance {
    instance_of_type_with_resources(CO_SIMULATION, resources)
}

/// An instance of `fmu_type` told that its resources are at `resources`.
fn instance_of_type_with_resources(fmu_type: c_int, resources: &Path) -> Instance {
    let log = Box::new(Log::default());
    let callbacks = callbacks_for(&log);
    let name = CString::new("eel").unwrap();
    let guid = CString::new(guid()).unwrap();
    // A space in the path would be %20 in the URI; the temporary folders have none.
    let uri = CString::new(format!("file://{}", resources.display())).unwrap();
    // SAFETY: valid strings and callbacks for the call.
    let c = unsafe {
        (api().fmi2Instantiate)(
            name.as_ptr(),
            fmu_type,
            guid.as_ptr(),
            uri.as_ptr(),
            &callbacks,
            0,
            0,
        )
    };
    assert!(!c.is_null(), "fmi2Instantiate failed: {}", log.dump());
    Instance { c, log }
}

fn profile() -> Vr {
    vr("body.profile")
}

fn initialise(inst: &Instance) -> Status {
    assert_eq!(inst.setup(0.0, None), OK);
    assert_eq!(inst.enter_init(), OK);
    inst.exit_init()
}

/// Nose position after `seconds` of the default gait.
fn swim(inst: &Instance, seconds: f64) -> (f64, f64) {
    let h = 0.05;
    let n = (seconds / h).round() as usize;
    for k in 0..n {
        assert_eq!(inst.do_step(k as f64 * h, h), OK, "{}", inst.log.dump());
    }
    let xy = inst.reals(&[vr("head.x"), vr("head.y")]);
    (xy[0], xy[1])
}

/// An instance in initialisation mode, where FMI 2 allows both get and set.
fn initialising() -> Instance {
    let inst = Instance::new();
    assert_eq!(inst.setup(0.0, None), OK);
    assert_eq!(inst.enter_init(), OK);
    inst
}

#[test]
fn the_string_is_set_read_back_and_saved_with_the_fmu_state() {
    let inst = initialising();
    assert_eq!(
        inst.get_string(&[profile()]),
        (OK, vec![Some(String::new())]),
        "{}",
        inst.log.dump()
    );
    assert_eq!(inst.set_string(&[profile()], &["anguilliform"]), OK);
    let (s, got) = inst.get_string(&[profile(), profile()]);
    assert_eq!(s, OK);
    assert_eq!(got, vec![Some("anguilliform".into()); 2]);
    let (s, saved) = inst.get_state();
    assert_eq!(s, OK);
    let (s, bytes) = inst.serialize(saved);
    assert_eq!(s, OK);
    assert_eq!(inst.set_string(&[profile()], &["/some/other.csv"]), OK);
    assert_eq!(inst.set_state(saved), OK, "{}", inst.log.dump());
    assert_eq!(
        inst.get_string(&[profile()]).1,
        vec![Some("anguilliform".into())]
    );
    assert_eq!(inst.set_string(&[profile()], &[""]), OK);
    let (s, restored) = inst.deserialize(&bytes);
    assert_eq!(s, OK);
    assert_eq!(inst.set_state(restored), OK);
    assert_eq!(
        inst.get_string(&[profile()]).1,
        vec![Some("anguilliform".into())]
    );
    inst.free_state(saved);
    inst.free_state(restored);
}

#[test]
fn null_non_utf8_and_unknown_strings_are_refused_and_change_nothing() {
    let inst = initialising();
    assert_eq!(inst.set_string(&[profile()], &["kept"]), OK);
    let good = CString::new("changed").unwrap();
    let bad_bytes: &[u8] = b"caf\xe9\0";
    let cases: [(Vec<Vr>, Vec<*const c_char>, &str); 3] = [
        (
            vec![profile(), profile()],
            vec![good.as_ptr(), std::ptr::null()],
            "value[1] (value reference 41) is NULL",
        ),
        (
            vec![profile()],
            vec![bad_bytes.as_ptr().cast()],
            "not valid UTF-8",
        ),
        (
            vec![profile(), 9999],
            vec![good.as_ptr(), good.as_ptr()],
            "unknown String value reference 9999",
        ),
    ];
    for (vrs, values, message) in cases {
        inst.log.clear();
        assert_eq!(inst.set_string_raw(&vrs, &values), ERROR);
        assert!(inst.log.contains(message), "{message}: {}", inst.log.dump());
        assert_eq!(inst.get_string(&[profile()]).1, vec![Some("kept".into())]);
    }
    let (s, _) = inst.get_string(&[vr("body.length")]);
    assert_eq!(s, ERROR, "body.length is a Real, not a String");
    assert!(inst.log.contains("unknown String value reference 1"));
}

/// Model exchange is told where the resources are too (both fmuTypes go through
/// one constructor): the shipped profile loads and gives another body.
#[test]
fn a_shipped_profile_loads_through_model_exchange_as_through_co_simulation() {
    let resources = unpacked_resources();
    let tabulated = instance_of_type_with_resources(MODEL_EXCHANGE, &resources);
    assert_eq!(tabulated.set_string(&[profile()], &["anguilliform"]), OK);
    assert_eq!(initialise(&tabulated), OK, "{}", tabulated.log.dump());
    let parametric = instance_of_type_with_resources(MODEL_EXCHANGE, &resources);
    assert_eq!(initialise(&parametric), OK);
    use eelswimmer::fmu::exchange::{FIRST_DERIVATIVE, STATES};
    let derivatives: Vec<Vr> = (0..STATES as Vr).map(|i| FIRST_DERIVATIVE + i).collect();
    let dx = |inst: &Instance| inst.get_real(&derivatives).1;
    assert_ne!(
        dx(&tabulated),
        dx(&parametric),
        "the profile shapes the body"
    );
}

#[test]
fn a_shipped_profile_is_found_in_the_resources_and_swims() {
    let resources = unpacked_resources();
    let parametric = instance_with_resources(&resources);
    assert_eq!(initialise(&parametric), OK);
    let (x0, y0) = swim(&parametric, 3.0);
    let tabulated = instance_with_resources(&resources);
    assert_eq!(tabulated.set_string(&[profile()], &["anguilliform"]), OK);
    assert_eq!(initialise(&tabulated), OK, "{}", tabulated.log.dump());
    let (x, y) = swim(&tabulated, 3.0);
    let distance = (x * x + y * y).sqrt();
    assert!(
        distance > 0.3,
        "the anguilliform body swam {distance} m in 3 s"
    );
    assert!(
        (x - x0).abs() > 1e-3,
        "a different body swims differently: {x} vs {x0} ({y} {y0})"
    );
    // A fixed parameter: refused once initialised, the value kept.
    assert_eq!(tabulated.set_string(&[profile()], &[""]), ERROR);
    assert!(
        tabulated.log.contains("fixed parameter"),
        "{}",
        tabulated.log.dump()
    );
    assert_eq!(
        tabulated.get_string(&[profile()]).1,
        vec![Some("anguilliform".into())]
    );
}

#[test]
fn a_file_profile_is_read_from_its_path() {
    let dir = scratch_dir("file");
    let path = dir.join("paper_default.csv");
    let shipped = unpacked_resources()
        .join("profiles")
        .join("paper_default.csv");
    std::fs::copy(shipped, &path).unwrap();
    let inst = Instance::new();
    assert_eq!(inst.set_string(&[profile()], &[path.to_str().unwrap()]), OK);
    assert_eq!(initialise(&inst), OK, "{}", inst.log.dump());
    let reference = Instance::initialized(None);
    let (x, _) = swim(&inst, 2.0);
    let (x_ref, _) = swim(&reference, 2.0);
    // The default body as a table (crates/physics/tests/profile.rs measures 1e-4).
    assert!((x - x_ref).abs() < 1e-3 * x_ref.abs(), "{x} vs {x_ref}");
}

#[test]
fn a_bad_table_fails_initialisation_naming_the_file_the_line_and_the_problem() {
    let dir = scratch_dir("bad");
    let path = dir.join("unsorted.csv");
    std::fs::write(
        &path,
        "# a comment\ns,half_width,half_height\n0,0,0\n0.6,0.04,0.05\n0.5,0.04,0.05\n1,0.01,0.04\n",
    )
    .unwrap();
    let inst = Instance::new();
    assert_eq!(inst.set_string(&[profile()], &[path.to_str().unwrap()]), OK);
    assert_eq!(initialise(&inst), ERROR);
    let expected = format!("{}, line 5: s = 0.5 does not increase", path.display());
    assert!(inst.log.contains(&expected), "{}", inst.log.dump());
    assert!(
        inst.log.contains("fmi2ExitInitializationMode"),
        "{}",
        inst.log.dump()
    );
    // Usable again: reset (back to the start value), a good value, initialised.
    assert_eq!(inst.reset(), OK);
    assert_eq!(inst.setup(0.0, None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.get_string(&[profile()]).1, vec![Some(String::new())]);
    assert_eq!(inst.set_string(&[profile()], &["paper_default.csv"]), OK);
    assert_eq!(inst.exit_init(), ERROR, "a file that is not there");
    assert_eq!(inst.reset(), OK);
    assert_eq!(inst.set_string(&[profile()], &[""]), OK);
    assert_eq!(initialise(&inst), OK, "{}", inst.log.dump());
}

#[test]
fn a_missing_file_or_an_unknown_name_is_refused_by_name() {
    let resources = unpacked_resources();
    let cases = [
        (
            "/nonexistent/body.csv",
            "/nonexistent/body.csv: cannot read the file",
        ),
        ("salmon", "no shipped profile of that name"),
    ];
    for (value, message) in cases {
        let inst = instance_with_resources(&resources);
        assert_eq!(inst.set_string(&[profile()], &[value]), OK);
        assert_eq!(initialise(&inst), ERROR);
        assert!(inst.log.contains(message), "{value}: {}", inst.log.dump());
        assert!(inst.log.contains("body.profile"), "{}", inst.log.dump());
    }
    // The common harness passes a resource location that does not exist.
    let inst = Instance::new();
    assert_eq!(inst.set_string(&[profile()], &["anguilliform"]), OK);
    assert_eq!(initialise(&inst), ERROR);
    assert!(inst.log.contains("shipped: none"), "{}", inst.log.dump());
}
