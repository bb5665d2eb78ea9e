//! The FMI 2.0 co-simulation state machine (FMI 2.0.4, section 4.2.4), as in the Reference FMUs:
//! each function is allowed in a set of states, given as a bit mask.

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
    Error = 1 << 8,
    Fatal = 1 << 9,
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
            Error,
            Fatal,
        ]
        .into_iter()
        .find(|s| *s as u32 == bits)
    }
}

const INSTANTIATED: u32 = State::Instantiated as u32;
const INIT: u32 = State::InitializationMode as u32;
const COMPLETE: u32 = State::StepComplete as u32;
const IN_PROGRESS: u32 = State::StepInProgress as u32;
const FAILED: u32 = State::StepFailed as u32;
const CANCELED: u32 = State::StepCanceled as u32;
const TERMINATED: u32 = State::Terminated as u32;
const ERROR: u32 = State::Error as u32;

/// States in which each function may be called.
pub mod mask {
    use super::*;
    pub const SET_DEBUG_LOGGING: u32 =
        INSTANTIATED | INIT | COMPLETE | IN_PROGRESS | FAILED | CANCELED | TERMINATED | ERROR;
    pub const SETUP_EXPERIMENT: u32 = INSTANTIATED;
    pub const ENTER_INITIALIZATION_MODE: u32 = INSTANTIATED;
    pub const EXIT_INITIALIZATION_MODE: u32 = INIT;
    pub const TERMINATE: u32 = COMPLETE | FAILED;
    pub const RESET: u32 = INSTANTIATED | INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR;
    pub const GET: u32 = INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR;
    pub const SET: u32 = INSTANTIATED | INIT | COMPLETE;
    pub const FMU_STATE: u32 =
        INSTANTIATED | INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR;
    pub const DIRECTIONAL_DERIVATIVE: u32 =
        INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR;
    pub const SET_INPUT_DERIVATIVES: u32 = INSTANTIATED | INIT | COMPLETE;
    pub const GET_OUTPUT_DERIVATIVES: u32 = COMPLETE | FAILED | CANCELED | TERMINATED | ERROR;
    pub const DO_STEP: u32 = COMPLETE;
    pub const CANCEL_STEP: u32 = IN_PROGRESS;
    pub const GET_STATUS: u32 = COMPLETE | IN_PROGRESS | FAILED | TERMINATED;
}
