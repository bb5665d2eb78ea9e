//! The MFI on its own power (solar_hover.ssp): the solar sheet at the base of its body charges a
//! capacitor that feeds the electromechanical drive's bus. At full light the body's underside
//! (10 mm x 4 mm) gives 8 mW against the drive's 11 mW in closed-loop hover, so the store drains;
//! when its bus falls below what the wingbeat needs the stroke falls short and the hover ends on
//! the ground. A sheet large enough for the demand hovers on.

mod common;

use common::*;

/// The rows of solar_hover under the MFI set with `assignments`, to `seconds`, and why the run
/// ended before, if it did (a contact).
fn solar_hover(
    name: &str,
    assignments: &[&str],
    seconds: f64,
) -> (Vec<String>, Vec<Vec<f64>>, Option<String>) {
    let csv = root().join(format!("target/test-output/solar-hover-{name}.csv"));
    std::fs::create_dir_all(csv.parent().unwrap()).unwrap();
    let options = vifs_master::run::Options {
        parameter_set: Some("MFI".into()),
        assignments: assignments.iter().map(|a| a.to_string()).collect(),
        stop_time: Some(seconds),
        variables: vec!["power.*".into(), "body.position.z".into()],
        output: Some(csv.clone()),
        ..Default::default()
    };
    let ended = vifs_master::run::simulate(&root().join("target/ssp/solar_hover.ssp"), &options)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .ended
        .map(|e| e.to_string());
    let (header, rows) = read_csv(&csv);
    (header, rows, ended)
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

/// [Ω] The store's leakage resistance (PowerSupply.xml's default).
const LEAKAGE: f64 = 1e6;

#[test]
fn at_full_light_the_store_drains_and_the_hover_ends_on_the_ground_when_the_bus_sags() {
    let (header, rows, ended) = solar_hover("body-sheet", &[], 10.0);
    let ended = ended.expect("the store runs down within 10 s");
    assert!(ended.contains("touched the floor"), "{ended}");
    let [t, bus, v, energy, soc, charging, z] = [
        "time",
        "power.bus.voltage",
        "power.store.voltage",
        "power.store.energy",
        "power.store.state_of_charge",
        "power.store.charging_power",
        "body.position.z",
    ]
    .map(|n| column(&header, n));
    let last = rows.last().unwrap();
    // energy accounting: every step's mean charging power, less the leakage, is the change of
    // the store's energy (0.01% for the rounding of a step's held voltage in the leakage)
    let mut spent = 0.0;
    for pair in rows.windows(2) {
        let leak = pair[0][v] * pair[0][v] / LEAKAGE;
        spent += (pair[1][charging] - leak) * (pair[1][t] - pair[0][t]);
    }
    let change = last[energy] - rows[0][energy];
    assert!(
        (spent / change - 1.0).abs() < 1e-4,
        "{spent} J against {change} J"
    );
    // the hover holds while the bus gives far more than the wingbeat needs (about 44 V at the
    // MFI's trim), and ends only once it has sagged to about that
    let held = rows.iter().filter(|r| r[soc] > 0.2);
    let worst = held.map(|r| r[z].abs()).fold(0.0, f64::max);
    assert!(worst < 0.01, "{worst} m off while the store held charge");
    let fell = rows.iter().find(|r| r[z] < -0.02).unwrap();
    assert!(
        fell[bus] < 50.0 && fell[bus] > 20.0,
        "the fall began at a bus of {} V",
        fell[bus]
    );
    let duration = last[t];
    assert!((4.0..8.0).contains(&duration), "hovered {duration} s");
}

#[test]
fn a_sheet_sized_for_the_demand_hovers_on_with_the_store_kept_full() {
    // the demand measured at full light: the drive's mean draw over the first 4 s is
    // eta (eta P_sheet - charging); the sheet that covers it with 25% to spare
    let (header, rows, _) = solar_hover("measure", &[], 4.0);
    let [sheet, charging] =
        ["power.sheet.power", "power.store.charging_power"].map(|n| column(&header, n));
    let n = rows.len() as f64 - 1.0;
    let mean = |k: usize| rows[1..].iter().map(|r| r[k]).sum::<f64>() / n;
    let eta = 0.8;
    let demand = eta * (eta * mean(sheet) - mean(charging));
    assert!(
        (0.009..0.013).contains(&demand),
        "the drive draws {demand} W in hover (the trim's 9.9 mW and the control's share)"
    );
    let sustaining = demand / (eta * eta * 0.020 * 1e4);
    let area = format!("power.sheet.area={}", 1.25 * sustaining);
    let (header, rows, ended) = solar_hover("sustained", &[&area], 10.0);
    assert!(ended.is_none(), "{ended:?}");
    let [t, soc, z] =
        ["time", "power.store.state_of_charge", "body.position.z"].map(|n| column(&header, n));
    let last = rows.last().unwrap();
    assert!((last[t] - 10.0).abs() < 1e-9);
    assert!(last[soc] > 0.95, "the store at {} of full", last[soc]);
    // aloft all along, within the closed loop's own slow drift of altitude over 10 s (which is
    // the controller's, not the supply's: the store never ran low)
    let worst = rows.iter().map(|r| r[z].abs()).fold(0.0, f64::max);
    assert!(worst < 0.03, "{worst} m off");
}
