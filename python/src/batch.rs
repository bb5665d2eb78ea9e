//! Flights stepped together, one call for all, on threads with the GIL released: the vector
//! environment of `vifs.gym` (`FlightVectorEnv`).

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use rayon::prelude::*;

use super::{Flight, Termination, bytes, python_error, termination};

/// Flights (`vifs._native.Flight`) stepped together on a pool of `threads` threads (default:
/// every core), kept for the batch's life: a step spawns none.
#[pyclass(frozen)]
pub struct FlightBatch {
    flights: Vec<Py<Flight>>,
    pool: rayon::ThreadPool,
}

#[pymethods]
impl FlightBatch {
    #[new]
    #[pyo3(signature = (flights, threads=None))]
    fn new(flights: Vec<Py<Flight>>, threads: Option<usize>) -> PyResult<FlightBatch> {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let threads = threads.unwrap_or(cores);
        if threads == 0 {
            return Err(PyValueError::new_err(
                "threads=0: give 1 or more, or None for every core",
            ));
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.min(flights.len().max(1)))
            .thread_name(|i| format!("vifs-flights-{i}"))
            .build()
            .map_err(|e| PyValueError::new_err(format!("the batch's threads: {e}")))?;
        Ok(FlightBatch { flights, pool })
    }

    /// Steps the flights at `indices`, each `base_steps[i]` base steps with its row of
    /// `commands` given first (float64 bytes, a row of each flight's command count per index);
    /// the observations reached, a row per index in the same bytes, and per flight who ended
    /// it, if a unit did. Bytes rather than lists: the vector environment's step converts no
    /// number one at a time.
    fn step<'py>(
        &self,
        py: Python<'py>,
        indices: Vec<usize>,
        commands: &[u8],
        base_steps: Vec<usize>,
    ) -> PyResult<(Bound<'py, PyBytes>, Vec<Termination>)> {
        let n = self.flights.len();
        if base_steps.len() != indices.len() {
            return Err(PyValueError::new_err(format!(
                "{} indices and {} step counts: give one of each per flight stepped",
                indices.len(),
                base_steps.len()
            )));
        }
        let mut seen = vec![false; n];
        for &i in &indices {
            if i >= n || std::mem::replace(&mut seen[i], true) {
                return Err(PyValueError::new_err(format!(
                    "index {i}: give each of the {n} flights' indices at most once"
                )));
            }
        }
        let owners: Vec<PyRef<'_, Flight>> = indices
            .iter()
            .map(|&i| self.flights[i].bind(py).borrow())
            .collect();
        let mut guards: Vec<_> = owners.iter().map(|f| f.flight()).collect();
        let commands = float64s(commands, guards.iter().map(|f| f.command_names().len()))?;
        let mut work: Vec<_> = guards
            .iter_mut()
            .zip(commands.iter().zip(&base_steps))
            .map(|(flight, (c, &steps))| (&mut **flight, c.as_slice(), steps))
            .collect();
        let stepped: Vec<_> = py.detach(|| {
            self.pool.install(|| {
                work.par_iter_mut()
                    .map(|(flight, c, steps)| {
                        let step = || flight.step(Some(c), *steps);
                        std::panic::catch_unwind(std::panic::AssertUnwindSafe(step))
                    })
                    .collect()
            })
        });
        let mut observations = Vec::new();
        let mut ended = Vec::with_capacity(indices.len());
        for step in stepped {
            let step = step
                .map_err(|_| PyValueError::new_err("a flight's thread panicked"))?
                .map_err(|e| python_error(&e))?;
            observations.extend_from_slice(&step.observation);
            ended.push(termination(step.terminated.as_ref()));
        }
        Ok((bytes(py, &observations), ended))
    }
}

/// `bytes` (native float64s) cut into rows of the given lengths, which must use them all.
fn float64s(bytes: &[u8], rows: impl Iterator<Item = usize>) -> PyResult<Vec<Vec<f64>>> {
    let mut values = bytes.chunks_exact(8).map(|b| {
        let mut x = [0; 8];
        x.copy_from_slice(b);
        f64::from_ne_bytes(x)
    });
    let mut out = Vec::new();
    let mut wanted = 0;
    for len in rows {
        wanted += len;
        out.push(values.by_ref().take(len).collect::<Vec<_>>());
    }
    if bytes.len() != 8 * wanted {
        return Err(PyValueError::new_err(format!(
            "commands of {} bytes: give {wanted} float64s ({} bytes), each flight's commands in a row",
            bytes.len(),
            8 * wanted
        )));
    }
    Ok(out)
}
