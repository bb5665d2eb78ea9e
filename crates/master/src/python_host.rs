//! The Python C API for FMUs that expect it from their host. A pythonfmu FMU's library calls
//! the interpreter of the process that loads it and links no libpython, so a host that is not
//! Python (the `vifs` binary, a Rust test) cannot load it: `undefined symbol: _Py_NoneStruct`.
//! The loader names the missing symbol; the master then loads libpython into the global symbol
//! scope (`RTLD_GLOBAL`, as `LD_PRELOAD` would) and loads the FMU's library again, which finds
//! the API there and starts the interpreter itself (`Py_Initialize` when none runs). A process
//! that is Python already (the `vifs` module, fmpy) has the symbols and never gets here.
//!
//! Which libpython: `VIFS_LIBPYTHON` (a path), else the one of the Python `VIFS_PYTHON` names,
//! else of `python3` on the PATH, as its `sysconfig` tells (LIBDIR / INSTSONAME).

use std::path::PathBuf;
use std::sync::OnceLock;

/// Whether the loader's message says a library lacked a symbol of the Python C API.
pub fn lacks_python(message: &str) -> bool {
    message
        .split("undefined symbol: ")
        .skip(1)
        .any(|symbol| symbol.starts_with("Py") || symbol.starts_with("_Py"))
}

/// Loads libpython into the global symbol scope, once per process; kept loaded to the end.
#[cfg(not(unix))]
pub fn load() -> Result<(), String> {
    Err("the Python C API is loaded for an FMU on Unix only: start the host from Python".into())
}

/// Loads libpython into the global symbol scope, once per process; kept loaded to the end.
#[cfg(unix)]
pub fn load() -> Result<(), String> {
    static LOADED: OnceLock<Result<(), String>> = OnceLock::new();
    LOADED
        .get_or_init(|| {
            let path = libpython()?;
            // SAFETY: libpython's initialisers only set up its own state; the interpreter is
            // started by the FMU that needs it. The library stays loaded for the process.
            let library = unsafe {
                libloading::os::unix::Library::open(
                    Some(&path),
                    libloading::os::unix::RTLD_NOW | libloading::os::unix::RTLD_GLOBAL,
                )
            }
            .map_err(|e| format!("{}: {e}", path.display()))?;
            std::mem::forget(library);
            Ok(())
        })
        .clone()
}

/// The libpython to load (see the module's documentation).
#[cfg(unix)]
fn libpython() -> Result<PathBuf, String> {
    if let Some(path) = std::env::var_os("VIFS_LIBPYTHON") {
        return Ok(path.into());
    }
    let python = std::env::var_os("VIFS_PYTHON").unwrap_or_else(|| "python3".into());
    let script = "import os, sysconfig as s\n\
        if not s.get_config_var('Py_ENABLE_SHARED'): raise SystemExit('it has no shared libpython')\n\
        print(os.path.join(s.get_config_var('LIBDIR'), s.get_config_var('INSTSONAME')))";
    let fail = |why: String| {
        format!(
            "the FMU needs the Python C API from its host, and {} gives no libpython ({why}): set VIFS_LIBPYTHON to the library of the Python whose packages the FMU uses",
            PathBuf::from(&python).display()
        )
    };
    let out = std::process::Command::new(&python)
        .args(["-c", script])
        .output()
        .map_err(|e| fail(e.to_string()))?;
    if !out.status.success() {
        return Err(fail(String::from_utf8_lossy(&out.stderr).trim().to_owned()));
    }
    Ok(String::from_utf8_lossy(&out.stdout).trim().into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_loaders_message_names_the_python_api() {
        assert!(lacks_python(
            "/tmp/x/binaries/linux64/PyFlightController.so: undefined symbol: _Py_NoneStruct"
        ));
        assert!(lacks_python("lib.so: undefined symbol: PyLong_FromLong"));
        assert!(!lacks_python("lib.so: undefined symbol: fmi2GetReal"));
        assert!(!lacks_python("lib.so: cannot open shared object file"));
    }
}
