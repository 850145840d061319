//! Writing a file all or nothing: to a temporary beside it, then linked or renamed into
//! place, never over an existing file unless asked. PNG exports, saved scenes and bench
//! results all go through here.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

/// Checks that a file can be created in `folder` (one is created there and removed), so
/// that a long run says at once that its output `target` cannot be written (a read-only
/// folder, a full disk) instead of after its work.
pub fn check_can_create_in(folder: &Path, target: &Path) -> Result<()> {
    let probe = folder.join(format!(".shadelab-probe.{}.tmp", std::process::id()));
    std::fs::File::create(&probe)
        .and_then(|f| {
            use std::io::Write as _;
            (&f).write_all(b"shadelab")?;
            f.sync_all()
        })
        .with_context(|| format!("{}: cannot write", target.display()))
        .inspect_err(|_| {
            let _ = std::fs::remove_file(&probe);
        })?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Writes `bytes` to `path` atomically. Without `force` an existing file is an error and
/// is left untouched; with it, the file is replaced in one rename.
pub fn write_atomically(path: &Path, bytes: &[u8], force: bool) -> Result<()> {
    if path.is_dir() {
        bail!("{}: is a directory", path.display());
    }
    if !force && path.exists() {
        bail!(
            "{}: already exists (use --force to overwrite)",
            path.display()
        );
    }
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !dir.is_dir() {
        bail!(
            "{}: folder {} does not exist",
            path.display(),
            dir.display()
        );
    }
    let file_name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let temporary = dir.join(format!(".{file_name}.{}.tmp", std::process::id()));
    let result = (|| -> Result<()> {
        let file = std::fs::File::create(&temporary)
            .with_context(|| format!("{}: cannot write", path.display()))?;
        let mut writer = BufWriter::new(file);
        writer
            .write_all(bytes)
            .with_context(|| format!("{}: cannot write", path.display()))?;
        writer
            .into_inner()
            .map_err(|e| e.into_error())
            .and_then(|f| f.sync_all())
            .with_context(|| format!("{}: cannot write", path.display()))?;
        if force {
            std::fs::rename(&temporary, path)
                .with_context(|| format!("{}: cannot replace", path.display()))?;
        } else {
            // A hard link fails if the target appeared meanwhile: no race can clobber it.
            match std::fs::hard_link(&temporary, path) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    bail!(
                        "{}: already exists (use --force to overwrite)",
                        path.display()
                    )
                }
                // File systems without hard links: the existence check above must do.
                Err(_) => std::fs::rename(&temporary, path)
                    .with_context(|| format!("{}: cannot write", path.display()))?,
            }
        }
        Ok(())
    })();
    let _ = std::fs::remove_file(&temporary);
    result
}
