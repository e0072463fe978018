//! Helpers the packaging tests share (each test binary uses a part of them).
#![allow(dead_code)]

use fmu_build::targets::{Library, Linkage, Platform};
use zip::CompressionMethod;

/// An archive's listing: name, compression method and unix mode of each entry.
pub type Listing = [(String, CompressionMethod, Option<u32>)];

/// The names of the profile entries, in the order the archives hold them.
pub fn profile_entry_names() -> Vec<String> {
    fmu_build::profiles::entries()
        .unwrap()
        .into_iter()
        .map(|(n, _)| n)
        .collect()
}

/// Every entry's permissions: rwxr-xr-x where `executable` says so (the
/// libraries), rw-r--r-- for the rest.
pub fn assert_modes(entries: &Listing, executable: impl Fn(&str) -> bool) {
    for (name, _, mode) in entries {
        let expected = if executable(name) { 0o755 } else { 0o644 };
        assert_eq!(mode.map(|m| m & 0o777), Some(expected), "{name}");
    }
}

/// A library for `platform` as the packager receives it.
pub fn pinned_library(platform: Platform, bytes: Vec<u8>) -> Library {
    Library {
        platform,
        linkage: Linkage::Pinned,
        bytes,
    }
}
