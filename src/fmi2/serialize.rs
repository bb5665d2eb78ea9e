//! Serialised FMU states (`fmi2SerializeFMUstate`): a versioned little-endian byte layout that
//! names the unit's GUID, so a blob from another unit, another interface version or a damaged
//! buffer is refused instead of misread.
//!
//! Layout: magic "VIFSFMU\0", format version (u32), GUID (u32 length + bytes), state (u32),
//! time, start time (f64), stop time flag (u8) + f64, last DoStep status (u32), the Real,
//! Integer, Boolean and String values (each a u32 count + items; strings as u32 length + bytes),
//! a model flag (u8) and the model's internal state (u32 count + f64s).

use super::instance::Snapshot;
use super::interface::Values;
use super::model::Model;
use super::state::State;
use super::types::fmi2Status;

const MAGIC: &[u8; 8] = b"VIFSFMU\0";
const FORMAT_VERSION: u32 = 1;

pub fn to_bytes<M: Model>(s: &Snapshot<M>) -> Vec<u8> {
    let mut w = Writer(Vec::with_capacity(64 + 8 * s.values.real.len()));
    w.0.extend_from_slice(MAGIC);
    w.u32(FORMAT_VERSION);
    w.bytes(M::INTERFACE.guid.as_bytes());
    w.u32(s.state as u32);
    w.f64(s.time);
    w.f64(s.start_time);
    w.u8(s.stop_time.is_some() as u8);
    w.f64(s.stop_time.unwrap_or(0.0));
    w.u32(s.last_step_status as u32);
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
            let state = model.state();
            w.u32(state.len() as u32);
            state.iter().for_each(|&x| w.f64(x));
        }
        None => w.u8(0),
    }
    w.0
}

pub fn from_bytes<M: Model>(bytes: &[u8]) -> Result<Snapshot<M>, String> {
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
    let guid = r.bytes()?;
    if guid != M::INTERFACE.guid.as_bytes() {
        return Err(format!(
            "serialised state belongs to GUID {}, this FMU is {}",
            String::from_utf8_lossy(guid),
            M::INTERFACE.guid
        ));
    }
    let state =
        State::from_bits(r.u32()?).ok_or("serialised state has an unknown machine state")?;
    let time = r.f64()?;
    let start_time = r.f64()?;
    let stop_defined = r.u8()? != 0;
    let stop = r.f64()?;
    let last_step_status = match r.u32()? {
        0 => fmi2Status::OK,
        2 => fmi2Status::Discard,
        other => return Err(format!("serialised state has a bad step status {other}")),
    };
    let [nr, ni, nb, ns] = M::INTERFACE.counts;
    let mut values = Values {
        real: vec![],
        integer: vec![],
        boolean: vec![],
        string: vec![],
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
        values.boolean.push(r.u8()? != 0);
    }
    r.count(ns, "String")?;
    for _ in 0..ns {
        let s = std::str::from_utf8(r.bytes()?).map_err(|_| "serialised string is not UTF-8")?;
        values.string.push(s.to_owned());
    }
    let model = if r.u8()? != 0 {
        let n = r.u32()? as usize;
        let state = (0..n).map(|_| r.f64()).collect::<Result<Vec<_>, _>>()?;
        let mut model = M::new(&values, time)?;
        model.set_state(&state)?;
        Some(model)
    } else {
        None
    };
    if r.at != bytes.len() {
        return Err(format!(
            "serialised state has {} trailing bytes",
            bytes.len() - r.at
        ));
    }
    Ok(Snapshot {
        state,
        values,
        model,
        time,
        start_time,
        stop_time: stop_defined.then_some(stop),
        last_step_status,
    })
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
