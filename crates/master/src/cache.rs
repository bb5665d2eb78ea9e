//! FMUs unpacked once, into a cache shared by every run and every process of the user: an entry
//! is the folder of one FMU archive, named by the archive's BLAKE3 hash, so the same bytes (in
//! any package) find it and other bytes never do.
//!
//! Where: `$VIFS_CACHE`, else `$XDG_CACHE_HOME/vifs`, else `~/.cache/vifs` ([`location`]).
//! Each entry `<digest>/` holds the unpacked files under `files/` (what a run loads: all but the
//! archive's documentation/ and sources/, [`crate::unpack::extract`]) and a `manifest` (the digest,
//! the model identifier, each file's size and BLAKE3 hash). It is filled under a hidden name and
//! renamed into place once complete, so an entry is never seen half-written, and it is checked
//! against its manifest before every use, every file's content hashed again: an entry whose
//! files were changed (whatever their size and time), removed or added is unpacked again, with
//! a message. The manifest guards against damage (a disk, an edit, a tool), not against one who
//! can write the user's files: such a one could as well rewrite the manifest, or the master.
//! `<digest>.lock` serialises the filling (an exclusive `flock`) and marks an entry in use (a
//! shared one, held by each run using it, so [`Cache::clean`] removes only entries no run
//! holds); its modification time is the entry's last use. The unpack budget of the package is
//! spent on a cached FMU as on a fresh one: the entry's size counts. `runs/` holds the run
//! folders (`crate::files::RunFolder`) of the runs that load from the cache.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use crate::error::{Error, io_at as io};
use crate::unpack::Budget;

/// The environment variable that names the cache folder.
pub const CACHE_VARIABLE: &str = "VIFS_CACHE";
const MANIFEST: &str = "manifest";
const FILES: &str = "files";
const RUNS: &str = "runs";
/// The first line of a manifest; an entry of another layout is unpacked again.
const MAGIC: &str = "vifs-fmu-cache 3";
/// The most times a run looks for an entry that others fill or remove meanwhile.
const ATTEMPTS: usize = 16;

/// The cache folder: `$VIFS_CACHE`, else `$XDG_CACHE_HOME/vifs`, else `$HOME/.cache/vifs`, else
/// `vifs-cache` in the system's temporary folder.
pub fn location() -> PathBuf {
    let var = |name: &str| std::env::var_os(name).filter(|v| !v.is_empty());
    if let Some(dir) = var(CACHE_VARIABLE) {
        return PathBuf::from(dir);
    }
    if let Some(dir) = var("XDG_CACHE_HOME") {
        return PathBuf::from(dir).join("vifs");
    }
    match var("HOME") {
        Some(home) => PathBuf::from(home).join(".cache/vifs"),
        None => std::env::temp_dir().join("vifs-cache"),
    }
}

/// The BLAKE3 hash of `bytes`, in lower-case hex. BLAKE3 (rather than SHA-256) because every run
/// hashes its archives and the entries' files again (7.6 MB for the tunnel): 1.5 ms against
/// SHA-256's 5.8 ms for 10 MB on the 2-core machine of docs/performance.md.
pub fn digest(bytes: &[u8]) -> String {
    blake3::hash(bytes).to_hex().to_string()
}

/// A cache folder ([`location`] by default).
#[derive(Clone, Debug)]
pub struct Cache {
    root: PathBuf,
}

/// One unpacked FMU in the cache, held in use (a shared lock) as long as the value lives.
#[derive(Debug)]
pub struct Entry {
    files: PathBuf,
    bytes: u64,
    _in_use: File,
}

impl Entry {
    /// The folder of the FMU's files (modelDescription.xml, binaries/, resources/).
    pub fn files(&self) -> &Path {
        &self.files
    }

    /// What the FMU unpacks to [bytes].
    pub fn bytes(&self) -> u64 {
        self.bytes
    }
}

/// What [`Cache::list`] tells of an entry.
#[derive(Clone, Debug)]
pub struct Listed {
    pub digest: String,
    /// The model identifier the manifest names ("" for a damaged entry).
    pub model: String,
    pub bytes: u64,
    pub last_used: Option<SystemTime>,
    pub in_use: bool,
    /// Its files match its manifest.
    pub intact: bool,
}

