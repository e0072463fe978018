//! The FMU's platforms (docs/cross-compiling.md): which library each one gets,
//! how cargo builds it here and where it goes in the archive.
//!
//! - `linux64`: x86_64 Linux, linked by zig against glibc 2.17 (`cargo zigbuild`,
//!   target `x86_64-unknown-linux-gnu.2.17`) so that it loads on old distributions;
//!   with `--no-cross`, by the host's linker instead (glibc of the build machine).
//! - `win64`, `aarch64-linux`: Debian's Rust (`/usr/bin/rustc`, the version its
//!   `rust-web-src` sources are for) with cargo's build-std, since rustup cannot
//!   add targets here; linkers mingw-w64 and the aarch64 cross gcc.
//! - `darwin64`: build-std for x86_64 and arm64 macOS, linked by zig, merged into
//!   one universal library by cargo-zigbuild; built, never run here.
//!
//! The cross builds use their own target directory, `cross-target` in the tools
//! directory of scripts/install-cross-tools.sh (`$EELSWIMMER_TOOLS`, default
//! `~/.cache/eelswimmer-tools`), outside the clone: the other compiler never
//! invalidates the native build, a fresh clone on a machine that built once reuses
//! the cross-compiled standard libraries (minutes each), and every clone links
//! from the same paths, so the libraries are the same bytes.
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::cdylib::{JSON_MESSAGES, run_cargo, run_cargo_for_library, target_dir, workspace_root};

/// The glibc that the linux64 library is linked against (see docs/cross-compiling.md).
pub const GLIBC_BASELINE: &str = "2.17";
/// Debian's Rust, whose standard library sources (`rust-web-src`) build-std compiles.
const DEBIAN_RUSTC: &str = "/usr/bin/rustc";
const DEBIAN_CARGO: &str = "/usr/bin/cargo";
const INSTALL_SCRIPT: &str = "scripts/install-cross-tools.sh";
/// mingw-w64's import libraries (Debian's gcc-mingw-w64-x86-64).
const MINGW_LIBRARIES: &str = "/usr/x86_64-w64-mingw32/lib";

/// An FMI 2.0 platform of the FMU, in the archive's order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Platform {
    Linux64,
    Win64,
    Aarch64Linux,
    Darwin64,
}

impl Platform {
    pub const ALL: [Platform; 4] = [
        Platform::Linux64,
        Platform::Win64,
        Platform::Aarch64Linux,
        Platform::Darwin64,
    ];

    /// The folder under `binaries/`. FMI 2.0 names linux64, win64 and darwin64;
    /// it has no name for 64-bit Arm Linux, so that one takes FMI 3.0's platform
    /// tuple, which fmpy and FMI Library use for FMI 3 (docs/cross-compiling.md).
    pub fn name(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Aarch64Linux => "aarch64-linux",
            Platform::Darwin64 => "darwin64",
        }
    }

    pub fn parse(name: &str) -> Result<Platform, String> {
        Platform::ALL
            .into_iter()
            .find(|p| p.name() == name)
            .ok_or_else(|| {
                let known: Vec<&str> = Platform::ALL.iter().map(|p| p.name()).collect();
                format!("unknown platform {name:?} (known: {})", known.join(", "))
            })
    }

    fn extension(self) -> &'static str {
        match self {
            Platform::Linux64 | Platform::Aarch64Linux => "so",
            Platform::Win64 => "dll",
            Platform::Darwin64 => "dylib",
        }
    }

    /// The library's path inside the .fmu.
    pub fn entry(self) -> String {
        format!("binaries/{}/EelSwimmer.{}", self.name(), self.extension())
    }

    /// The folders of the FMI 3.0 archive (`<arch>-<os>`, FMI 3.0 section
    /// 2.5.1.1) that hold this library: the same build serves both archives.
    /// FMI 3 has no folder for a universal macOS library, so the one universal
    /// build goes into both of its architectures' folders.
    pub fn fmi3_folders(self) -> &'static [&'static str] {
        match self {
            Platform::Linux64 => &["x86_64-linux"],
            Platform::Win64 => &["x86_64-windows"],
            Platform::Aarch64Linux => &["aarch64-linux"],
            Platform::Darwin64 => &["aarch64-darwin", "x86_64-darwin"],
        }
    }

    /// The library's paths inside the FMI 3.0 .fmu.
    pub fn fmi3_entries(self) -> Vec<String> {
        self.fmi3_folders()
            .iter()
            .map(|folder| format!("binaries/{folder}/EelSwimmer.{}", self.extension()))
            .collect()
    }

    /// The platform's row in the FMU's documentation: what runs it and how it was tested.
    fn documentation(self, how: Linkage) -> &'static str {
        match (self, how) {
            (Platform::Linux64, Linkage::Pinned) => {
                "x86_64 Linux, glibc 2.17 or later; tested by the project on Debian 12 (fmpy, libcosim, fmi-sim, a C importer)"
            }
            (Platform::Linux64, Linkage::Host) => {
                "x86_64 Linux, linked against the build machine's glibc (needs that version or later); tested by the project on Debian 12"
            }
            (Platform::Win64, _) => {
                "x86_64 Windows (10 or later); tested by the project under wine with a C importer built by mingw-w64"
            }
            (Platform::Aarch64Linux, _) => {
                "64-bit Arm Linux, glibc 2.17 or later; tested by the project under qemu-aarch64 with a C importer"
            }
            (Platform::Darwin64, _) => {
                "macOS, universal (x86_64 from 10.12, arm64 from 11.0); built but never run by the project (untested)"
            }
        }
    }
}

