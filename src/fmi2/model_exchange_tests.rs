//! The Model Exchange half of the runtime with a model of its own, `x' = u - x` (one state, an
//! input), through the C entry points: the event-mode / continuous-time-mode machine, states
//! and derivatives, nominals, no event indicators, directional derivatives, and the checks.
// The tests call the C entry points as a host would, bad pointers included on purpose; each
// test says what it passes.
#![allow(clippy::undocumented_unsafe_blocks)]

use super::Forward;
use super::api;
use super::interface::*;
use super::model::Model;
use super::model_exchange as me;
use super::tests::{Log, last, logging_to};
use super::types::*;

const fn real(name: &'static str, vr: u32, causality: Causality, start: Start) -> Variable {
    Variable {
        name,
        value_reference: vr,
        ty: VarType::Real,
        slot: vr as usize,
        causality,
        variability: Variability::Continuous,
        has_start_initial: false,
        start,
        min: f64::NEG_INFINITY,
        max: f64::INFINITY,
        unit: "1",
        description: "a variable of the decay",
    }
}

static DECAY: Interface = Interface {
    model_identifier: "Decay",
    guid: "{decay}",
    variables: &[
        real("u", 0, Causality::Input, Start::Real(0.0)),
        real("x", 1, Causality::Output, Start::None),
        real("der(x)", 2, Causality::Local, Start::None),
    ],
    log_categories: &["logEvents", "logStatusError"],
    can_interpolate_inputs: false,
    model_exchange: true,
    provides_directional_derivative: true,
    continuous_states: &[ContinuousState {
        state: 1,
        derivative: 2,
        nominal: 0.5,
    }],
    counts: [3, 0, 0, 0],
};

#[derive(Clone)]
struct Decay {
    x: f64,
}

impl Model for Decay {
    const INTERFACE: &'static Interface = &DECAY;
    const STATE_LAYOUT: u32 = 1;
    fn new(_: &Values, _: f64) -> Result<Self, String> {
        Ok(Decay { x: 1.0 })
    }
    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        v.real[1] = self.x;
        v.real[2] = v.real[0] - self.x;
        Ok(())
    }
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        self.x = x[0];
        Ok(())
    }
    fn directional_derivative(&self, v: &Values, d: &mut Forward) -> Result<(), String> {
        let (u, x) = (
            d.known(RealSlot(0), v.real[0]),
            d.known(RealSlot(1), self.x),
        );
        d.unknown(RealSlot(1), x);
        d.unknown(RealSlot(2), u - x);
        Ok(())
    }
}

fn instantiate(log: &Log, fmu_type: fmi2Type) -> fmi2Component {
    unsafe {
        api::instantiate::<Decay>(
            c"decay".as_ptr(),
            fmu_type as i32,
            c"{decay}".as_ptr(),
            std::ptr::null(),
            &logging_to(log),
            0,
            0,
        )
    }
}

const OK: fmi2Status = fmi2Status::OK;
const ERROR: fmi2Status = fmi2Status::Error;

#[test]
fn the_host_integrates_the_states_through_the_model_exchange_machine() {
    let log = Log::default();
    let c = instantiate(&log, fmi2Type::ModelExchange);
    assert!(!c.is_null());
    let (mut x, mut dx, mut nominal) = ([0.0], [0.0], [0.0]);
    unsafe {
        assert_eq!(
            me::get_nominals_of_continuous_states::<Decay>(c, nominal.as_mut_ptr(), 1),
            OK
        );
        assert_eq!(nominal, [0.5]);
        assert_eq!(
            me::set_time::<Decay>(c, 0.0),
            ERROR,
            "not before initialization"
        );
        assert_eq!(api::enter_initialization_mode::<Decay>(c), OK);
        assert_eq!(me::get_continuous_states::<Decay>(c, x.as_mut_ptr(), 1), OK);
        assert_eq!(x, [1.0]);
        assert_eq!(api::exit_initialization_mode::<Decay>(c), OK);
        // event mode: no discrete states, no next event
        let mut info = fmi2EventInfo {
            new_discrete_states_needed: FMI2_TRUE,
            next_event_time_defined: FMI2_TRUE,
            ..Default::default()
        };
        assert_eq!(me::new_discrete_states::<Decay>(c, &mut info), OK);
        assert_eq!(
            (
                info.new_discrete_states_needed,
                info.next_event_time_defined
            ),
            (FMI2_FALSE, FMI2_FALSE)
        );
        assert_eq!(
            me::set_continuous_states::<Decay>(c, [2.0].as_ptr(), 1),
            ERROR,
            "only between events"
        );
        assert_eq!(
            api::do_step::<Decay>(c, 0.0, 0.1, 1),
            ERROR,
            "no fmi2DoStep in Model Exchange"
        );
        assert_eq!(me::enter_continuous_time_mode::<Decay>(c), OK);
        // explicit Euler by the host: x' = u - x with u = 3
        assert_eq!(
            api::set_real::<Decay>(c, [0].as_ptr(), 1, [3.0].as_ptr()),
            OK
        );
        let h = 1e-3;
        let mut state = 1.0;
        for k in 1..=1000 {
            assert_eq!(me::get_derivatives::<Decay>(c, dx.as_mut_ptr(), 1), OK);
            state += h * dx[0];
            assert_eq!(me::set_time::<Decay>(c, k as f64 * h), OK);
            assert_eq!(
                me::set_continuous_states::<Decay>(c, [state].as_ptr(), 1),
                OK
            );
            let (mut enter, mut terminate) = (FMI2_TRUE, FMI2_TRUE);
            assert_eq!(
                me::completed_integrator_step::<Decay>(c, &mut enter, &mut terminate),
                OK
            );
            assert_eq!((enter, terminate), (FMI2_FALSE, FMI2_FALSE));
        }
        // Euler's (1 - h)^n against the exact 3 - 2 e^-1, to the method's O(h)
        assert!(
            (state - (3.0 - 2.0 * (-1.0f64).exp())).abs() < 1e-3,
            "{state}"
        );
        let mut y = [0.0];
        assert_eq!(
            api::get_real::<Decay>(c, [1].as_ptr(), 1, y.as_mut_ptr()),
            OK
        );
        assert_eq!(y[0], state, "the state variable is the state the host set");
        // the Jacobian: d(der x)/du = 1, d(der x)/dx = -1, dx/dx = 1
        let mut d = [0.0; 2];
        assert_eq!(
            api::get_directional_derivative::<Decay>(
                c,
                [2, 1].as_ptr(),
                2,
                [0, 1].as_ptr(),
                2,
                [1.0, 0.5].as_ptr(),
                d.as_mut_ptr()
            ),
            OK
        );
        assert_eq!(d, [0.5, 0.5]);
        assert_eq!(
            api::get_directional_derivative::<Decay>(
                c,
                [0].as_ptr(),
                1,
                [1].as_ptr(),
                1,
                [1.0].as_ptr(),
                d.as_mut_ptr()
            ),
            ERROR
        );
        assert!(last(&log).contains("u is not an unknown"), "{}", last(&log));
        assert_eq!(me::enter_event_mode::<Decay>(c), OK);
        assert_eq!(api::terminate::<Decay>(c), OK);
        assert_eq!(
            me::get_derivatives::<Decay>(c, dx.as_mut_ptr(), 1),
            OK,
            "readable after the end"
        );
        api::free_instance::<Decay>(c);
    }
}

