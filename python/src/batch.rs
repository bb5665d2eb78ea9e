//! Flights stepped together, one call for all, on threads with the GIL released: the vector
//! environment of `vifs.gym` (`FlightVectorEnv`).

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;

use super::{Flight, Termination, python_error, termination};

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

    /// Steps the flights at `indices`, each `base_steps[i]` base steps with `commands[i]` given
    /// first; per flight, the observation reached and who ended it, if a unit did.
    fn step(
        &self,
        py: Python<'_>,
        indices: Vec<usize>,
        commands: Vec<Vec<f64>>,
        base_steps: Vec<usize>,
    ) -> PyResult<Vec<(Vec<f64>, Termination)>> {
        let n = self.flights.len();
        if commands.len() != indices.len() || base_steps.len() != indices.len() {
            return Err(PyValueError::new_err(format!(
                "{} indices, {} commands and {} step counts: give one of each per flight stepped",
                indices.len(),
                commands.len(),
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
        let mut out = Vec::with_capacity(indices.len());
        for step in stepped {
            let step = step
                .map_err(|_| PyValueError::new_err("a flight's thread panicked"))?
                .map_err(|e| python_error(&e))?;
            out.push((step.observation, termination(step.terminated.as_ref())));
        }
        Ok(out)
    }
}