/// How the linux64 library is linked: zig with the glibc baseline, or the host's gcc.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Linkage {
    Pinned,
    Host,
}

/// What fmu-build is asked to build.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Selection {
    pub platforms: Vec<Platform>,
    pub linux64: Linkage,
}

impl Selection {
    /// Every platform, linux64 pinned to the glibc baseline.
    pub fn all() -> Selection {
        Selection {
            platforms: Platform::ALL.to_vec(),
            linux64: Linkage::Pinned,
        }
    }

    /// `--no-cross`: linux64 alone, linked by the host's toolchain (no zig needed).
    pub fn host_only() -> Selection {
        Selection {
            platforms: vec![Platform::Linux64],
            linux64: Linkage::Host,
        }
    }

    /// `--targets a,b,c`: linux64 must be among them (the default experiment runs it).
    pub fn parse_list(list: &str) -> Result<Selection, String> {
        let mut platforms = list
            .split(',')
            .map(|s| Platform::parse(s.trim()))
            .collect::<Result<Vec<_>, _>>()?;
        platforms.sort();
        platforms.dedup();
        if !platforms.contains(&Platform::Linux64) {
            return Err(format!(
                "--targets {list:?} lacks linux64, which is always built (the default experiment runs it)"
            ));
        }
        Ok(Selection {
            platforms,
            linux64: Linkage::Pinned,
        })
    }

    /// The platforms left out, for the loud line that says so.
    pub fn skipped(&self) -> Vec<Platform> {
        Platform::ALL
            .into_iter()
            .filter(|p| !self.platforms.contains(p))
            .collect()
    }
}

/// One platform's library, built.
pub struct Library {
    pub platform: Platform,
    pub linkage: Linkage,
    pub bytes: Vec<u8>,
}

impl Library {
    pub fn entry(&self) -> String {
        self.platform.entry()
    }
}

/// Builds every selected platform's library, in archive order.
pub fn build(selection: &Selection) -> Result<Vec<Library>, String> {
    selection
        .platforms
        .iter()
        .map(|&p| {
            let linkage = if p == Platform::Linux64 {
                selection.linux64
            } else {
                Linkage::Pinned
            };
            let path = build_one(p, linkage)?;
            let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            Ok(Library {
                platform: p,
                linkage,
                bytes,
            })
        })
        .collect()
}

fn build_one(platform: Platform, linkage: Linkage) -> Result<PathBuf, String> {
    match (platform, linkage) {
        (Platform::Linux64, Linkage::Host) => crate::cdylib::build_release_cdylib(),
        (Platform::Linux64, Linkage::Pinned) => build_linux64_pinned(),
        (Platform::Win64, _) => build_win64(),
        (Platform::Aarch64Linux, _) => build_aarch64_linux(),
        (Platform::Darwin64, _) => build_darwin_universal(),
    }
}

