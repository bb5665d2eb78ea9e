//! Files that several processes may race for, written so that none is ever seen half-done:
//! a result is written under `<name>.partial`, held with an advisory lock (`flock` on Unix)
//! while it is written and renamed to its name when complete ([`Partial`]); a sweep's table is
//! claimed by `<stem>.lock` ([`Claim`]); FMUs are unpacked in a `vifs-run-*` folder whose
//! `owner` file its process holds locked ([`RunFolder`]). A lock ends with its process, however
//! it ends (SIGKILL included), so a later run recognises what a dead one left (an unlocked
//! partial file or run folder) and replaces or removes it. Only files: no process-wide state.

use std::fs::{File, OpenOptions, TryLockError};
use std::path::{Path, PathBuf};

use crate::error::Error;

/// An exclusive claim on a file, held as long as the value lives; removed when it is dropped
/// (unless persisted under another name).
pub struct Claim {
    path: PathBuf,
    file: File,
    /// Removed on drop: false once renamed away.
    owned: bool,
}

/// The same file is at `path` as `file` is (another process may have renamed or removed it
/// between our open and our lock).
pub(crate) fn still_at(file: &File, path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (file.metadata(), std::fs::metadata(path)) {
            (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = file;
        path.exists()
    }
}

impl Claim {
    /// Claims `path`, creating it and its folder if need be (its content kept); `None` if
    /// another process holds it. A file or folder that cannot be made is an [`Error::Io`].
    pub fn try_take(path: &Path) -> Result<Option<Claim>, Error> {
        if let Some(folder) = path.parent().filter(|f| !f.as_os_str().is_empty()) {
            std::fs::create_dir_all(folder).map_err(|source| Error::Io {
                path: folder.to_owned(),
                source,
            })?;
        }
        Self::try_open(path, true)
    }

    fn try_open(path: &Path, create: bool) -> Result<Option<Claim>, Error> {
        let failed = |e: &dyn std::fmt::Display| Error::io(path, e.to_string());
        // a holder that renames the file away as we open it leaves us a file by another name:
        // open again (a few times at most: each retry follows another process's completion)
        for _ in 0..64 {
            let file = match OpenOptions::new()
                .read(true)
                .write(true)
                .create(create)
                .truncate(false)
                .open(path)
            {
                Ok(file) => file,
                Err(e) if !create && e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
                Err(e) => return Err(failed(&e)),
            };
            match file.try_lock() {
                Ok(()) => {}
                Err(TryLockError::WouldBlock) => return Ok(None),
                Err(TryLockError::Error(e)) => return Err(failed(&e)),
            }
            if still_at(&file, path) {
                return Ok(Some(Claim {
                    path: path.to_owned(),
                    file,
                    owned: true,
                }));
            }
            if !create {
                return Ok(None);
            }
        }
        Err(failed(&"another process keeps replacing it"))
    }

    pub fn file(&self) -> &File {
        &self.file
    }

    /// Renames the claimed file to `to` (replacing what is there, atomically) and ends the claim.
    pub fn persist(mut self, to: &Path) -> Result<(), Error> {
        std::fs::rename(&self.path, to).map_err(|e| {
            Error::io(
                &self.path,
                format!("cannot rename it to {}: {e}", to.display()),
            )
        })?;
        self.owned = false;
        Ok(())
    }
}

impl Drop for Claim {
    fn drop(&mut self) {
        // removed while still locked: no other process can have taken it in between
        if self.owned {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// A file written under `<path>.partial` and renamed to `path` when complete: a reader never
/// finds a half-written file under the final name, and a second writer of the same path is
/// refused while the first writes.
pub struct Partial {
    target: PathBuf,
    claim: Claim,
}

impl Partial {
    pub fn partial_path(target: &Path) -> PathBuf {
        let mut name = target.as_os_str().to_owned();
        name.push(".partial");
        PathBuf::from(name)
    }

    /// Starts writing `target`; refused while another process writes it. A `.partial` left by
    /// a process that died is taken over and emptied. An [`Error::Io`] on `target` where it
    /// cannot be written.
    pub fn create(target: &Path) -> Result<Partial, Error> {
        let partial = Self::partial_path(target);
        let claim = Claim::try_take(&partial)?.ok_or_else(|| {
            Error::io(
                target,
                format!(
                    "another run is writing it ({} is locked); refused: wait for it or choose another output",
                    partial.display()
                ),
            )
        })?;
        claim.file().set_len(0).map_err(|source| Error::Io {
            path: partial.clone(),
            source,
        })?;
        Ok(Partial {
            target: target.to_owned(),
            claim,
        })
    }

    pub fn file(&self) -> &File {
        self.claim.file()
    }

    /// Moves the complete file to its name. Dropped instead, the partial file is removed.
    pub fn persist(self) -> Result<(), Error> {
        self.claim.persist(&self.target)
    }
}

/// The prefix of the folders the master unpacks FMUs in.
pub const RUN_FOLDER_PREFIX: &str = "vifs-run-";
const OWNER: &str = "owner";

/// A folder for a run's unpacked FMUs, removed when dropped, with an `owner` file its process
/// holds locked (its PID inside, for people): the next run in the same parent folder removes
/// the folders whose owner is gone (killed, or out of memory), and only those.
pub struct RunFolder {
    path: PathBuf,
    _owner: File,
}

impl RunFolder {
    /// A new run folder in `parent`, after removing the ones left there by dead processes.
    pub fn new(parent: &Path) -> Result<RunFolder, Error> {
        remove_stale_run_folders(parent);
        let failed = |e: std::io::Error| {
            crate::error::io_at(parent)(e).context(format!(
                "cannot make a folder for the FMUs in {}",
                parent.display()
            ))
        };
        // made under a hidden name and renamed once its owner holds the lock, so no other run
        // ever sees it without a locked owner
        let building = tempfile::Builder::new()
            .prefix(&format!(".{RUN_FOLDER_PREFIX}"))
            .tempdir_in(parent)
            .map_err(failed)?;
        let owner = File::create(building.path().join(OWNER)).map_err(failed)?;
        owner.lock().map_err(failed)?;
        std::io::Write::write_all(&mut &owner, format!("{}\n", std::process::id()).as_bytes())
            .map_err(failed)?;
        let name = building
            .path()
            .file_name()
            .expect("a folder")
            .to_string_lossy();
        let path = parent.join(&name[1..]);
        std::fs::rename(building.path(), &path).map_err(failed)?;
        // renamed away: nothing left under the hidden name for `building` to remove
        let _ = building.keep();
        Ok(RunFolder {
            path,
            _owner: owner,
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for RunFolder {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.path);
    }
}

/// Removes the run folders in `parent` whose owner is gone: its `owner` file can be locked.
/// A folder without an owner file is not one of ours, or not yet one: left alone.
pub fn remove_stale_run_folders(parent: &Path) {
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let ours = entry
            .file_name()
            .to_str()
            .is_some_and(|n| n.starts_with(RUN_FOLDER_PREFIX));
        if !ours || !entry.file_type().is_ok_and(|t| t.is_dir()) {
            continue;
        }
        if let Ok(Some(owner)) = Claim::try_open(&path.join(OWNER), false) {
            // held while the folder goes, so a second cleaner finds it locked or gone
            let _ = std::fs::remove_dir_all(&path);
            drop(owner);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_writer_is_refused_and_a_finished_file_appears_whole() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("t.csv");
        let first = Partial::create(&target).unwrap();
        std::io::Write::write_all(&mut first.file(), b"a\n1\n").unwrap();
        let e = Partial::create(&target).err().unwrap();
        assert_eq!(e.kind(), crate::error::Kind::Io);
        let e = e.chain();
        assert!(e.contains("another run is writing it"), "{e}");
        assert!(
            !target.exists(),
            "nothing under the final name while it is written"
        );
        first.persist().unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "a\n1\n");
        assert!(!Partial::partial_path(&target).exists());
        // once finished the name is free again; an abandoned one is removed
        drop(Partial::create(&target).unwrap());
        assert!(!Partial::partial_path(&target).exists());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "a\n1\n");
    }

    #[test]
    fn a_run_folder_is_kept_while_its_owner_lives_and_removed_after() {
        let dir = tempfile::tempdir().unwrap();
        let live = RunFolder::new(dir.path()).unwrap();
        std::fs::write(live.path().join("x"), b"unpacked").unwrap();
        // a folder whose owner died: its owner file unlocked
        let dead = dir.path().join(format!("{RUN_FOLDER_PREFIX}dead"));
        std::fs::create_dir(&dead).unwrap();
        std::fs::write(dead.join(OWNER), b"1\n").unwrap();
        // and one that is not ours to judge
        let foreign = dir.path().join(format!("{RUN_FOLDER_PREFIX}foreign"));
        std::fs::create_dir(&foreign).unwrap();
        let other = RunFolder::new(dir.path()).unwrap();
        assert!(live.path().join("x").exists(), "a live run's folder stays");
        assert!(!dead.exists(), "a dead run's folder goes");
        assert!(foreign.exists());
        let path = other.path().to_owned();
        drop(other);
        assert!(!path.exists());
    }
}
