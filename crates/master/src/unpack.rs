//! Reading zip archives (FMUs, SSP packages) as input: sizes are bounded, both as declared in the
//! archive's directory and as actually inflated, so a crafted archive cannot fill the disk or the
//! memory; entries that would land outside the folder, and links, are refused.

use std::io::{Read, Seek, Write};
use std::path::Path;

use vifs_modeldescription::ModelDescription;

use crate::error::{Error, io_at as io};

use zip::ZipArchive;

/// The most an archive may unpack to, all entries together: far above any FMU or package VIFS
/// writes (3.5 MB per unit), far below a disk.
pub const MAX_UNPACKED_BYTES: u64 = 1 << 30;
/// The most a text entry (modelDescription.xml, an SSD or SSV) may be: VIFS's are under 100 kB.
pub const MAX_TEXT_BYTES: u64 = 64 << 20;

fn too_large(origin: &str, what: &str, limit: u64) -> Error {
    Error::Package(format!(
        "{origin}: {what} unpacks to more than {} MB; refused",
        limit >> 20
    ))
}

/// The failure to make the folder in `dir` that `origin` is unpacked to: an [`Error::Io`] on
/// `dir`, read as `cannot unpack origin in dir: why`.
pub fn cannot_unpack(origin: &str, dir: &Path, source: std::io::Error) -> Error {
    io(dir)(source).context(format!("cannot unpack {origin} in {}", dir.display()))
}

/// Refuses an archive whose entries declare more than `limit` bytes in all.
pub fn check_declared<R: Read + Seek>(
    archive: &ZipArchive<R>,
    origin: &str,
    limit: u64,
) -> Result<(), Error> {
    match archive.decompressed_size() {
        Some(total) if total > u128::from(limit) => Err(too_large(origin, "the archive", limit)),
        // None: sizes in data descriptors, known only once read; the copy counts them
        _ => Ok(()),
    }
}

/// Copies `reader` to `out` up to `limit` bytes; `None` if there was more.
fn copy_at_most(
    reader: impl Read,
    out: &mut impl Write,
    limit: u64,
) -> std::io::Result<Option<u64>> {
    let copied = std::io::copy(&mut reader.take(limit.saturating_add(1)), out)?;
    Ok((copied <= limit).then_some(copied))
}

/// The bytes of entry `name`, at most `limit` of them (declared and read).
pub fn read_entry<R: Read + Seek>(
    archive: &mut ZipArchive<R>,
    name: &str,
    origin: &str,
    limit: u64,
) -> Result<Vec<u8>, Error> {
    let entry = archive
        .by_name(name)
        .map_err(|_| Error::Package(format!("{origin}: no {name}")))?;
    // a link's content is the path it points to, not the file: read as the file it is garbage
    if entry.is_symlink() {
        return Err(Error::Package(format!(
            "{origin}: the entry {name} is a link; refused"
        )));
    }
    if entry.size() > limit {
        return Err(too_large(origin, name, limit));
    }
    let mut data = Vec::with_capacity(entry.size() as usize);
    copy_at_most(entry, &mut data, limit)
        .map_err(|e| Error::Package(format!("{origin}: {name}: {e}")))?
        .ok_or_else(|| too_large(origin, name, limit))?;
    Ok(data)
}

/// What a run may still unpack: one budget for all the archives of a package, so many components
/// (or many FMUs) cannot add up to more than [`MAX_UNPACKED_BYTES`] between them.
#[derive(Clone, Copy, Debug)]
pub struct Budget {
    limit: u64,
    left: u64,
}

impl Budget {
    pub fn new(limit: u64) -> Budget {
        Budget { limit, left: limit }
    }

    pub fn left(&self) -> u64 {
        self.left
    }

    /// Spends `bytes` (an FMU unpacked before, found in the cache); refused beyond what is left.
    pub fn spend(&mut self, bytes: u64, origin: &str) -> Result<(), Error> {
        self.left = self
            .left
            .checked_sub(bytes)
            .ok_or_else(|| self.exceeded(origin))?;
        Ok(())
    }