/// The tools directory of scripts/install-cross-tools.sh.
fn tools_dir() -> PathBuf {
    std::env::var_os("EELSWIMMER_TOOLS")
        .map(PathBuf::from)
        .unwrap_or_else(|| home().join(".cache").join("eelswimmer-tools"))
}

/// The zig venv of scripts/install-cross-tools.sh.
fn tools_bin() -> PathBuf {
    tools_dir().join("zig-venv").join("bin")
}

fn home() -> PathBuf {
    std::env::var_os("HOME")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/"))
}

/// Fails, naming the install script and `--no-cross`, unless `path` exists.
fn require(path: &Path, what: &str) -> Result<(), String> {
    if path.exists() {
        return Ok(());
    }
    Err(format!(
        "{what} not found at {}: run {INSTALL_SCRIPT} once on this machine, or build linux64 alone with --no-cross",
        path.display()
    ))
}

/// PATH with the zig venv first: cargo-zigbuild finds zig as `python3 -m ziglang`.
fn path_with_tools() -> std::ffi::OsString {
    let mut dirs = vec![tools_bin()];
    if let Some(path) = std::env::var_os("PATH") {
        dirs.extend(std::env::split_paths(&path));
    }
    std::env::join_paths(dirs).expect("PATH entries hold no separator")
}

/// A cargo-zigbuild command run by `cargo` (the one that runs us, or Debian's).
fn zigbuild(cargo: &std::ffi::OsStr) -> Result<Command, String> {
    let zigbuild = tools_bin().join("cargo-zigbuild");
    require(&zigbuild, "cargo-zigbuild")?;
    let mut cmd = Command::new(zigbuild);
    cmd.arg("zigbuild")
        .env("PATH", path_with_tools())
        .env("CARGO", cargo);
    Ok(cmd)
}

/// `cargo build` arguments shared by every platform's library.
fn library_args(cmd: &mut Command, target: &str, target_dir: &Path) {
    cmd.current_dir(workspace_root())
        .args(["--release", "-p", "eelswimmer", "--lib", "--target", target])
        .arg("--target-dir")
        .arg(target_dir)
        .arg(JSON_MESSAGES);
}

/// Debian's compiler with build-std: the standard library is compiled from
/// /usr/lib/rustlib/src/rust for the target.
fn with_build_std(cmd: &mut Command) -> Result<(), String> {
    require(
        Path::new(DEBIAN_RUSTC),
        "Debian's rustc (package rustc-web)",
    )?;
    require(
        Path::new("/usr/lib/rustlib/src/rust/library/Cargo.lock"),
        "the standard library's sources (package rust-web-src)",
    )?;
    cmd.arg("-Zbuild-std=std,panic_unwind")
        .env("RUSTC", DEBIAN_RUSTC)
        .env("RUSTC_BOOTSTRAP", "1")
        .env_remove("RUSTUP_TOOLCHAIN")
        .env_remove("RUSTC_WRAPPER");
    Ok(())
}

fn cross_target_dir() -> PathBuf {
    tools_dir().join("cross-target")
}

/// linux64 linked by zig against the glibc baseline, with the toolchain that runs us.
fn build_linux64_pinned() -> Result<PathBuf, String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = zigbuild(&cargo)?;
    library_args(
        &mut cmd,
        &format!("x86_64-unknown-linux-gnu.{GLIBC_BASELINE}"),
        &target_dir().join("fmu-build"),
    );
    run_cargo_for_library(cmd, "so")
}

