//! Builds target/fmu/EelSwimmer.fmu, then loads it and runs its default experiment.
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use eelswimmer::fmu::variables::DEFAULT_EXPERIMENT;
use fmu_build::cross_check::Version;
use fmu_build::runner::{LoadedFmu, Summary, run_experiment};
use fmu_build::targets::{GLIBC_BASELINE, Linkage, Selection};

/// Build EelSwimmer.fmu (release library, modelDescription.xml, documentation),
/// then load the packaged FMU and run its default experiment through the FMI C API.
#[derive(Parser)]
struct Args {
    /// Package only; do not run the default experiment.
    #[arg(long)]
    no_run: bool,
    /// Where to write the FMU [default: target/fmu/EelSwimmer.fmu].
    #[arg(long, value_name = "PATH")]
    out: Option<PathBuf>,
    /// The platforms to build, comma-separated, linux64 among them
    /// [default: linux64,win64,aarch64-linux,darwin64]. The cross builds need
    /// scripts/install-cross-tools.sh run once on the machine.
    #[arg(long, value_name = "LIST", conflicts_with = "no_cross")]
    targets: Option<String>,
    /// Build linux64 alone, with the host's linker (the build machine's glibc), no zig.
    #[arg(long)]
    no_cross: bool,
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-build: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: Args) -> Result<(), String> {
    let out = args.out.unwrap_or_else(fmu_build::default_fmu_path);
    let selection = selection(args.no_cross, args.targets.as_deref())?;
    announce_skipped(&selection);
    let clock = Instant::now();
    let fmu = fmu_build::build_and_package_for(&out, &selection)?;
    let built: Vec<&str> = selection.platforms.iter().map(|p| p.name()).collect();
    println!(
        "packaged {} ({} bytes; binaries for {}) in {:.2} s",
        out.display(),
        fmu.len(),
        built.join(", "),
        clock.elapsed().as_secs_f64()
    );
    let fmu3_path = fmu_build::fmi3::path_beside(&out);
    println!("packaged {}", fmu3_path.display());
    let fmu3 = std::fs::read(&fmu3_path).map_err(|e| format!("{}: {e}", fmu3_path.display()))?;
    for (bytes, version) in [(&fmu, Version::Fmi2), (&fmu3, Version::Fmi3)] {
        let cross_check = fmu_build::cross_check::write(&cross_check_root(), bytes, version)?;
        println!("cross-check folder {}", cross_check.display());
    }
    announce_skipped(&selection);
    if args.no_run {
        return Ok(());
    }
    let loaded = LoadedFmu::open(&fmu)?;
    let (start, stop, step) = DEFAULT_EXPERIMENT;
    let summary = run_experiment(&loaded, start, stop, step)?;
    print_summary(&summary);
    Ok(())
}

/// target/cross-check (fmus/2.0/cs/linux64/... and fmus/3.0/cs/x86_64-linux/... below it).
fn cross_check_root() -> PathBuf {
    fmu_build::cdylib::target_dir().join("cross-check")
}

fn selection(no_cross: bool, targets: Option<&str>) -> Result<Selection, String> {
    match (no_cross, targets) {
        (true, _) => Ok(Selection::host_only()),
        (false, Some(list)) => Selection::parse_list(list),
        (false, None) => Ok(Selection::all()),
    }
}

/// Left-out platforms are said out loud, at the start and again at the end.
fn announce_skipped(selection: &Selection) {
    let skipped: Vec<&str> = selection.skipped().iter().map(|p| p.name()).collect();
    if !skipped.is_empty() {
        eprintln!(
            "fmu-build: NOT building {} (the FMU will hold no binaries for {})",
            skipped.join(", "),
            if skipped.len() == 1 { "it" } else { "them" }
        );
    }
    if selection.linux64 == Linkage::Host {
        eprintln!(
            "fmu-build: --no-cross: linux64 is linked against this machine's glibc, not glibc {GLIBC_BASELINE}"
        );
    }
}

fn print_summary(s: &Summary) {
    println!(
        "default experiment through the FMU: 0 to {} s, {} steps, wall time {:.1} ms",
        s.stop_time,
        s.steps,
        s.wall_time.as_secs_f64() * 1e3
    );
    println!(
        "  final head position   x = {:.4} m, y = {:.4} m",
        s.head_x, s.head_y
    );
    println!(
        "  last cycle (of {})     mean speed {:.4} m/s = {:.4} L/s, efficiency eta_f {:.4}, Strouhal {:.4}",
        s.cycles, s.mean_speed, s.mean_speed_body_lengths, s.efficiency, s.strouhal
    );
}