/// A file of an entry as the manifest records it: relative path, size, [`digest`] of its content.
#[derive(Debug, PartialEq, Eq, PartialOrd, Ord)]
struct Recorded {
    path: String,
    size: u64,
    digest: String,
}

/// What is wrong with an entry, for the message of its unpacking again.
#[derive(Debug)]
enum Damage {
    /// No entry (or one no filler finished, or of another layout): nothing to tell.
    Absent,
    /// The files differ from the manifest: which and how.
    Changed(String),
}

/// The [`digest`] of the file at `path`, read in pieces.
fn file_digest(path: &Path) -> std::io::Result<String> {
    let mut hasher = blake3::Hasher::new();
    hasher.update_reader(File::open(path)?)?;
    Ok(hasher.finalize().to_hex().to_string())
}

/// A file found under an entry's folder: relative path (with `/`) and size.
type Found = (String, u64);

/// Every regular file under `dir`, sorted; `None` if anything else is there (a link, a file
/// that cannot be read).
fn walk(dir: &Path) -> Option<Vec<Found>> {
    fn visit(dir: &Path, prefix: &str, out: &mut Vec<Found>) -> Option<()> {
        for entry in std::fs::read_dir(dir).ok()? {
            let entry = entry.ok()?;
            let name = entry.file_name().into_string().ok()?;
            let path = format!("{prefix}{name}");
            let meta = std::fs::symlink_metadata(entry.path()).ok()?;
            if meta.is_dir() {
                visit(&entry.path(), &format!("{path}/"), out)?;
            } else if meta.is_file() {
                out.push((path, meta.len()));
            } else {
                return None;
            }
        }
        Some(())
    }
    let mut out = Vec::new();
    visit(dir, "", &mut out)?;
    out.sort();
    Some(out)
}

fn manifest_text(digest: &str, model: &str, files: &[Recorded]) -> String {
    let mut text = format!("{MAGIC}\nblake3 {digest}\nmodel {model}\n");
    for f in files {
        text.push_str(&format!("{} {} {}\n", f.size, f.digest, f.path));
    }
    text
}

/// The model identifier and the files the manifest of entry `dir` records, if it is one of
/// this layout for `digest`.
fn read_manifest(dir: &Path, digest: &str) -> Option<(String, Vec<Recorded>)> {
    let text = std::fs::read_to_string(dir.join(MANIFEST)).ok()?;
    let mut lines = text.lines();
    (lines.next()? == MAGIC).then_some(())?;
    (lines.next()?.strip_prefix("blake3 ")? == digest).then_some(())?;
    let model = lines.next()?.strip_prefix("model ")?.to_owned();
    let mut files = Vec::new();
    for line in lines {
        let mut fields = line.splitn(3, ' ');
        files.push(Recorded {
            size: fields.next()?.parse().ok()?,
            digest: fields.next()?.to_owned(),
            path: fields.next()?.to_owned(),
        });
    }
    Some((model, files))
}

/// The entry `dir` is complete and unchanged: its files are those its manifest records, of the
/// sizes and contents ([`digest`]) recorded. Its model identifier and size if so.
fn check(dir: &Path, digest: &str) -> Result<(String, u64), Damage> {
    let (model, recorded) = read_manifest(dir, digest).ok_or(Damage::Absent)?;
    let files = dir.join(FILES);
    let found = walk(&files).ok_or_else(|| Damage::Changed("a file unreadable".into()))?;
    let listed: Vec<Found> = recorded.iter().map(|r| (r.path.clone(), r.size)).collect();
    if found != listed {
        let differs = (found.iter().find(|f| !listed.contains(f)))
            .or_else(|| listed.iter().find(|f| !found.contains(f)));
        return Err(Damage::Changed(match differs {
            Some((path, _)) => format!("{path} added, removed or resized"),
            None => "its files changed".into(),
        }));
    }
    for r in &recorded {
        if file_digest(&files.join(&r.path)).ok().as_ref() != Some(&r.digest) {
            return Err(Damage::Changed(format!("{} changed", r.path)));
        }
    }
    Ok((model, recorded.iter().map(|r| r.size).sum()))
}