/// win64 with build-std, Debian's cargo and rustc, linked by mingw-w64. Two link
/// arguments keep the DLL the same bytes wherever the clone is: ld would write the
/// link time into its header, and it orders the import tables by the paths of the
/// import libraries, some in the target directory (std's raw-dylib ones), the
/// others mingw's in /usr; mingw's are therefore reached through a link inside the
/// target directory, searched first. `cargo rustc` passes them to the library
/// alone (in RUSTFLAGS they would rebuild std).
fn build_win64() -> Result<PathBuf, String> {
    require(
        Path::new(DEBIAN_CARGO),
        "Debian's cargo (package cargo-web)",
    )?;
    let mingw_lib = mingw_libraries_in_target_dir()?;
    let mut cmd = Command::new(DEBIAN_CARGO);
    cmd.arg("rustc");
    library_args(&mut cmd, "x86_64-pc-windows-gnu", &cross_target_dir());
    with_build_std(&mut cmd)?;
    cmd.env(
        "CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER",
        "x86_64-w64-mingw32-gcc",
    )
    .args(["--", "-C", "link-arg=-Wl,--no-insert-timestamp", "-C"])
    .arg(format!("link-arg=-L{}", mingw_lib.display()));
    run_cargo_for_library(cmd, "dll")
}

/// `<cross target dir>/mingw-lib`, a symbolic link to mingw-w64's libraries.
fn mingw_libraries_in_target_dir() -> Result<PathBuf, String> {
    let mingw = Path::new(MINGW_LIBRARIES);
    require(
        &mingw.join("libkernel32.a"),
        "mingw-w64 (package gcc-mingw-w64-x86-64)",
    )?;
    let link = cross_target_dir().join("mingw-lib");
    if std::fs::read_link(&link).ok().as_deref() != Some(mingw) {
        let _ = std::fs::remove_file(&link);
        std::fs::create_dir_all(cross_target_dir())
            .and_then(|()| std::os::unix::fs::symlink(mingw, &link))
            .map_err(|e| format!("{}: {e}", link.display()))?;
    }
    Ok(link)
}

/// aarch64 Linux, linked by zig against the same glibc baseline as linux64.
fn build_aarch64_linux() -> Result<PathBuf, String> {
    let mut cmd = zigbuild(DEBIAN_CARGO.as_ref())?;
    library_args(
        &mut cmd,
        &format!("aarch64-unknown-linux-gnu.{GLIBC_BASELINE}"),
        &cross_target_dir(),
    );
    with_build_std(&mut cmd)?;
    run_cargo_for_library(cmd, "so")
}

/// x86_64 and arm64 macOS in one universal library. Debian has no rust-objcopy,
/// so cargo's default strip of release builds is turned off; the install name
/// lets importers load the library from wherever the FMU was unpacked. No
/// MACOSX_DEPLOYMENT_TARGET: it would apply to both slices, and zig has no
/// libSystem for arm64 below 11.0; rustc's defaults are 10.12 and 11.0.
fn build_darwin_universal() -> Result<PathBuf, String> {
    let mut cmd = zigbuild(DEBIAN_CARGO.as_ref())?;
    library_args(&mut cmd, "universal2-apple-darwin", &cross_target_dir());
    with_build_std(&mut cmd)?;
    cmd.env("CARGO_PROFILE_RELEASE_STRIP", "false")
        .env_remove("MACOSX_DEPLOYMENT_TARGET")
        .env(
            "CARGO_TARGET_X86_64_APPLE_DARWIN_RUSTFLAGS",
            "-C link-arg=-Wl,-install_name,@rpath/EelSwimmer.dylib",
        )
        .env(
            "CARGO_TARGET_AARCH64_APPLE_DARWIN_RUSTFLAGS",
            "-C link-arg=-Wl,-install_name,@rpath/EelSwimmer.dylib",
        );
    // cargo reports the two slices; cargo-zigbuild merges them afterwards.
    run_cargo(cmd, "dylib")?;
    let universal = cross_target_dir().join("universal2-apple-darwin/release/libeelswimmer.dylib");
    require(
        &universal,
        "the universal library that cargo-zigbuild writes",
    )?;
    Ok(universal)
}

