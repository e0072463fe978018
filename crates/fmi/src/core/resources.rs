//! The FMU's resources folder as the importer names it at instantiation: FMI 2
//! passes fmuResourceLocation, a URI (FMI 2.0 section 2.1.5: "file:///C:/a/b",
//! "file:/a/b" or "file://host/a/b", percent-encoded), FMI 3 passes resourcePath,
//! a native path (FMI 3.0 section 2.3.1). Either may be NULL or unusable: the
//! FMU needs its resources only for what the model reads from them, so a bad
//! location is kept as the reason and reported only when a resource is asked for.
use std::path::PathBuf;

use super::model::Resources;

/// FMI 2's fmuResourceLocation as a local directory.
pub fn from_uri(location: Option<&str>) -> Resources {
    let uri = location.ok_or("the importer gave no fmuResourceLocation (NULL)")?;
    let not_local = || format!("fmuResourceLocation '{uri}' is not a local file URI");
    let rest = uri
        .strip_prefix("file:")
        .or_else(|| uri.strip_prefix("FILE:"))
        .ok_or_else(not_local)?;
    // "file:///p" and "file://localhost/p" name /p; "file:/p" too; another host is remote.
    let path = match rest.strip_prefix("//") {
        Some(authority_and_path) => {
            let slash = authority_and_path.find('/').ok_or_else(not_local)?;
            let (host, path) = authority_and_path.split_at(slash);
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return Err(not_local());
            }
            path
        }
        None => rest,
    };
    let decoded = percent_encoding::percent_decode_str(path)
        .decode_utf8()
        .map_err(|_| format!("fmuResourceLocation '{uri}' does not decode to UTF-8"))?;
    Ok(native(&decoded))
}

/// "/C:/a" names C:/a on Windows; elsewhere the path is kept as it is.
fn native(path: &str) -> PathBuf {
    let bytes = path.as_bytes();
    let windows_drive = cfg!(windows)
        && bytes.len() >= 3
        && bytes[0] == b'/'
        && bytes[1].is_ascii_alphabetic()
        && bytes[2] == b':';
    PathBuf::from(if windows_drive { &path[1..] } else { path })
}

/// FMI 3's resourcePath.
pub fn from_path(path: Option<&str>) -> Resources {
    match path {
        Some(p) if !p.is_empty() => Ok(PathBuf::from(p)),
        _ => Err("the importer gave no resourcePath (NULL or empty)".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_become_local_paths() {
        for (uri, path) in [
            ("file:///tmp/fmu/resources", "/tmp/fmu/resources"),
            ("file:///tmp/fmu/resources/", "/tmp/fmu/resources/"),
            ("file:/tmp/fmu/resources", "/tmp/fmu/resources"),
            ("file://localhost/tmp/a%20b/resources", "/tmp/a b/resources"),
        ] {
            assert_eq!(from_uri(Some(uri)), Ok(PathBuf::from(path)), "{uri}");
        }
    }

    #[test]
    fn other_locations_are_kept_as_the_reason() {
        for uri in [
            "http://example.org/r",
            "not a URI at all",
            "file://server/share/r",
        ] {
            let e = from_uri(Some(uri)).unwrap_err();
            assert!(e.contains(uri) && e.contains("not a local file URI"), "{e}");
        }
        assert!(from_uri(None).unwrap_err().contains("NULL"));
        assert!(from_path(Some("")).is_err());
        assert_eq!(from_path(Some("/r/")), Ok(PathBuf::from("/r/")));
    }
}
