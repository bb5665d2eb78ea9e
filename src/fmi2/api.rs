//! The FMI 2.0 C entry points as generic functions over the unit's [`Model`]; the
//! `export_fmi2!` macro gives them their C names. Each converts the raw arguments, runs the call on
//! the [`Instance`] inside `catch_unwind` (a panic never unwinds into the host: it is reported as
//! fmi2Fatal and the instance is marked unusable), and logs the reason of any status but OK.
//!
//! A panic hook, installed once by the first call, keeps the panics of these calls off the host's
//! stderr: their message and place go through the FMI logger instead. Panics elsewhere (the host
//! may be a Rust program sharing this std, as the tests linking this module are) go to the hook
//! that was there before. A unit's library (`export_fmi2!`) carries its own copy of std, which
//! only its FMI calls run, so there every panic is one of a call ([`own_std`]).
//!
//! # Safety
//! Every function takes the pointers a host passes under the FMI 2.0 standard: a component from
//! `fmi2Instantiate` (or NULL), and arrays of the stated lengths. Components and FMU states carry
//! a tag (`tag.rs`), checked before use: one of another unit or FMU built on this runtime, or a
//! freed one, is refused with fmi2Error; the contract left is that the pointer is readable.
#![allow(clippy::missing_safety_doc)] // one contract for all, stated above

use std::cell::Cell;
use std::ffi::{CStr, CString, c_int};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Once;
use std::sync::atomic::{AtomicBool, Ordering};

use super::instance::{Instance, Outcome, Snapshot, error};
use super::logger::Logger;
use super::model::Model;
use super::serialize;
pub use super::state::Function;
use super::state::State;
use super::tag::{Kind, Refused, Tagged};
use super::types::*;
use super::uri;

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

thread_local! {
    /// Set while this thread runs an FMI call: its panics are reported through the logger.
    static IN_CALL: Cell<bool> = const { Cell::new(false) };
    /// Where the last panic of an FMI call happened, kept by the hook for the message.
    static PANIC_AT: Cell<Option<String>> = const { Cell::new(None) };
}

/// Set by [`own_std`]: every panic this std sees is one of an FMI call.
static OWN_STD: AtomicBool = AtomicBool::new(false);

/// Says that this std is the library's own (a cdylib's, which links std in statically: the
/// host and other libraries have theirs), so that only this library's FMI calls run it and no
/// call needs to mark its thread: in a library loaded with dlopen every look-up of the
/// thread-local [`IN_CALL`] is a call to `__tls_get_addr`. `export_fmi2!`'s `fmi2Instantiate`
/// calls it, before any call on an instance.
pub fn own_std() {
    OWN_STD.store(true, Ordering::Relaxed);
}

#[inline] // after the first call, one load of a flag in every call
fn install_panic_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if OWN_STD.load(Ordering::Relaxed) || IN_CALL.get() {
                PANIC_AT.set(info.location().map(|l| l.to_string()));
            } else {
                previous(info);
            }
        }));
    });
}

/// Runs `call`, containing a panic: its message and place as the error.
fn contained<R>(call: impl FnOnce() -> R) -> Result<R, String> {
    install_panic_hook();
    // one `catch_unwind` (a second one, in a branch, was not inlined: it cost more than the
    // look-ups it saved)
    let marked = !OWN_STD.load(Ordering::Relaxed);
    let outer = marked && IN_CALL.replace(true);
    let result = catch_unwind(AssertUnwindSafe(call));
    if marked {
        IN_CALL.set(outer);
    }
    result.map_err(|payload| match PANIC_AT.take() {
        Some(at) => format!("{} at {at}", panic_message(&*payload)),
        None => panic_message(&*payload),
    })
}