/// The interfaces of each archive and how they are tested (the same text in
/// both archives' pages, so a reader of either knows of the other).
const INTERFACES_HTML: &str = "<h2>Interfaces</h2>\n<ul>\n\
<li><code>EelSwimmer.fmu</code>: FMI 2.0 Co-Simulation and Model Exchange (67 continuous \
states, one event indicator, exact directional derivatives), one binary per platform. \
Tested with fmpy (Co-Simulation; Model Exchange with CVode and Euler), libcosim and \
fmi-sim (Co-Simulation), and the project's C and Rust importers.</li>\n\
<li><code>fmi3/EelSwimmer.fmu</code>: FMI 3.0 Co-Simulation and Model Exchange from the same \
binaries (each exports the <code>fmi2...</code> and the <code>fmi3...</code> functions), \
under FMI 3.0's platform folders, with <code>torque.*</code> as arrays and the event \
indicator as the variable <code>event.cycle_sample</code>. Tested with fmpy (Co-Simulation; \
Model Exchange with CVode and Euler, the same numbers as FMI 2 Model Exchange), the \
project's Rust importer and, for Co-Simulation, its C importer on every runnable platform \
(bit-identical to FMI 2). fmi-sim 0.7.0 cannot read FMI 3 array variables.</li>\n</ul>\n";

/// The documentation's Interfaces and Platforms sections of the FMI 2.0
/// archive: exactly the libraries in it.
pub fn platforms_html(libraries: &[Library]) -> String {
    INTERFACES_HTML.to_owned() + &platforms_table(libraries, |p| vec![p.entry()])
}

/// The same for the FMI 3.0 archive, under its folder names.
pub fn platforms_html3(libraries: &[Library]) -> String {
    INTERFACES_HTML.to_owned() + &platforms_table(libraries, Platform::fmi3_entries)
}

fn platforms_table(libraries: &[Library], entries: impl Fn(Platform) -> Vec<String>) -> String {
    let mut html = String::from(
        "<h2>Platforms</h2>\n<table>\n<tr><th>folder</th><th>library</th><th>runs on</th></tr>\n",
    );
    for lib in libraries {
        for entry in entries(lib.platform) {
            let folder = entry.rsplit_once('/').map_or(entry.as_str(), |(f, _)| f);
            html.push_str(&format!(
                "<tr><td><code>{folder}</code></td><td><code>{entry}</code></td><td>{}</td></tr>\n",
                lib.platform.documentation(lib.linkage)
            ));
        }
    }
    html.push_str("</table>\n");
    html
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_platform_parses_back_from_its_name() {
        for p in Platform::ALL {
            assert_eq!(Platform::parse(p.name()), Ok(p));
        }
        let err = Platform::parse("linux32").unwrap_err();
        assert!(
            err.contains("linux32") && err.contains("aarch64-linux"),
            "{err}"
        );
    }

    #[test]
    fn a_target_list_is_sorted_into_archive_order_and_needs_linux64() {
        let s = Selection::parse_list("win64, linux64,win64").unwrap();
        assert_eq!(s.platforms, [Platform::Linux64, Platform::Win64]);
        assert_eq!(s.skipped(), [Platform::Aarch64Linux, Platform::Darwin64]);
        let err = Selection::parse_list("win64").unwrap_err();
        assert!(err.contains("linux64"), "{err}");
        assert!(Selection::parse_list("linux64,beos").is_err());
    }

    #[test]
    fn entries_follow_the_fmi_layout() {
        let entries: Vec<String> = Platform::ALL.iter().map(|p| p.entry()).collect();
        assert_eq!(
            entries,
            [
                "binaries/linux64/EelSwimmer.so",
                "binaries/win64/EelSwimmer.dll",
                "binaries/aarch64-linux/EelSwimmer.so",
                "binaries/darwin64/EelSwimmer.dylib",
            ]
        );
        assert_eq!(Platform::Linux64.entry(), crate::archive::SO_ENTRY);
        let fmi3: Vec<String> = Platform::ALL
            .iter()
            .flat_map(|p| p.fmi3_entries())
            .collect();
        assert_eq!(
            fmi3,
            [
                "binaries/x86_64-linux/EelSwimmer.so",
                "binaries/x86_64-windows/EelSwimmer.dll",
                "binaries/aarch64-linux/EelSwimmer.so",
                "binaries/aarch64-darwin/EelSwimmer.dylib",
                "binaries/x86_64-darwin/EelSwimmer.dylib",
            ]
        );
        assert_eq!(Platform::Linux64.fmi3_entries(), [crate::fmi3::SO_ENTRY]);
    }
}