/// What `walk` found under `files`, with each file's [`digest`].
fn record(files: &Path) -> Option<Vec<Recorded>> {
    walk(files)?
        .into_iter()
        .map(|(path, size)| {
            let digest = file_digest(&files.join(&path)).ok()?;
            Some(Recorded { path, size, digest })
        })
        .collect()
}

impl Cache {
    pub fn new(root: impl Into<PathBuf>) -> Cache {
        Cache { root: root.into() }
    }

    /// The cache at [`location`].
    pub fn at_location() -> Cache {
        Cache::new(location())
    }

    pub fn root(&self) -> &Path {
        &self.root
    }

    /// The folder for the run folders of runs that load from the cache (`runs/`, made if need
    /// be; `None` if it cannot be). The user's own, holding nothing else: a run first removes the
    /// run folders dead processes left, and reading a shared temporary folder for them cost
    /// 3 ms of each start-up where it held 5,000 entries.
    pub fn runs(&self) -> Option<PathBuf> {
        let runs = self.root.join(RUNS);
        std::fs::create_dir_all(&runs).is_ok().then_some(runs)
    }

    fn lock_path(&self, digest: &str) -> PathBuf {
        self.root.join(format!("{digest}.lock"))
    }

    fn open_lock(&self, digest: &str) -> Result<File, Error> {
        std::fs::create_dir_all(&self.root).map_err(io(&self.root))?;
        let path = self.lock_path(digest);
        OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&path)
            .map_err(io(&path))
    }

    /// The FMU archive `archive` unpacked in the cache: its entry if intact, else unpacked now
    /// (within `budget`, as [`crate::unpack::extract`] does; a damaged entry replaced). The
    /// entry's size is spent from `budget` either way. `origin` names the archive in errors.
    pub fn fmu(&self, archive: &[u8], origin: &str, budget: &mut Budget) -> Result<Entry, Error> {
        let digest = digest(archive);
        let dir = self.root.join(&digest);
        // each round follows another process's fill or removal of the entry: a few at most
        for _ in 0..ATTEMPTS {
            let damage = match self.entry(&digest)? {
                Ok(entry) => {
                    budget.spend(entry.bytes, origin)?;
                    return Ok(entry);
                }
                Err(damage) => damage,
            };
            // fill it alone; another process may have filled it meanwhile: look again after
            let mut lock = self.open_lock(&digest)?;
            if !self.take(&mut lock, &digest, false)? {
                continue;
            }
            if check(&dir, &digest).is_err() {
                if let Damage::Changed(how) = &damage {
                    log::warn!(
                        "{origin}: its entry {} in the cache of unpacked FMUs was damaged ({how}); unpacked again",
                        dir.display()
                    );
                }
                self.fill(archive, &digest, origin, budget)?;
            }
            lock.unlock().map_err(io(&self.lock_path(&digest)))?;
        }
        Err(Error::Package(format!(
            "{origin}: its entry {} in the cache of unpacked FMUs keeps changing; run with --no-cache, or `vifs cache clean`",
            dir.display()
        )))
    }

    /// The entry of `archive` if the cache holds it intact, held in use; spends no budget and
    /// fills nothing, so that runs may look up the FMUs of a package on several threads at once
    /// (then [`Cache::fmu`] for those not found, one after the other).
    pub fn intact(&self, archive: &[u8]) -> Result<Option<Entry>, Error> {
        Ok(self.entry(&digest(archive))?.ok())
    }

    /// The entry `digest` held in use (a shared lock) if intact, else what is wrong with it
    /// (absent where cleans keep removing its lock).
    fn entry(&self, digest: &str) -> Result<Result<Entry, Damage>, Error> {
        let mut lock = self.open_lock(digest)?;
        let mut attempts = 0..ATTEMPTS;
        while !self.take(&mut lock, digest, true)? {
            if attempts.next().is_none() {
                return Ok(Err(Damage::Absent));
            }
        }
        let dir = self.root.join(digest);
        Ok(check(&dir, digest).map(|(_, bytes)| {
            // the last use, for `vifs cache list` (a failure to record it changes nothing)
            let _ = lock.set_modified(SystemTime::now());
            Entry {
                files: dir.join(FILES),
                bytes,
                _in_use: lock,
            }
        }))
    }

    /// Takes the lock of `digest` on `lock` (shared or exclusive); false, with `lock` the file
    /// now at the lock's path, where a clean removed the one locked meanwhile (take it again).
    fn take(&self, lock: &mut File, digest: &str, shared: bool) -> Result<bool, Error> {
        let path = self.lock_path(digest);
        if shared {
            lock.lock_shared()
        } else {
            lock.lock()
        }
        .map_err(io(&path))?;
        if crate::files::still_at(lock, &path) {
            return Ok(true);
        }
        *lock = self.open_lock(digest)?;
        Ok(false)
    }

    /// Unpacks `archive` into the entry `digest`, replacing what is there; the caller holds its
    /// lock exclusively. Spends nothing of `budget` (the caller's use does).
    fn fill(
        &self,
        archive: &[u8],
        digest: &str,
        origin: &str,
        budget: &Budget,
    ) -> Result<(), Error> {
        self.remove_leftovers(digest);
        let dir = self.root.join(digest);
        let building = tempfile::Builder::new()
            .prefix(&format!(".{digest}."))
            .tempdir_in(&self.root)
            .map_err(|e| crate::unpack::cannot_unpack(origin, &self.root, e))?;
        let files = building.path().join(FILES);
        let mut zip = zip::ZipArchive::new(std::io::Cursor::new(archive))
            .map_err(|e| Error::Package(format!("{origin} is not a loadable FMU ({e})")))?;
        crate::unpack::extract(&mut zip, &files, origin, &mut budget.clone())?;
        let xml = crate::unpack::zip_text(&mut zip, "modelDescription.xml", origin)?;
        let md = vifs_modeldescription::parse(&xml)
            .map_err(|e| Error::Package(format!("{origin}: {e}")))?;
        let recorded = record(&files)
            .ok_or_else(|| Error::Package(format!("{origin}: unpacked unreadably")))?;
        let manifest = building.path().join(MANIFEST);
        let mut file = File::create(&manifest).map_err(io(&manifest))?;
        file.write_all(manifest_text(digest, &md.model_identifier, &recorded).as_bytes())
            .and_then(|()| file.sync_all())
            .map_err(io(&manifest))?;
        if dir.exists() {
            // damaged: moved aside first, so the rename below replaces nothing half-removed
            let aside = self.root.join(format!(".{digest}.damaged"));
            let _ = std::fs::remove_dir_all(&aside);
            std::fs::rename(&dir, &aside).map_err(io(&dir))?;
            let _ = std::fs::remove_dir_all(&aside);
        }
        std::fs::rename(building.path(), &dir).map_err(io(&dir))?;
        // renamed away: nothing left under the hidden name for `building` to remove
        let _ = building.keep();
        Ok(())
    }

    /// Removes what fillers of `digest` that died left (hidden folders); the caller holds the
    /// entry's lock exclusively.
    fn remove_leftovers(&self, digest: &str) {
        let prefix = format!(".{digest}.");
        for entry in std::fs::read_dir(&self.root)
            .into_iter()
            .flatten()
            .flatten()
        {
            if entry.file_name().to_string_lossy().starts_with(&prefix) {
                let _ = std::fs::remove_dir_all(entry.path());
            }
        }
    }

    /// Every entry (and every lock without one), sorted by digest.
    fn digests(&self) -> Vec<String> {
        let mut digests: Vec<String> = std::fs::read_dir(&self.root)
            .into_iter()
            .flatten()
            .flatten()
            .filter_map(|e| {
                let name = e.file_name().into_string().ok()?;
                let digest = name.strip_suffix(".lock").unwrap_or(&name).to_owned();
                (digest.len() == 64 && digest.bytes().all(|b| b.is_ascii_hexdigit()))
                    .then_some(digest)
            })
            .collect();
        digests.sort();
        digests.dedup();
        digests
    }

    /// The entries, by digest.
    pub fn list(&self) -> Vec<Listed> {
        self.digests()
            .into_iter()
            .map(|digest| {
                let dir = self.root.join(&digest);
                let checked = check(&dir, &digest);
                let lock = File::open(self.lock_path(&digest)).ok();
                let in_use = lock.as_ref().is_some_and(|l| {
                    matches!(l.try_lock(), Err(std::fs::TryLockError::WouldBlock))
                });
                let last_used = lock.and_then(|l| l.metadata().ok()?.modified().ok());
                let (model, bytes) = match &checked {
                    Ok((model, bytes)) => (model.clone(), *bytes),
                    Err(_) => (
                        String::new(),
                        walk(&dir).map_or(0, |f| f.iter().map(|(_, size)| size).sum()),
                    ),
                };
                Listed {
                    intact: checked.is_ok(),
                    digest,
                    model,
                    bytes,
                    last_used,
                    in_use,
                }
            })
            .collect()
    }

    /// Removes the entries no run holds whose last use is older than `unused_for` (every one
    /// with `None`), damaged ones whatever their age, and what dead fillers and runs left; the
    /// entries removed.
    pub fn clean(&self, unused_for: Option<std::time::Duration>) -> Result<Vec<Listed>, Error> {
        let now = SystemTime::now();
        let mut removed = Vec::new();
        for listed in self.list() {
            let recent = unused_for.is_some_and(|age| {
                listed
                    .last_used
                    .and_then(|t| now.duration_since(t).ok())
                    .is_some_and(|since| since < age)
            });
            if listed.in_use || (recent && listed.intact) {
                continue;
            }
            let lock_path = self.lock_path(&listed.digest);
            let lock = self.open_lock(&listed.digest)?;
            // a run that took it since the listing keeps it
            if lock.try_lock().is_err() {
                continue;
            }
            self.remove_leftovers(&listed.digest);
            let dir = self.root.join(&listed.digest);
            if dir.exists() {
                std::fs::remove_dir_all(&dir).map_err(io(&dir))?;
            }
            // removed while locked: a run opening it meanwhile holds the old file and fills
            // a new entry under its own lock, which the next clean sees
            std::fs::remove_file(&lock_path).map_err(io(&lock_path))?;
            removed.push(listed);
        }
        // and the run folders dead processes left (`runs/` stays: a run may be making its own)
        crate::files::remove_stale_run_folders(&self.root.join(RUNS));
        Ok(removed)
    }
}

