//! Writing files so that a reader never sees a half-written one.

use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};

/// Writes `bytes` to `path` through a temporary file in the same folder,
/// renamed into place only once complete; on failure nothing is left behind.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temporary(path)?;
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

/// The temporary name [`write_atomic`] writes `path` through: a hidden file
/// beside it, named after it and this process.
fn temporary(path: &Path) -> Result<std::path::PathBuf> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| Error::invalid(format!("{} is not a file name", path.display())))?;
    Ok(dir.join(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    )))
}

/// Whether `path`'s extension is one of `exts` (without the dot, any case):
/// how an output's name picks, or is checked against, its format.
pub fn ends_in(path: &Path, exts: &[&str]) -> bool {
    path.extension().is_some_and(|e| {
        exts.iter()
            .any(|x| e.to_string_lossy().eq_ignore_ascii_case(x))
    })
}

/// Checks, before any work, that [`write_atomic`] will be able to write
/// `path`: its temporary file can be created (and is removed again) and
/// `path` is not a folder.
pub fn check_writable(path: &Path) -> Result<()> {
    if path.is_dir() {
        return Err(Error::invalid(format!(
            "{} is a folder, not a file name",
            path.display()
        )));
    }
    let tmp = temporary(path)?;
    std::fs::File::create(&tmp).map_err(|e| {
        let dir = tmp.parent().unwrap_or(Path::new("."));
        Error::invalid(format!(
            "{} cannot be written: {}",
            path.display(),
            match e.kind() {
                std::io::ErrorKind::NotFound =>
                    format!("the folder {} does not exist", dir.display()),
                std::io::ErrorKind::PermissionDenied =>
                    format!("the folder {} is not writable", dir.display()),
                _ => e.to_string(),
            }
        ))
    })?;
    let _ = std::fs::remove_file(&tmp);
    Ok(())
}
