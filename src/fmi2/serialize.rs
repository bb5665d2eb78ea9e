//! Serialised FMU states (`fmi2SerializeFMUstate`): a versioned little-endian byte layout that
//! names the unit, its GUID (derived from its modelDescription, so another interface has
//! another) and the version of its internal state's layout ([`Model::STATE_LAYOUT`]), and ends
//! in a checksum, so a blob from another unit, another interface, another layout of the same
//! unit's state or a damaged buffer is refused by name instead of misread. What it holds is then
//! checked as input is ([`Snapshot::check`], and the unit's own [`Model::state`]) before it is used.
//!
//! Layout: magic "VIFSFMU\0", format version (u32), modelIdentifier and GUID (each a u32 length
//! and the bytes), state layout (u32), machine state (u32),
//! time, start time (f64), stop time flag (u8) + f64, last DoStep status (u32), the ended flag (u8), the Real,
//! Integer, Boolean (0 or 1) and String values (each a u32 count and the items; strings as a u32
//! length and bytes), a model flag (u8), the model's internal state (u32 count + f64s), and the FNV-1a
//! 64-bit hash of all the bytes before it (u64). FNV-1a folds in each byte by a xor and a
//! multiplication by an odd number, both one-to-one, so any change of a single byte (every
//! single-bit flip) changes the hash; written here, as it is five lines.

use super::instance::{Snapshot, check_values};
use super::interface::{Interface, Values};
use super::model::Model;
use super::state::State;
use super::state_cursor;
use super::types::fmi2Status;

const MAGIC: &[u8; 8] = b"VIFSFMU\0";
/// 3: unit states described by one function through a cursor (flags and lists in new places).
/// 4: the unit's name and its state layout version after the GUID.
/// 5: whether the unit ended the run, after the last DoStep status.
const FORMAT_VERSION: u32 = 5;
/// Magic and format version, before the unit's name.
const HEADER_BYTES: usize = 12;
const CHECKSUM_BYTES: usize = 8;

/// FNV-1a, 64 bits (Fowler, Noll, Vo; the offset basis and prime of the published constants);
/// `const`, so the tag's hash of a unit's GUID is computed at compile time.
pub const fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        hash = (hash ^ bytes[i] as u64).wrapping_mul(0x0100_0000_01b3);
        i += 1;
    }
    hash
}

pub fn to_bytes<M: Model>(s: &Snapshot<M>) -> Result<Vec<u8>, String> {
    let mut w = Writer(Vec::with_capacity(64 + 8 * s.values.real.len()));
    w.0.extend_from_slice(MAGIC);
    w.u32(FORMAT_VERSION);
    w.bytes(M::INTERFACE.model_identifier.as_bytes());
    w.bytes(M::INTERFACE.guid.as_bytes());
    w.u32(M::STATE_LAYOUT);
    w.u32(s.state as u32);
    w.f64(s.time);
    w.f64(s.start_time);
    w.u8(s.stop_time.is_some() as u8);
    w.f64(s.stop_time.unwrap_or(0.0));
    w.u32(s.last_step_status as u32);
    w.u8(s.ended as u8);
    w.u32(s.values.real.len() as u32);
    s.values.real.iter().for_each(|&x| w.f64(x));
    w.u32(s.values.integer.len() as u32);
    s.values
        .integer
        .iter()
        .for_each(|&x| w.0.extend_from_slice(&x.to_le_bytes()));
    w.u32(s.values.boolean.len() as u32);
    s.values.boolean.iter().for_each(|&x| w.u8(x as u8));
    w.u32(s.values.string.len() as u32);
    s.values.string.iter().for_each(|x| w.bytes(x.as_bytes()));
    match &s.model {
        Some(model) => {
            w.u8(1);
            let state = state_cursor::save(model)?;
            w.u32(state.len() as u32);
            state.iter().for_each(|&x| w.f64(x));
        }
        None => w.u8(0),
    }
    let checksum = fnv1a64(&w.0);
    w.0.extend_from_slice(&checksum.to_le_bytes());
    Ok(w.0)
}

/// The snapshot the bytes describe, checked for format (magic, version, checksum, unit, GUID,
/// state layout, counts, flags) and then for content like input: values, machine state, times,
/// and the model state by the unit itself.
pub fn from_bytes<M: Model>(bytes: &[u8]) -> Result<Snapshot<M>, String> {
    let mut r = Reader {
        bytes: payload(bytes)?,
        at: HEADER_BYTES,
    };
    same_unit::<M>(&mut r)?;
    let state =
        State::from_bits(r.u32()?).ok_or("serialised state has an unknown machine state")?;
    let time = r.f64()?;
    let start_time = r.f64()?;
    let stop_defined = r.flag("stop time flag")?;
    let stop = r.f64()?;
    let last_step_status = match r.u32()? {
        0 => fmi2Status::OK,
        2 => fmi2Status::Discard,
        other => return Err(format!("serialised state has a bad step status {other}")),
    };
    let ended = r.flag("ended flag")?;
    let values = read_values::<M>(&mut r)?;
    // the values decide what the model allocates: they pass the setters' checks first
    check_values(M::INTERFACE, &values).map_err(refused)?;
    let model = if r.flag("model flag")? {
        let n = r.u32()? as usize;
        let state = (0..n).map(|_| r.f64()).collect::<Result<Vec<_>, _>>()?;
        let mut model = M::new(&values, time)?;
        state_cursor::restore(&mut model, &state)
            .map_err(|reason| format!("serialised model state refused: {reason}"))?;
        Some(model)
    } else {
        None
    };
    if r.at != r.bytes.len() {
        return Err(format!(
            "serialised state has {} trailing bytes",
            r.bytes.len() - r.at
        ));
    }
    let snapshot = Snapshot {
        state,
        values,
        model,
        time,
        start_time,
        stop_time: stop_defined.then_some(stop),
        last_step_status,
        ended,
    };
    snapshot.check_resumable().map_err(refused)?;
    Ok(snapshot)
}

