//! Where `--plugin NAME` is looked for: `--plugin-dir` folders, `$BOT_HOST_PLUGIN_PATH`,
//! `<exe dir>/plugins`, then `<exe dir>` (so `cargo build` output works).

use std::path::{Path, PathBuf};

use crate::plugin::LoadError;

/// The ordered folders plugins are searched in.
#[derive(Debug, Clone, Default)]
pub struct SearchPath {
    pub dirs: Vec<PathBuf>,
}

impl SearchPath {
    /// Build the search path from `--plugin-dir` values and the environment.
    pub fn new(plugin_dirs: &[PathBuf]) -> SearchPath {
        let mut dirs: Vec<PathBuf> = plugin_dirs.to_vec();
        if let Some(var) = std::env::var_os("BOT_HOST_PLUGIN_PATH") {
            dirs.extend(std::env::split_paths(&var).filter(|p| !p.as_os_str().is_empty()));
        }
        if let Some(exe_dir) = std::env::current_exe()
            .ok()
            .and_then(|e| e.parent().map(Path::to_path_buf))
        {
            dirs.push(exe_dir.join("plugins"));
            // Test binaries live in target/<profile>/deps; their plugins one level up.
            if let Some(up) = exe_dir.parent().filter(|_| exe_dir.ends_with("deps")) {
                dirs.push(up.to_path_buf());
            }
            dirs.push(exe_dir);
        }
        SearchPath { dirs }
    }

    /// Every plugin-looking file in the search path, first occurrence of each file name only.
    pub fn candidates(&self) -> Vec<PathBuf> {
        let (prefix, suffix) = (std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX);
        let mut seen = std::collections::BTreeSet::new();
        let mut out = Vec::new();
        for dir in &self.dirs {
            let Ok(entries) = std::fs::read_dir(dir) else {
                continue;
            };
            let mut files: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.is_file()
                        && p.file_name()
                            .and_then(|n| n.to_str())
                            .is_some_and(|n| n.starts_with(prefix) && n.ends_with(suffix))
                })
                .collect();
            files.sort();
            for f in files {
                if seen.insert(f.file_name().map(|n| n.to_owned())) {
                    out.push(f);
                }
            }
        }
        out
    }
}

/// The platform file name of plugin `name` (`libname.so` on Linux).
pub fn plugin_file_name(name: &str) -> PathBuf {
    PathBuf::from(libloading::library_filename(name.replace('-', "_")))
}

/// Resolve `--plugin` to a file: an existing path is taken as is, a bare name is searched.
pub fn find_plugin(spec: &str, search: &SearchPath) -> Result<PathBuf, LoadError> {
    let as_path = Path::new(spec);
    let looks_like_path = spec.contains(std::path::MAIN_SEPARATOR)
        || as_path
            .extension()
            .is_some_and(|e| e == std::env::consts::DLL_EXTENSION);
    if looks_like_path {
        return if as_path.exists() {
            Ok(as_path.to_path_buf())
        } else {
            Err(LoadError::Missing {
                path: as_path.to_path_buf(),
            })
        };
    }
    let file = plugin_file_name(spec);
    let searched: Vec<PathBuf> = search.dirs.iter().map(|d| d.join(&file)).collect();
    searched
        .iter()
        .find(|p| p.is_file())
        .cloned()
        .ok_or_else(|| LoadError::NotFound {
            name: spec.to_owned(),
            searched,
        })
}
