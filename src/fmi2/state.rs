//! The FMI 2.0 state machine (FMI 2.0.4, sections 3.2.3 and 4.2.4), as in the Reference FMUs:
//! each function is allowed in a set of states, given as a bit mask, and one [`Function`] names
//! both, as the Reference FMUs' `BEGIN_FUNCTION(F)` does, so the name in a message and the mask
//! checked cannot disagree. Co-simulation and Model Exchange share one machine: an instance of
//! one interface type never enters the other's states (StepComplete... for co-simulation,
//! EventMode and ContinuousTimeMode for Model Exchange), so one mask per function serves both.
//!
//! FMI 2.0 lets an FMU that returned fmi2Error go into an Error state, from which only reset or
//! free lead on. These units never need it: every fmi2Error is a refusal found before anything
//! changes (a call out of order, an unknown reference, a value out of range, a model that
//! cannot be built), so the instance stays in its state and usable, and the master may correct
//! the call and go on (fmpy, libcosim and OMSimulator stop on an error anyway). Only a panic
//! caught at the C boundary leaves the instance Fatal.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum State {
    StartAndEnd = 1 << 0,
    Instantiated = 1 << 1,
    InitializationMode = 1 << 2,
    StepComplete = 1 << 3,
    StepInProgress = 1 << 4,
    StepFailed = 1 << 5,
    StepCanceled = 1 << 6,
    Terminated = 1 << 7,
    Fatal = 1 << 8,
    EventMode = 1 << 9,
    ContinuousTimeMode = 1 << 10,
}

impl State {
    pub fn from_bits(bits: u32) -> Option<State> {
        use State::*;
        [
            StartAndEnd,
            Instantiated,
            InitializationMode,
            StepComplete,
            StepInProgress,
            StepFailed,
            StepCanceled,
            Terminated,
            Fatal,
            EventMode,
            ContinuousTimeMode,
        ]
        .into_iter()
        .find(|s| *s as u32 == bits)
    }

    /// Whether an instance of interface type `model_exchange` (else co-simulation) can be in
    /// this state: a state of the other type's half of the machine is not.
    pub fn belongs_to(self, model_exchange: bool) -> bool {
        use State::*;
        match self {
            StepComplete | StepInProgress | StepFailed | StepCanceled => !model_exchange,
            EventMode | ContinuousTimeMode => model_exchange,
            _ => true,
        }
    }
}

const INSTANTIATED: u32 = State::Instantiated as u32;
const INIT: u32 = State::InitializationMode as u32;
const COMPLETE: u32 = State::StepComplete as u32;
const IN_PROGRESS: u32 = State::StepInProgress as u32;
const FAILED: u32 = State::StepFailed as u32;
const CANCELED: u32 = State::StepCanceled as u32;
const TERMINATED: u32 = State::Terminated as u32;
const EVENT: u32 = State::EventMode as u32;
const CONTINUOUS: u32 = State::ContinuousTimeMode as u32;

/// Every FMI 2.0 function the machine guards: its C name and the states it may be called in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Function {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    // Model Exchange (FMI 2.0.4, section 3.2.3)
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetEventIndicators,
    GetContinuousStates,
    GetDerivatives,
    GetNominalsOfContinuousStates,
}

impl std::fmt::Display for Function {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Function {
    /// The C name, `fmi2` and the variant's name.
    pub fn name(self) -> &'static str {
        use Function::*;
        match self {
            SetDebugLogging => "fmi2SetDebugLogging",
            SetupExperiment => "fmi2SetupExperiment",
            EnterInitializationMode => "fmi2EnterInitializationMode",
            ExitInitializationMode => "fmi2ExitInitializationMode",
            Terminate => "fmi2Terminate",
            Reset => "fmi2Reset",
            GetReal => "fmi2GetReal",
            GetInteger => "fmi2GetInteger",
            GetBoolean => "fmi2GetBoolean",
            GetString => "fmi2GetString",
            SetReal => "fmi2SetReal",
            SetInteger => "fmi2SetInteger",
            SetBoolean => "fmi2SetBoolean",
            SetString => "fmi2SetString",
            GetFMUstate => "fmi2GetFMUstate",
            SetFMUstate => "fmi2SetFMUstate",
            FreeFMUstate => "fmi2FreeFMUstate",
            SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            SerializeFMUstate => "fmi2SerializeFMUstate",
            DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            DoStep => "fmi2DoStep",
            CancelStep => "fmi2CancelStep",
            GetStatus => "fmi2GetStatus",
            GetRealStatus => "fmi2GetRealStatus",
            GetIntegerStatus => "fmi2GetIntegerStatus",
            GetBooleanStatus => "fmi2GetBooleanStatus",
            GetStringStatus => "fmi2GetStringStatus",
            EnterEventMode => "fmi2EnterEventMode",
            NewDiscreteStates => "fmi2NewDiscreteStates",
            EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            SetTime => "fmi2SetTime",
            SetContinuousStates => "fmi2SetContinuousStates",
            GetEventIndicators => "fmi2GetEventIndicators",
            GetContinuousStates => "fmi2GetContinuousStates",
            GetDerivatives => "fmi2GetDerivatives",
            GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
        }
    }

    /// The states it may be called in, as a mask of [`State`] bits.
    pub fn allowed(self) -> u32 {
        use Function::*;
        let reset = INSTANTIATED | INIT | COMPLETE | FAILED | CANCELED | TERMINATED | EVENT;
        let reset = reset | CONTINUOUS;
        let get = INIT | COMPLETE | FAILED | CANCELED | TERMINATED | EVENT | CONTINUOUS;
        let status = COMPLETE | IN_PROGRESS | FAILED | TERMINATED;
        match self {
            SetDebugLogging => reset | IN_PROGRESS,
            SetupExperiment | EnterInitializationMode => INSTANTIATED,
            ExitInitializationMode => INIT,
            Terminate => COMPLETE | FAILED | EVENT | CONTINUOUS,
            // FMU states as in the Reference FMUs: wherever a reset is
            Reset
            | GetFMUstate
            | SetFMUstate
            | FreeFMUstate
            | SerializedFMUstateSize
            | SerializeFMUstate
            | DeSerializeFMUstate => reset,
            GetReal | GetInteger | GetBoolean | GetString | GetDirectionalDerivative => get,
            SetReal => INSTANTIATED | INIT | COMPLETE | EVENT | CONTINUOUS,
            // discrete variables may not change in continuous-time mode
            SetInteger | SetBoolean | SetString => INSTANTIATED | INIT | COMPLETE | EVENT,
            SetRealInputDerivatives => INSTANTIATED | INIT | COMPLETE,
            GetRealOutputDerivatives => COMPLETE | FAILED | CANCELED | TERMINATED,
            DoStep => COMPLETE,
            CancelStep => IN_PROGRESS,
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                status
            }
            EnterEventMode | SetTime => EVENT | CONTINUOUS,
            NewDiscreteStates | EnterContinuousTimeMode => EVENT,
            CompletedIntegratorStep | SetContinuousStates => CONTINUOUS,
            GetEventIndicators | GetContinuousStates => INIT | EVENT | CONTINUOUS | TERMINATED,
            GetDerivatives => EVENT | CONTINUOUS | TERMINATED,
            GetNominalsOfContinuousStates => INSTANTIATED | EVENT | CONTINUOUS | TERMINATED,
        }
    }
}
