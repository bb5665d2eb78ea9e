//! The tag in front of every block this runtime hands a host (an `fmi2Component`, an
//! `fmi2FMUstate`): a magic number saying what the block is and the GUID of the unit it belongs
//! to, checked before the block is used and cleared with a volatile write when it is freed. So a
//! pointer to a block of another unit (another FMU built on this runtime, another unit type in the
//! same library), to one of the other kind, a freed one (most likely) or a stray pointer that
//! happens to point at readable memory is refused with fmi2Error instead of misread.
//!
//! What no check can do: a pointer into unmapped memory faults on the first read, and a freed
//! block may have been reused (then its bytes are someone else's, whose first 80 are unlikely
//! to be a magic number, this unit's GUID hash and its GUID). A heap block with a magic u64 and
//! the unit's identity first is the usual practical answer (the FMI standard gives a host no
//! way to ask).

use super::model::Model;
use super::serialize::fnv1a64;

/// Bytes of the GUID kept in the tag (a GUID in braces has 38).
const GUID_TAG: usize = 64;

/// What a tagged block is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub(super) enum Kind {
    Instance = u64::from_le_bytes(*b"VIFSINST"),
    State = u64::from_le_bytes(*b"VIFSSNAP"),
}

/// A value behind its tag, first (`repr(C)`): the tag is at the same place for every unit and
/// every kind, so reading it is sound for any block of this runtime's.
#[repr(C)]
pub(super) struct Tagged<T> {
    magic: u64,
    /// The unit's GUID hashed (FNV-1a), what each call compares: a word, where comparing the
    /// GUID's bytes on every fmi2GetReal cost a tenth of a flight.
    unit: u64,
    /// The GUID itself, for the message when `unit` is another's.
    guid: [u8; GUID_TAG],
    pub(super) value: T,
}

/// Why a pointer is not a block of the kind and unit asked for.
#[derive(Debug, PartialEq)]
pub(super) enum Refused {
    Null,
    Misaligned,
    /// No tag of this kind: freed, another kind, or not this runtime's.
    Untagged,
    /// A block of this kind of another unit, whose GUID this is.
    OtherUnit(String),
}

/// The GUID's first bytes, zero-padded.
fn guid_tag<M: Model>() -> [u8; GUID_TAG] {
    let mut tag = [0; GUID_TAG];
    let guid = M::INTERFACE.guid.as_bytes();
    let n = guid.len().min(GUID_TAG);
    tag[..n].copy_from_slice(&guid[..n]);
    tag
}

impl<T> Tagged<T> {
    /// `value` on the heap behind the tag of `kind` for unit `M`, as the host's pointer.
    pub(super) fn boxed<M: Model>(kind: Kind, value: T) -> *mut Tagged<T> {
        Box::into_raw(Box::new(Tagged {
            magic: kind as u64,
            unit: const { fnv1a64(M::INTERFACE.guid.as_bytes()) },
            guid: guid_tag::<M>(),
            value,
        }))
    }

    /// The block behind `ptr`, once its tag says it is a `kind` of unit `M`.
    ///
    /// # Safety
    /// `ptr` is NULL or points to readable memory of at least the tag's size (a host's pointer
    /// under FMI 2.0: one of this runtime's blocks, of this unit or another); nothing else uses
    /// the block during the borrow.
    pub(super) unsafe fn get<'a, M: Model>(
        ptr: *mut std::ffi::c_void,
        kind: Kind,
    ) -> Result<&'a mut Tagged<T>, Refused> {
        let tagged = ptr as *mut Tagged<T>;
        if tagged.is_null() {
            return Err(Refused::Null);
        }
        if !tagged.is_aligned() {
            return Err(Refused::Misaligned);
        }
        // the tag only: the value is not touched until the tag matches
        // SAFETY: not NULL and aligned, and by the contract readable for the tag, whose place is
        // the same in every block of this runtime (`repr(C)`, first).
        let (magic, unit) = unsafe { ((*tagged).magic, (*tagged).unit) };
        if magic != kind as u64 {
            return Err(Refused::Untagged);
        }
        if unit != const { fnv1a64(M::INTERFACE.guid.as_bytes()) } {
            // SAFETY: as for the words above, within the tag.
            let guid = unsafe { (*tagged).guid };
            let guid = String::from_utf8_lossy(&guid);
            return Err(Refused::OtherUnit(guid.trim_end_matches('\0').to_owned()));
        }
        // SAFETY: the tag says it is a live `Tagged<T>` of this kind and unit (the kind fixes `T`
        // for unit `M`), which by the contract only this call uses.
        Ok(unsafe { &mut *tagged })
    }

    /// Frees the block behind `ptr` after [`Tagged::get`] accepted it, clearing its tag first:
    /// a second free, or a use after this one, then most likely finds no tag.
    ///
    /// # Safety
    /// `ptr` is a block [`Tagged::get`] accepted, which nothing uses after this call.
    pub(super) unsafe fn free(ptr: *mut Tagged<T>) {
        // SAFETY: by the contract a block of `Tagged::boxed` (`Box::into_raw`), freed once.
        let mut tagged = unsafe { Box::from_raw(ptr) };
        // volatile: a plain store just before the memory is freed is a dead store the optimiser
        // may remove
        // SAFETY: a valid, aligned place of the box.
        unsafe { std::ptr::write_volatile(&mut tagged.magic, 0) };
        drop(tagged);
    }
}
