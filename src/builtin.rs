//! Reading input files, with the defaults built into the binary.
//!
//! Every loader reads through [`read_text`] (or [`read_bytes`]). A path that exists is read as
//! it is; a path that does not exist but is one of the [`BUILT_IN`] default paths (relative to
//! the current directory, compared after removing `.` and `x/..`) gives the text compiled into
//! the binary. So `heelstrike` runs its defaults from any folder, while in the repository the
//! files in `models/` and `gaits/` stay the editable copies.

use crate::error::{Error, Result};
use std::path::{Component, Path, PathBuf};

/// The default inputs, by path relative to the repository root, with their text as built.
pub const BUILT_IN: [(&str, &str); 8] = [
    ("models/so2008.toml", include_str!("../models/so2008.toml")),
    (
        "gaits/paper_ground.toml",
        include_str!("../gaits/paper_ground.toml"),
    ),
    (
        "gaits/paper_treadmill.toml",
        include_str!("../gaits/paper_treadmill.toml"),
    ),
    (
        "gaits/default_strike.toml",
        include_str!("../gaits/default_strike.toml"),
    ),
    ("gaits/walk.toml", include_str!("../gaits/walk.toml")),
    (
        "gaits/reference/winter_normal_gait.csv",
        include_str!("../gaits/reference/winter_normal_gait.csv"),
    ),
    ("models/markers.toml", MARKERS),
    (
        "gaits/strike_bounds.toml",
        include_str!("../gaits/strike_bounds.toml"),
    ),
];

/// The shipped gait trials (binary C3D files), by path relative to the repository root.
pub const BUILT_IN_TRIALS: [(&str, &[u8]); 3] = [
    (
        "gaits/trials/gait-raw.c3d",
        include_bytes!("../gaits/trials/gait-raw.c3d"),
    ),
    (
        "gaits/trials/gait-pig.c3d",
        include_bytes!("../gaits/trials/gait-pig.c3d"),
    ),
    (
        "gaits/trials/Walk1.c3d",
        include_bytes!("../gaits/trials/Walk1.c3d"),
    ),
];
/// The default marker map (`models/markers.toml`, Plug-in-Gait and Helen Hayes names), built in.
pub const MARKERS: &str = include_str!("../models/markers.toml");

/// The shipped trials' paths (the main job's default `--trials`).
pub const SHIPPED_TRIALS: [&str; 3] = [
    BUILT_IN_TRIALS[0].0,
    BUILT_IN_TRIALS[1].0,
    BUILT_IN_TRIALS[2].0,
];

/// Where an input's text came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The file on disk.
    File,
    /// The text built into the binary (no such file).
    BuiltIn,
}

/// `path` without `.` components and with `x/..` pairs removed (lexically; no file-system
/// access), e.g. `gaits/../models/so2008.toml` → `models/so2008.toml`.
fn normalise(path: &Path) -> PathBuf {
    let mut out: Vec<Component> = Vec::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out.iter().collect()
}

/// The built-in text of `path`, if it names one of the [`BUILT_IN`] defaults.
pub fn built_in(path: &Path) -> Option<&'static str> {
    let path = normalise(path);
    BUILT_IN
        .iter()
        .find(|(name, _)| path == Path::new(name))
        .map(|(_, text)| *text)
}

/// The built-in bytes of `path`: a default text or a shipped trial.
fn built_in_bytes(path: &Path) -> Option<&'static [u8]> {
    let trial = || {
        let path = normalise(path);
        BUILT_IN_TRIALS
            .iter()
            .find(|(name, _)| path == Path::new(name))
            .map(|(_, bytes)| *bytes)
    };
    built_in(path).map(str::as_bytes).or_else(trial)
}

/// Whether `path` can be read: it exists, or it is a built-in default.
pub fn exists(path: &Path) -> bool {
    path.exists() || built_in_bytes(path).is_some()
}

/// The bytes of `file`, and where they came from: the file if it exists, else the built-in
/// text of a default path; [`Error::Read`] otherwise.
pub fn read_bytes(file: &Path) -> Result<(Vec<u8>, Source)> {
    match std::fs::read(file) {
        Ok(bytes) => Ok((bytes, Source::File)),
        Err(source) => match built_in_bytes(file) {
            Some(bytes) if source.kind() == std::io::ErrorKind::NotFound => {
                Ok((bytes.to_vec(), Source::BuiltIn))
            }
            _ => Err(Error::Read {
                file: file.to_path_buf(),
                source,
            }),
        },
    }
}

/// The text of `file`: the file if it exists, else the built-in text of a default path;
/// [`Error::Read`] otherwise.
pub fn read_text(file: &Path) -> Result<String> {
    let (bytes, _) = read_bytes(file)?;
    String::from_utf8(bytes).map_err(|e| Error::Read {
        file: file.to_path_buf(),
        source: std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not a text file ({e})"),
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each built-in text is its file in the repository, byte for byte (a wrong path or a
    /// stale build would differ).
    #[test]
    fn each_built_in_text_is_its_file() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        for (name, text) in BUILT_IN {
            let file = std::fs::read_to_string(root.join(name)).unwrap();
            assert_eq!(text, file, "{name}");
        }
        for (name, bytes) in BUILT_IN_TRIALS {
            let file = std::fs::read(root.join(name)).unwrap();
            assert!(bytes == file.as_slice(), "{name}");
        }
    }

    /// The paths the defaults are reached by resolve to the built-ins; others do not.
    #[test]
    fn default_paths_resolve_to_the_built_ins() {
        let so2008 = BUILT_IN[0].1;
        for path in [
            "models/so2008.toml",
            "./models/so2008.toml",
            "gaits/../models/so2008.toml",
        ] {
            assert_eq!(built_in(Path::new(path)), Some(so2008), "{path}");
        }
        for path in [
            "so2008.toml",
            "/models/so2008.toml",
            "../models/so2008.toml",
        ] {
            assert_eq!(built_in(Path::new(path)), None, "{path}");
        }
    }

    /// A missing default path reads as built in; a missing other path is a read error naming it.
    #[test]
    fn missing_files_fall_back_only_for_defaults() {
        let dir = std::env::temp_dir().join(format!("heelstrike-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let missing = dir.join("nope.toml");
        let err = read_text(&missing).unwrap_err().to_string();
        assert!(
            err.contains("nope.toml") && err.contains("cannot read"),
            "{err}"
        );
        let present = dir.join("present.toml");
        std::fs::write(&present, "x = 1\n").unwrap();
        assert_eq!(
            read_bytes(&present).unwrap(),
            (b"x = 1\n".to_vec(), Source::File)
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