/// Runs `call` on the instance behind `c` and turns its outcome into a status. A `c` that is
/// not an instance of this unit ([`Tagged::get`]: NULL, another unit's, freed) is fmi2Error,
/// with nothing logged: its logger is not ours to call.
pub(super) unsafe fn with_instance<M: Model>(
    c: fmi2Component,
    call: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> fmi2Status {
    // SAFETY: by the contract `c` is NULL or a component of `instantiate` (of this unit or
    // another), which FMI 2.0 lets only one call at a time use; the tag is checked before use.
    let Ok(tagged) = (unsafe { Tagged::<Instance<M>>::get::<M>(c, Kind::Instance) }) else {
        return fmi2Status::Error;
    };
    let instance = &mut tagged.value;
    match contained(|| call(&mut *instance)) {
        Ok(Ok(())) => fmi2Status::OK,
        Ok(Err(failure)) => {
            instance.logger.status(failure.status, &failure.message);
            failure.status
        }
        Err(panic) => {
            instance.fail(State::Fatal);
            let message = format!("internal error (please report): {panic}");
            let _ = contained(|| instance.logger.status(fmi2Status::Fatal, &message));
            fmi2Status::Fatal
        }
    }
}

/// A host array as a slice; NULL is accepted only for an empty array.
pub(super) unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Outcome<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(null_array(what, n))
    } else {
        // SAFETY: not NULL, and by the contract `n` values the host owns for the length of the call.
        Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

pub(super) unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Outcome<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(null_array(what, n))
    } else {
        // SAFETY: not NULL, and by the contract `n` values the host owns for the length of the call,
        // which nothing else reads or writes meanwhile.
        Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

/// Out of line, so that the calls that pass arrays prepare no message on their way.
#[cold]
#[inline(never)]
fn null_array(what: &str, n: usize) -> super::instance::Failure {
    error(format!("{what} is NULL but its length is {n}"))
}

unsafe fn string(ptr: fmi2String, what: &str) -> Outcome<String> {
    if ptr.is_null() {
        return Err(error(format!("{what} is NULL")));
    }
    // SAFETY: not NULL, and an fmi2String: a NUL-terminated string of the host's for the call.
    unsafe { CStr::from_ptr(ptr) }
        .to_str()
        .map(str::to_owned)
        .map_err(|_| error(format!("{what} is not UTF-8")))
}

pub(super) unsafe fn out<'a, T>(ptr: *mut T, what: &str) -> Outcome<&'a mut T> {
    // SAFETY: NULL gives None; otherwise an out-argument the host passes for the call.
    unsafe { ptr.as_mut() }.ok_or_else(|| error(format!("{what} is NULL")))
}

pub fn get_types_platform() -> fmi2String {
    FMI2_TYPES_PLATFORM.as_ptr()
}

pub fn get_version() -> fmi2String {
    FMI2_VERSION.as_ptr()
}

/// What `fmi2Instantiate` checks: the FMU type offered, the GUID; and the resource directory of
/// `resource_location`, which the units do not use (one unusable is a warning, through `logger`).
///
/// # Safety
/// `guid` and `resource_location` are NULL or NUL-terminated strings of the host's.
unsafe fn instantiation<M: Model>(
    fmu_type: c_int,
    guid: fmi2String,
    resource_location: fmi2String,
    logger: &Logger,
) -> Outcome<Option<std::path::PathBuf>> {
    let offered = fmu_type == fmi2Type::CoSimulation as c_int
        || (fmu_type == fmi2Type::ModelExchange as c_int && M::INTERFACE.model_exchange);
    if !offered {
        return Err(error(format!(
            "{} is {}, not fmuType {fmu_type}",
            M::INTERFACE.model_identifier,
            if M::INTERFACE.model_exchange {
                "co-simulation and Model Exchange"
            } else {
                "a co-simulation FMU only"
            }
        )));
    }
    // SAFETY: the host's GUID, NULL or NUL-terminated (`string` refuses NULL).
    let guid = unsafe { string(guid, "GUID") }?;
    if guid != M::INTERFACE.guid {
        return Err(error(format!(
            "GUID {guid} does not match {} of this {} FMU",
            M::INTERFACE.guid,
            M::INTERFACE.model_identifier
        )));
    }
    // The units ship no resources, so an unusable location (not UTF-8, not a local file
    // URI, a NUL in its path) is only worth a warning.
    if resource_location.is_null() {
        return Ok(None);
    }
    // SAFETY: not NULL (checked above), and an fmi2String of the host's.
    let location = unsafe { CStr::from_ptr(resource_location) }
        .to_str()
        .map_err(|_| "fmuResourceLocation is not UTF-8".to_owned())
        .and_then(uri::resource_directory);
    match location {
        Ok(dir) => Ok(Some(dir)),
        Err(reason) => {
            logger.status(fmi2Status::Warning, &reason);
            Ok(None)
        }
    }
}

pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: c_int,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    // SAFETY: NULL gives None; otherwise the host's callback functions, valid as long as the
    // instance (FMI 2.0 section 2.1.5).
    let Some(functions) = (unsafe { functions.as_ref() }) else {
        return std::ptr::null_mut();
    };
    let result = contained(|| {
        // SAFETY: the host's instance name, NULL or NUL-terminated (`string` refuses NULL).
        let name = unsafe { string(instance_name, "instanceName") };
        let logger = Logger::new(
            functions.logger,
            functions.component_environment,
            name.as_deref().unwrap_or("(unnamed)"),
            M::INTERFACE.log_categories,
            logging_on != FMI2_FALSE,
        );
        let model_exchange = fmu_type == fmi2Type::ModelExchange as c_int;
        let checked = name
            .as_ref()
            .map_err(|f| error(f.message.clone()))
            .and_then(|_| {
                // SAFETY: the host's GUID and resource location, NULL or NUL-terminated.
                unsafe { instantiation::<M>(fmu_type, guid, resource_location, &logger) }
            });
        match checked {
            Ok(resources) => {
                logger.event(&format!("instantiated; resources: {resources:?}"));
                let instance = Instance::<M>::new(logger, model_exchange);
                Tagged::boxed::<M>(Kind::Instance, instance) as fmi2Component
            }
            Err(failure) => {
                logger.status(
                    fmi2Status::Error,
                    &format!("fmi2Instantiate: {}", failure.message),
                );
                std::ptr::null_mut()
            }
        }
    });
    result.unwrap_or(std::ptr::null_mut())
}