impl Cache {
    /// The cache at [`location`], unless `no_cache`, the folder cannot be made (a read-only
    /// home: the FMUs are then unpacked per run, as without the cache), or the system has no
    /// symbolic links, through which runs load an entry's files.
    pub fn unless(no_cache: bool) -> Option<Cache> {
        (cfg!(unix) && !no_cache)
            .then(Cache::at_location)
            .filter(|c| std::fs::create_dir_all(&c.root).is_ok())
    }
}

/// Links each top-level file and folder of `entry` into `folder`.
pub fn link_files(entry: &Entry, folder: &Path) -> Result<(), Error> {
    for item in std::fs::read_dir(entry.files()).map_err(io(entry.files()))? {
        let item = item.map_err(io(entry.files()))?;
        let link = folder.join(item.file_name());
        #[cfg(unix)]
        std::os::unix::fs::symlink(item.path(), &link).map_err(io(&link))?;
        #[cfg(not(unix))]
        return Err(Error::Package(format!(
            "{}: the cache needs symbolic links",
            link.display()
        )));
    }
    Ok(())
}

/// The modelDescription.xml of `entry` (bounded as one read from an archive).
pub fn model_description(entry: &Entry, origin: &str) -> Result<String, Error> {
    let path = entry.files().join("modelDescription.xml");
    let file = File::open(&path)
        .map_err(|_| Error::Package(format!("{origin}: no modelDescription.xml")))?;
    let mut text = String::new();
    let limit = crate::unpack::MAX_TEXT_BYTES;
    std::io::Read::read_to_string(&mut std::io::Read::take(file, limit + 1), &mut text)
        .map_err(|e| Error::Package(format!("{origin}: modelDescription.xml: {e}")))?;
    if text.len() as u64 > limit {
        return Err(Error::Package(format!(
            "{origin}: modelDescription.xml is too large; refused"
        )));
    }
    Ok(text)
}
