//! `vifs_master::flight::Flight` on the packaged tunnel: the cost of a reset (the units' saved
//! initial states restored, and with a seed every unit reset and initialised again) and the
//! wingbeats per second a flight steps, with the FlightController unit and with the commands
//! given from outside (the unit running for its observation, and left out). Run
//! `cargo run --release -p vifs-cli -- package` first. Asserts nothing.

use std::path::Path;
use std::time::Instant;

use vifs_master::flight::{Controller, Flight, FlightOptions};
use vifs_master::system::{Choice, System};

fn open(controller: Controller, start_commands: Option<Vec<f64>>, leave_out: bool) -> Flight {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/ssp/tunnel.ssp");
    assert!(
        path.exists(),
        "run `cargo run --release -p vifs-cli -- package` first"
    );
    let system = System::open(&path, &Choice::default()).unwrap();
    let options = FlightOptions {
        controller,
        start_commands,
        leave_out_controller: leave_out,
        ..FlightOptions::default()
    };
    Flight::open(system, options).unwrap()
}

/// The best of `runs` timings of `f` [s]: on this shared machine the least disturbed.
fn best(runs: usize, mut f: impl FnMut()) -> f64 {
    (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let opened = Instant::now();
    let mut flight = open(Controller::Unit, None, false);
    let trim = flight.commands().unwrap();
    println!(
        "tunnel flight opened (unpacked, instantiated, initialised) in {:.1} ms",
        opened.elapsed().as_secs_f64() * 1e3
    );
    let n = flight.wingbeat_steps();
    flight.step(None, 10 * n).unwrap();
    let reset = best(50, || {
        flight.reset(None, &[]).unwrap();
    });
    println!(
        "reset (saved initial states restored): {:.3} ms",
        reset * 1e3
    );
    let mut seed = 0;
    let seeded = best(20, || {
        seed += 1;
        flight.reset(Some(seed), &[]).unwrap();
    });
    println!(
        "reset with a seed (fmi2Reset, initialised again): {:.3} ms",
        seeded * 1e3
    );
    let snapshot = flight.state().unwrap();
    let restore = best(50, || flight.restore(&snapshot).unwrap());
    println!("restore of a state: {:.3} ms", restore * 1e3);
    for (controller, leave_out, name) in [
        (Controller::Unit, false, "the FlightController unit"),
        (
            Controller::External,
            false,
            "the unit's trim given each wingbeat",
        ),
        (
            Controller::External,
            true,
            "the trim given, the unit left out",
        ),
    ] {
        let external = controller == Controller::External;
        let mut flight = open(controller, external.then(|| trim.clone()), leave_out);
        let given = external.then_some(&trim[..]);
        // a third of a second, within the time the trim alone keeps the body off the floor
        let wingbeats = 50;
        let seconds = best(3, || {
            flight.reset(None, &[]).unwrap();
            for _ in 0..wingbeats {
                flight.step(given, n).unwrap();
            }
        });
        println!(
            "stepped with {name}: {:.0} wingbeats/s ({n} steps of {} s a wingbeat)",
            wingbeats as f64 / seconds,
            flight.step_size()
        );
    }
}