/// The unit, its interface and its state layout of the bytes are this FMU's, or the message
/// names which differs.
fn same_unit<M: Model>(r: &mut Reader) -> Result<(), String> {
    let (identifier, guid) = (r.bytes()?, r.bytes()?);
    let layout = r.u32()?;
    let Interface {
        model_identifier: ours,
        guid: our_guid,
        ..
    } = M::INTERFACE;
    let (identifier, guid) = (
        String::from_utf8_lossy(identifier),
        String::from_utf8_lossy(guid),
    );
    if identifier != *ours {
        Err(format!(
            "serialised state is of the unit {identifier} (GUID {guid}), this FMU is {ours} (GUID {our_guid})"
        ))
    } else if guid != *our_guid {
        Err(format!(
            "serialised state belongs to GUID {guid}, another interface of {ours} than this FMU's, GUID {our_guid}"
        ))
    } else if layout != M::STATE_LAYOUT {
        Err(format!(
            "serialised state lays out {ours}'s internal state in version {layout}, this FMU in version {}",
            M::STATE_LAYOUT
        ))
    } else {
        Ok(())
    }
}

fn refused(reason: String) -> String {
    format!("serialised state refused: {reason}")
}

/// The bytes before the checksum, once magic, version and checksum match.
fn payload(bytes: &[u8]) -> Result<&[u8], String> {
    let mut r = Reader { bytes, at: 0 };
    if r.take(8)? != MAGIC {
        return Err("not a serialised VIFS FMU state".into());
    }
    let version = r.u32()?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialised state has format version {version}, this FMU reads {FORMAT_VERSION}"
        ));
    }
    let (payload, checksum) = bytes
        .split_at_checked(bytes.len().saturating_sub(CHECKSUM_BYTES))
        .filter(|(payload, _)| payload.len() >= r.at)
        .ok_or("serialised state is truncated")?;
    if fnv1a64(payload).to_le_bytes() != checksum {
        return Err("serialised state is damaged or truncated: its checksum does not match".into());
    }
    Ok(payload)
}

/// The Real, Integer, Boolean and String values, each preceded by the count this unit has.
fn read_values<M: Model>(r: &mut Reader) -> Result<Values, String> {
    let [nr, ni, nb, ns] = M::INTERFACE.counts;
    let mut values = Values {
        real: Vec::with_capacity(nr),
        integer: Vec::with_capacity(ni),
        boolean: Vec::with_capacity(nb),
        string: Vec::with_capacity(ns),
    };
    r.count(nr, "Real")?;
    for _ in 0..nr {
        values.real.push(r.f64()?);
    }
    r.count(ni, "Integer")?;
    for _ in 0..ni {
        values
            .integer
            .push(i32::from_le_bytes(r.take(4)?.try_into().expect("4 bytes")));
    }
    r.count(nb, "Boolean")?;
    for _ in 0..nb {
        values.boolean.push(r.flag("Boolean value")?);
    }
    r.count(ns, "String")?;
    for _ in 0..ns {
        let s = std::str::from_utf8(r.bytes()?).map_err(|_| "serialised string is not UTF-8")?;
        values.string.push(s.to_owned());
    }
    Ok(values)
}

struct Writer(Vec<u8>);

impl Writer {
    fn u8(&mut self, x: u8) {
        self.0.push(x);
    }
    fn u32(&mut self, x: u32) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn f64(&mut self, x: f64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn bytes(&mut self, b: &[u8]) {
        self.u32(b.len() as u32);
        self.0.extend_from_slice(b);
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or("serialised state is truncated")?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn flag(&mut self, what: &str) -> Result<bool, String> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            other => Err(format!("serialised {what} is {other}, not 0 or 1")),
        }
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    fn bytes(&mut self) -> Result<&'a [u8], String> {
        let n = self.u32()? as usize;
        self.take(n)
    }
    fn count(&mut self, expected: usize, what: &str) -> Result<(), String> {
        let n = self.u32()? as usize;
        if n == expected {
            Ok(())
        } else {
            Err(format!(
                "serialised state has {n} {what} values, this FMU has {expected}"
            ))
        }
    }
}