    fn exceeded(&self, origin: &str) -> Error {
        if self.left == self.limit {
            too_large(origin, "the archive", self.limit)
        } else {
            Error::Package(format!(
                "{origin}: the archive unpacks to more than the {} MB left of the {} MB all of the package's FMUs may unpack to; refused",
                self.left >> 20,
                self.limit >> 20
            ))
        }
    }
}

/// The folders of an FMU that no master reads (FMI 2.0, section 2.3: the unit's documentation
/// and its C sources): not unpacked, so that a run neither writes nor (from the cache) hashes
/// again what it never loads. For the units of this project that is a third of the bytes (their
/// reference results).
const NOT_LOADED: [&str; 2] = ["documentation/", "sources/"];

/// Unpacks the archive into `dir` (all but [`NOT_LOADED`]), within `budget` (declared and
/// written), which it spends. The declared sizes checked first are the whole archive's, the
/// folders not unpacked included: a bound on what is written.
pub fn extract<R: Read + Seek>(
    archive: &mut ZipArchive<R>,
    dir: &Path,
    origin: &str,
    budget: &mut Budget,
) -> Result<(), Error> {
    if archive
        .decompressed_size()
        .is_some_and(|total| total > u128::from(budget.left))
    {
        return Err(budget.exceeded(origin));
    }
    for i in 0..archive.len() {
        let bad = |e: &dyn std::fmt::Display| Error::Package(format!("{origin}: {e}"));
        // skipped before it is opened: what is not loaded is neither decoded nor refused
        let skipped = match archive.name_for_index(i) {
            Some(name) => {
                let name = name.map_err(|e| bad(&e))?;
                NOT_LOADED.iter().any(|folder| name.starts_with(folder))
            }
            None => false,
        };
        if skipped {
            continue;
        }
        let entry = archive.by_index(i).map_err(|e| bad(&e))?;
        let name = entry.name().map_err(|e| bad(&e))?.into_owned();
        let relative = entry.enclosed_name().ok_or_else(|| {
            bad(&format!(
                "the entry {name} would land outside the folder; refused"
            ))
        })?;
        if entry.is_symlink() {
            return Err(Error::Package(format!(
                "{origin}: the entry {name} is a link; refused"
            )));
        }
        let path = dir.join(relative);
        let create = |dir: &Path| std::fs::create_dir_all(dir).map_err(io(dir));
        if entry.is_dir() {
            create(&path)?;
            continue;
        }
        if let Some(parent) = path.parent() {
            create(parent)?;
        }
        let mode = entry.unix_mode();
        let mut file = std::fs::File::create(&path).map_err(io(&path))?;
        let copied = copy_at_most(entry, &mut file, budget.left)
            .map_err(|e| Error::Package(format!("{origin}: {name}: {e}")))?
            .ok_or_else(|| budget.exceeded(origin))?;
        budget.left -= copied;
        // the library must stay loadable and nothing may become writable by others
        #[cfg(unix)]
        if let Some(mode) = mode {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&path, std::fs::Permissions::from_mode(mode & 0o755 | 0o600))
                .map_err(io(&path))?;
        }
    }
    Ok(())
}

/// The text of `entry` in a zip archive (an FMU or an SSP); `origin` names the archive in errors.
pub fn zip_text<R: Read + Seek>(
    archive: &mut zip::ZipArchive<R>,
    entry: &str,
    origin: &str,
) -> Result<String, Error> {
    let bytes = read_entry(archive, entry, origin, MAX_TEXT_BYTES)?;
    String::from_utf8(bytes).map_err(|_| Error::Package(format!("{origin}: {entry} is not UTF-8")))
}

/// A unit's modelDescription, read from its FMU archive.
pub fn model_description_of<R: Read + Seek>(
    fmu: R,
    origin: &str,
) -> Result<ModelDescription, Error> {
    let mut archive = zip::ZipArchive::new(fmu)
        .map_err(|e| Error::Package(format!("{origin}: not an FMU archive ({e})")))?;
    let xml = zip_text(&mut archive, "modelDescription.xml", origin)?;
    vifs_modeldescription::parse(&xml).map_err(|e| Error::Package(format!("{origin}: {e}")))
}

pub fn read_model_description(fmu: &Path) -> Result<ModelDescription, Error> {
    let file = std::fs::File::open(fmu).map_err(io(fmu))?;
    model_description_of(file, &fmu.display().to_string())
}