/// Frees the instance `c`; a `c` that is not an instance of this unit is left alone.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    // SAFETY: by the contract `c` is NULL or a component of `instantiate`, checked by its tag.
    if let Ok(tagged) = unsafe { Tagged::<Instance<M>>::get::<M>(c, Kind::Instance) } {
        // SAFETY: an instance of this unit, which FMI 2.0 frees once, after its last call.
        let _ = contained(|| unsafe { Tagged::free(tagged) });
    }
}

pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| {
            let names = slice(categories, n, "categories")?
                .iter()
                .map(|&p| string(p, "category"))
                .collect::<Outcome<Vec<_>>>()?;
            i.set_debug_logging(logging_on != FMI2_FALSE, &names)
        })
    }
}

pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: fmi2Boolean,
    stop_time: f64,
) -> fmi2Status {
    let stop = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe { with_instance::<M>(c, |i| i.setup_experiment(start_time, stop)) }
}

pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe { with_instance::<M>(c, |i| i.enter_initialization_mode()) }
}

pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe { with_instance::<M>(c, |i| i.exit_initialization_mode()) }
}

pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe { with_instance::<M>(c, |i| i.terminate()) }
}

pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe { with_instance::<M>(c, |i| i.reset()) }
}

pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| {
            i.get_real(slice(vr, n, "vr")?, slice_mut(value, n, "value")?)
        })
    }
}

pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| {
            i.get_integer(slice(vr, n, "vr")?, slice_mut(value, n, "value")?)
        })
    }
}

pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| {
            i.get_boolean(slice(vr, n, "vr")?, slice_mut(value, n, "value")?)
        })
    }
}

pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| {
            let out = slice_mut(value, n, "value")?;
            let strings = i.get_string(slice(vr, n, "vr")?)?;
            i.returned_strings = strings
                .into_iter()
                .map(|s| CString::new(s).unwrap_or_default())
                .collect();
            for (o, s) in out.iter_mut().zip(&i.returned_strings) {
                *o = s.as_ptr();
            }
            Ok(())
        })
    }
}

pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| {
            i.set_real(slice(vr, n, "vr")?, slice(value, n, "value")?)
        })
    }
}

pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| {
            i.set_integer(slice(vr, n, "vr")?, slice(value, n, "value")?)
        })
    }
}

pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| {
            i.set_boolean(slice(vr, n, "vr")?, slice(value, n, "value")?)
        })
    }
}

pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| {
            let values = slice(value, n, "value")?
                .iter()
                .map(|&p| string(p, "string value"))
                .collect::<Outcome<Vec<_>>>()?;
            i.set_string(slice(vr, n, "vr")?, values)
        })
    }
}

/// The snapshot behind `state`, once its tag says it is one of this unit's.
unsafe fn snapshot_mut<'a, M: Model>(state: fmi2FMUstate) -> Outcome<&'a mut Snapshot<M>> {
    // SAFETY: a host's fmi2FMUstate, by the contract NULL or one `store` made (of this unit or
    // another); the tag is checked before use.
    match unsafe { Tagged::<Snapshot<M>>::get::<M>(state, Kind::State) } {
        Ok(tagged) => Ok(&mut tagged.value),
        Err(Refused::Null) => Err(error("FMUstate is NULL")),
        Err(Refused::Misaligned) => Err(error("FMUstate is not a state of this FMU (misaligned)")),
        Err(Refused::Untagged) => Err(error(
            "FMUstate is not an FMU state of this runtime (freed, or from another FMU)",
        )),
        Err(Refused::OtherUnit(guid)) => Err(error(format!(
            "FMUstate belongs to GUID {guid}, this FMU is {}",
            M::INTERFACE.guid
        ))),
    }
}

/// Stores `snapshot` in the state `*slot` names, or in a new one if it is NULL (FMI 2.0).
unsafe fn store<M: Model>(slot: &mut fmi2FMUstate, snapshot: Snapshot<M>) -> Outcome {
    if slot.is_null() {
        *slot = Tagged::boxed::<M>(Kind::State, snapshot) as fmi2FMUstate;
    } else {
        // SAFETY: a state the host passes back, checked by its tag before it is written.
        *unsafe { snapshot_mut::<M>(*slot) }? = snapshot;
    }
    Ok(())
}

pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| {
            let slot = out(state, "FMUstate")?;
            let snapshot = i.snapshot()?;
            store(slot, snapshot)
        })
    }
}

pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe { with_instance::<M>(c, |i| i.restore(snapshot_mut::<M>(state)?)) }
}

pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| {
            i.check(Function::FreeFMUstate)?;
            let slot = out(state, "FMUstate")?;
            if !slot.is_null() {
                snapshot_mut::<M>(*slot)?;
                Tagged::<Snapshot<M>>::free(*slot as *mut _);
                *slot = std::ptr::null_mut();
            }
            Ok(())
        })
    }
}

pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| {
            i.check(Function::SerializedFMUstateSize)?;
            *out(size, "size")? = serialize::to_bytes(snapshot_mut::<M>(state)?)
                .map_err(error)?
                .len();
            Ok(())
        })
    }
}

pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| {
            i.check(Function::SerializeFMUstate)?;
            let data = serialize::to_bytes(snapshot_mut::<M>(state)?).map_err(error)?;
            if data.len() > size {
                return Err(error(format!(
                    "buffer of {size} bytes is too small for {} bytes",
                    data.len()
                )));
            }
            slice_mut(bytes as *mut u8, data.len(), "serializedState")?.copy_from_slice(&data);
            Ok(())
        })
    }
}

pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| {
            i.check(Function::DeSerializeFMUstate)?;
            let slot = out(state, "FMUstate")?;
            let snapshot =
                serialize::from_bytes::<M>(slice(bytes as *const u8, size, "serializedState")?)
                    .map_err(error)?;
            i.check_kind(&snapshot)?;
            store(slot, snapshot)
        })
    }
}

pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    unknown: *const fmi2ValueReference,
    n_unknown: usize,
    known: *const fmi2ValueReference,
    n_known: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| {
            i.directional_derivative(
                slice(unknown, n_unknown, "vUnknown_ref")?,
                slice(known, n_known, "vKnown_ref")?,
                slice(dv_known, n_known, "dvKnown")?,
                slice_mut(dv_unknown, n_unknown, "dvUnknown")?,
            )
        })
    }
}

/// Functions of capabilities the units do not declare (output derivatives, asynchronous
/// steps): a state check, then fmi2Error with the reason.
pub unsafe fn unsupported<M: Model>(
    c: fmi2Component,
    function: Function,
    reason: &str,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| {
            i.check(function)?;
            Err(error(format!("{function}: {reason}")))
        })
    }
}

pub unsafe fn set_real_input_derivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| {
            i.set_real_input_derivatives(
                slice(vr, n, "vr")?,
                slice(order, n, "order")?,
                slice(value, n, "value")?,
            )
        })
    }
}

pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    time: f64,
    step: f64,
    _no_set_prior: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe { with_instance::<M>(c, |i| i.do_step(time, step)) }
}

pub unsafe fn get_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| match kind {
            FMI2_DO_STEP_STATUS => {
                let status = i.do_step_status()?;
                *out(value, "value")? = status;
                Ok(())
            }
            _ => Err(error(format!(
                "fmi2GetStatus: status kind {kind} is not an fmi2Status query"
            ))),
        })
    }
}

pub unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut f64,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| match kind {
            FMI2_LAST_SUCCESSFUL_TIME => {
                let time = i.last_successful_time()?;
                *out(value, "value")? = time;
                Ok(())
            }
            _ => Err(error(format!(
                "fmi2GetRealStatus: status kind {kind} is not a Real query"
            ))),
        })
    }
}

pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe {
        with_instance::<M>(c, |i| match kind {
            FMI2_TERMINATED => {
                let terminated = i.terminated()?;
                *out(value, "value")? = if terminated { FMI2_TRUE } else { FMI2_FALSE };
                Ok(())
            }
            _ => Err(error(format!(
                "fmi2GetBooleanStatus: status kind {kind} is not a Boolean query"
            ))),
        })
    }
}

pub unsafe fn get_integer_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind) -> fmi2Status {
    // SAFETY: the host's `c` (the module's contract); `with_instance` refuses NULL.
    unsafe {
        unsupported::<M>(
            c,
            Function::GetIntegerStatus,
            &format!("no Integer status kind {kind} in FMI 2.0"),
        )
    }
}

pub unsafe fn get_string_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind) -> fmi2Status {
    let reason = if kind == FMI2_PENDING_STATUS {
        "no step is pending: the units step synchronously".to_owned()
    } else {
        format!("status kind {kind} is not a String query")
    };
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe { unsupported::<M>(c, Function::GetStringStatus, &reason) }
}

pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` and the arrays are the host's, as FMI 2.0 passes them (the module's contract); `with_instance`, `slice`, `out` and `string` refuse NULLs.
    unsafe { unsupported::<M>(c, Function::CancelStep, "the units step synchronously") }
}
