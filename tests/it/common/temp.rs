//! A temporary folder that is removed when it goes out of scope, whether
//! the test passes or panics (shared by the integration tests as
//! `crate::common::temp`).

#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// Every test folder starts with this, in the system temp directory.
pub const PREFIX: &str = "coax-bemt-test-";

/// A fresh, empty folder `<temp>/coax-bemt-test-<pid>-<name>`; removed
/// (with everything in it) on drop.
pub struct TempDir(PathBuf);

impl TempDir {
    /// Creates the folder (emptied if a crashed run left it).
    pub fn new(name: &str) -> Self {
        let d = std::env::temp_dir().join(format!("{PREFIX}{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).expect("the temp directory is writable");
        Self(d)
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.0
    }

    /// A path inside the folder.
    pub fn join(&self, p: impl AsRef<Path>) -> PathBuf {
        self.0.join(p)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

impl std::ops::Deref for TempDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for TempDir {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}