#[test]
fn bad_model_exchange_calls_are_refused_with_the_reason() {
    let log = Log::default();
    let c = instantiate(&log, fmi2Type::ModelExchange);
    let mut x = [0.0; 2];
    unsafe {
        assert_eq!(api::enter_initialization_mode::<Decay>(c), OK);
        assert_eq!(api::exit_initialization_mode::<Decay>(c), OK);
        assert_eq!(me::enter_continuous_time_mode::<Decay>(c), OK);
        assert_eq!(
            me::get_continuous_states::<Decay>(c, x.as_mut_ptr(), 2),
            ERROR
        );
        assert!(
            last(&log).contains("nx is 2, this unit has 1"),
            "{}",
            last(&log)
        );
        assert_eq!(
            me::set_continuous_states::<Decay>(c, [f64::NAN].as_ptr(), 1),
            ERROR
        );
        assert!(last(&log).contains("state 0 is NaN"), "{}", last(&log));
        assert_eq!(
            me::set_continuous_states::<Decay>(c, std::ptr::null(), 1),
            ERROR
        );
        assert_eq!(
            me::get_event_indicators::<Decay>(c, x.as_mut_ptr(), 1),
            ERROR
        );
        assert_eq!(
            me::get_event_indicators::<Decay>(c, std::ptr::null_mut(), 0),
            OK
        );
        assert_eq!(me::set_time::<Decay>(c, f64::INFINITY), ERROR);
        assert_eq!(
            me::new_discrete_states::<Decay>(c, &mut fmi2EventInfo::default()),
            ERROR,
            "not in continuous-time mode"
        );
        // an FMU state of Model Exchange goes back into Model Exchange only
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(api::get_fmu_state::<Decay>(c, &mut state), OK);
        let cs = instantiate(&log, fmi2Type::CoSimulation);
        assert_eq!(api::set_fmu_state::<Decay>(cs, state), ERROR);
        assert!(
            last(&log).contains("a co-simulation instance cannot be in"),
            "{}",
            last(&log)
        );
        // a co-simulation instance takes no Model Exchange call
        assert_eq!(api::enter_initialization_mode::<Decay>(cs), OK);
        assert_eq!(api::exit_initialization_mode::<Decay>(cs), OK);
        assert_eq!(me::enter_continuous_time_mode::<Decay>(cs), ERROR);
        assert_eq!(me::set_time::<Decay>(cs, 0.0), ERROR);
        assert_eq!(api::free_fmu_state::<Decay>(c, &mut state), OK);
        api::free_instance::<Decay>(c);
        api::free_instance::<Decay>(cs);
    }
}

#[test]
fn a_co_simulation_unit_refuses_model_exchange() {
    // the co-simulation toy of the other test set declares no <ModelExchange>
    let log = Log::default();
    let c = unsafe {
        api::instantiate::<super::tests::Toy>(
            c"toy".as_ptr(),
            fmi2Type::ModelExchange as i32,
            c"{toy}".as_ptr(),
            std::ptr::null(),
            &logging_to(&log),
            0,
            0,
        )
    };
    assert!(c.is_null());
    assert!(
        last(&log).contains("co-simulation FMU only"),
        "{}",
        last(&log)
    );
}
