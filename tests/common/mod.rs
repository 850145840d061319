//! What more than one test binary needs (each declares `mod common;`).

use std::process::Command;

/// A tmpfs mounted for one test (read-only, or tiny to be full), unmounted when dropped;
/// `None`, with a message, where this machine does not allow mounting.
#[cfg(target_os = "linux")]
pub struct Mount(tempfile::TempDir);

#[cfg(target_os = "linux")]
impl Mount {
    pub fn tmpfs(options: &str) -> Option<Self> {
        let dir = tempfile::tempdir().unwrap();
        let mounted = Command::new("mount")
            .args(["-t", "tmpfs", "-o", options, "tmpfs"])
            .arg(dir.path())
            .output()
            .is_ok_and(|o| o.status.success());
        if !mounted {
            eprintln!("NOT RUN: mounting a tmpfs ({options}) is not allowed here");
            return None;
        }
        Some(Self(dir))
    }

    pub fn path(&self, name: &str) -> String {
        self.0.path().join(name).display().to_string()
    }

    pub fn is_empty(&self) -> bool {
        std::fs::read_dir(self.0.path()).unwrap().next().is_none()
    }
}

#[cfg(target_os = "linux")]
impl Drop for Mount {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(self.0.path()).output();
    }
}
