//! Kinematic wingbeat generator with per-wingbeat rescheduling (Deng, Schenato & Sastry 2006,
//! Part II; Schenato, Deng & Sastry, IFAC 2002): the wings follow the commanded wingbeat
//! parameters, which are taken up only at wingbeat boundaries (the start of the forward stroke),
//! and every change is blended so angles, rates and accelerations never jump.
//!
//! Within a wingbeat of period T the stroke runs from where it is to `offset + amplitude/2` in the
//! forward-stroke fraction `(1 - split_cycle)/2` of the cycle and back to `offset - amplitude/2`
//! (Doman et al. 2010's split-cycle), each half a half-cosine `from + span (1 - cos pi x)/2`,
//! `x = (t - start)/length`, plus a quintic correction that sets the accelerations at its two
//! reversals (see [`half_stroke`]). A half-cosine alone ends at rest with acceleration
//! `-/+ 1/2 span (pi/length)^2`, which differs from its neighbour's whenever the two halves differ
//! in span or length (a split cycle, a new amplitude). Each reversal is therefore given one
//! acceleration, and both halves meet it: at the front reversal the mean of what the forward and
//! backward half-cosines would have there; at the back reversal (the wingbeat boundary, where the
//! next command is not yet known) the mean of what this command's backward half and a repeat of
//! its forward half would have. The correction is zero where a half-cosine already meets its
//! reversals, so a steady symmetric wingbeat is the seed's cosine, and the reversals stay at the
//! split-cycle times. The rotation holds the angle of attack
//! (psi = alpha forward, pi - alpha backward) and flips at each stroke reversal in a fraction
//! `rotation_duration` of the cycle, centred `rotation_timing` cycles before the reversal, along a
//! quintic smooth step (continuous angle, rate and acceleration). The forward stroke keeps the
//! angle of attack set by the pronation that straddles the wingbeat boundary, so a new angle of
//! attack shows from the backward stroke of the wingbeat that takes it up.

use std::f64::consts::PI;

use crate::angles::sin_cos;
use crate::state::StateVisitor;
use crate::wing::WingKinematics;

/// The commanded wingbeat of one wing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WingCommand {
    /// Peak-to-peak stroke [rad].
    pub stroke_amplitude: f64,
    /// Mean stroke angle [rad].
    pub stroke_offset: f64,
    /// 0 symmetric; positive makes the forward stroke faster (shorter) [1].
    pub split_cycle: f64,
    /// At mid-stroke [rad].
    pub angle_of_attack: f64,
    /// Fraction of a cycle the rotation leads (+) or lags (-) stroke reversal [1].
    pub rotation_timing: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WingbeatCommand {
    pub frequency: f64,
    pub wings: [WingCommand; 2],
}

/// Stroke of the present cycle: `from` -> `peak` (forward) -> `back`, with the stroke
/// accelerations at the three reversals [rad/s^2].
#[derive(Clone, Copy, Debug, PartialEq)]
struct StrokeCycle {
    from: f64,
    peak: f64,
    back: f64,
    forward_fraction: f64,
    from_acceleration: f64,
    peak_acceleration: f64,
    back_acceleration: f64,
}

impl StrokeCycle {
    /// The cycle of a steady wingbeat of `command` (one that follows a wingbeat of the same
    /// command), `period` long.
    fn steady(command: &WingCommand, period: f64) -> StrokeCycle {
        let rest = back_reversal_acceleration(command, period);
        let back = command.stroke_offset - 0.5 * command.stroke_amplitude;
        StrokeCycle {
            from: back,
            peak: command.stroke_offset + 0.5 * command.stroke_amplitude,
            back,
            forward_fraction: forward_fraction(command.split_cycle),
            from_acceleration: rest,
            peak_acceleration: -rest,
            back_acceleration: rest,
        }
    }

    /// Stroke angle, rate and acceleration `t` into the cycle.
    fn at(&self, t: f64, period: f64) -> [f64; 3] {
        let turn = self.forward_fraction * period;
        if t < turn {
            half_stroke(
                self.from,
                self.peak - self.from,
                turn,
                t,
                self.from_acceleration,
                self.peak_acceleration,
            )
        } else {
            half_stroke(
                self.peak,
                self.back - self.peak,
                period - turn,
                t - turn,
                self.peak_acceleration,
                self.back_acceleration,
            )
        }
    }
}

/// Stroke angle, rate and acceleration of a steady wingbeat of `command` at `frequency` (one that
/// follows a wingbeat of the same command), a fraction `phase` in [0, 1) of the cycle after the
/// start of its forward stroke: what the generator gives from the second wingbeat of a held
/// command on.
pub fn steady_stroke(command: &WingCommand, frequency: f64, phase: f64) -> [f64; 3] {
    let period = 1.0 / frequency;
    StrokeCycle::steady(command, period).at(phase * period, period)
}

/// Acceleration at the start of a half-cosine of `span` over `length` (minus it at the end).
fn half_cosine_acceleration(span: f64, length: f64) -> f64 {
    0.5 * span * (PI / length).powi(2)
}

/// Angle, rate and acceleration of a half-stroke from rest at `from` to rest at `from + span`
/// over `length` [s], `t` after its start, with accelerations `start_acceleration` and
/// `end_acceleration` at its ends: `phi = from + span s_c(x) + e0 q(x) + e1 q(1 - x)` with the
/// half-cosine `s_c = (1 - cos pi x)/2` and the quintic `q = x^2 (1 - x)^3 / 2`, which with its
/// first derivative vanishes at both ends and has `q''(0) = 1`, `q''(1) = 0`;
/// `e0 = a0 L^2 - span pi^2/2` and `e1 = a1 L^2 + span pi^2/2` make up the difference between the
/// half-cosine's end accelerations and the wanted ones.
fn half_stroke(
    from: f64,
    span: f64,
    length: f64,
    t: f64,
    start_acceleration: f64,
    end_acceleration: f64,
) -> [f64; 3] {
    let x = (t / length).clamp(0.0, 1.0);
    let natural = half_cosine_acceleration(span, length);
    let (e0, e1) = (
        (start_acceleration - natural) * length * length,
        (end_acceleration + natural) * length * length,
    );
    // q and its first two derivatives with respect to x
    let q = |x: f64| {
        let y = 1.0 - x;
        [
            0.5 * x * x * y * y * y,
            0.5 * x * y * y * (2.0 - 5.0 * x),
            y * (1.0 - 8.0 * x + 10.0 * x * x),
        ]
    };
    let (a, b) = (q(x), q(1.0 - x));
    let (sin, cos) = sin_cos(PI * x);
    let shape = [
        0.5 * span * (1.0 - cos) + e0 * a[0] + e1 * b[0],
        0.5 * span * PI * sin + e0 * a[1] - e1 * b[1],
        0.5 * span * PI * PI * cos + e0 * a[2] + e1 * b[2],
    ];
    [
        from + shape[0],
        shape[1] / length,
        shape[2] / (length * length),
    ]
}

/// The acceleration a wingbeat of `command` ends with at its back reversal: the mean of its
/// backward half-cosine's and its forward half-cosine's there (as if it were repeated).
fn back_reversal_acceleration(c: &WingCommand, period: f64) -> f64 {
    let d = forward_fraction(c.split_cycle);
    0.5 * (half_cosine_acceleration(c.stroke_amplitude, d * period)
        + half_cosine_acceleration(c.stroke_amplitude, (1.0 - d) * period))
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Flip {
    start: f64,
    duration: f64,
    from: f64,
    to: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Toward {
    /// psi = pi - alpha: the backward stroke (supination at the end of the forward stroke).
    Backward,
    /// psi = alpha: the forward stroke (pronation).
    Forward,
}

/// Times of flips (`Flip::start`, pending starts) count from the start of the present cycle.
#[derive(Clone, Debug, PartialEq)]
struct WingState {
    stroke: StrokeCycle,
    rotation: f64,
    flip: Option<Flip>,
    /// Scheduled flips: start time, duration, direction.
    pending: Vec<(f64, f64, Toward)>,
}

/// Most wingbeats one [`WingbeatGenerator::advance`] crosses: a longer span is refused with the
/// reason (the work is per wingbeat), so a step of any length returns in bounded time.
pub const MAX_WINGBEATS_PER_ADVANCE: f64 = 100_000.0;

#[derive(Clone, Debug, PartialEq)]
pub struct WingbeatGenerator {
    /// Fraction of a cycle a rotation takes.
    pub rotation_duration: f64,
    /// The time last advanced to [s].
    time: f64,
    /// Time since the present cycle began, in [0, period) [s]. Kept apart from the absolute
    /// time, which at 2^46 s no longer resolves a 5 ms period (docs/physics.md, Numerical notes).
    phase: f64,
    period: f64,
    command: WingbeatCommand,
    wings: [WingState; 2],
}

fn forward_fraction(split_cycle: f64) -> f64 {
    (1.0 - split_cycle) / 2.0
}

impl WingbeatGenerator {
    /// Starts at `time` at the beginning of a forward stroke, wings at the back of their stroke
    /// and rotated for the forward stroke.
    pub fn new(
        time: f64,
        command: WingbeatCommand,
        rotation_duration: f64,
    ) -> Result<WingbeatGenerator, String> {
        Self::check(&command)?;
        let period = 1.0 / command.frequency;
        let wings = command.wings.map(|w| {
            let back = w.stroke_offset - 0.5 * w.stroke_amplitude;
            let rest = back_reversal_acceleration(&w, period);
            WingState {
                stroke: StrokeCycle {
                    from: back,
                    peak: back,
                    back,
                    forward_fraction: 0.5,
                    from_acceleration: rest,
                    peak_acceleration: rest,
                    back_acceleration: rest,
                },
                rotation: w.angle_of_attack,
                flip: None,
                pending: Vec::new(),
            }
        });
        let mut g = WingbeatGenerator {
            rotation_duration,
            time,
            phase: 0.0,
            period,
            command,
            wings,
        };
        g.begin_cycle(command);
        Ok(g)
    }

    /// Commands a controller may send: checked when they are taken up.
    pub fn check(command: &WingbeatCommand) -> Result<(), String> {
        if !(command.frequency > 0.0 && command.frequency.is_finite()) {
            return Err(format!(
                "wingbeat frequency {} must be positive",
                command.frequency
            ));
        }
        for w in &command.wings {
            if w.split_cycle.abs() > 0.5 {
                return Err(format!("split cycle {} outside [-0.5, 0.5]", w.split_cycle));
            }
        }
        Ok(())
    }

    /// Takes up `command` at the start of a cycle; times of flips still to come are counted
    /// from the new start.
    fn begin_cycle(&mut self, command: WingbeatCommand) {
        for wing in &mut self.wings {
            wing.flip.iter_mut().for_each(|f| f.start -= self.period);
            wing.pending.iter_mut().for_each(|p| p.0 -= self.period);
        }
        self.command = command;
        self.period = 1.0 / command.frequency;
        let period = self.period;
        for (wing, c) in self.wings.iter_mut().zip(command.wings) {
            let d = forward_fraction(c.split_cycle);
            let (from, peak) = (wing.stroke.back, c.stroke_offset + 0.5 * c.stroke_amplitude);
            let back = c.stroke_offset - 0.5 * c.stroke_amplitude;
            wing.stroke = StrokeCycle {
                from,
                peak,
                back,
                forward_fraction: d,
                from_acceleration: wing.stroke.back_acceleration,
                peak_acceleration: -0.5
                    * (half_cosine_acceleration(peak - from, d * period)
                        + half_cosine_acceleration(peak - back, (1.0 - d) * period)),
                back_acceleration: back_reversal_acceleration(&c, period),
            };
            // rotations fit between the reversals; the timing is bounded so neither crosses one
            let duration = self.rotation_duration.min(d).min(1.0 - d);
            let bound = 0.5 * (d.min(1.0 - d) - duration);
            let timing = c.rotation_timing.clamp(-bound, bound);
            for (centre, toward) in [
                (d - timing, Toward::Backward),
                (1.0 - timing, Toward::Forward),
            ] {
                wing.pending.push((
                    (centre - 0.5 * duration) * period,
                    duration * period,
                    toward,
                ));
            }
        }
    }

    /// The time last advanced to [s].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Advances to `time`, taking up `command` if a wingbeat begins on the way. A span of more
    /// than [`MAX_WINGBEATS_PER_ADVANCE`] wingbeats is refused before anything changes.
    pub fn advance(&mut self, time: f64, command: &WingbeatCommand) -> Result<(), String> {
        self.advance_by(time - self.time, command)?;
        self.time = self.time.max(time);
        Ok(())
    }

    /// Advances by `span` [s], as [`advance`](Self::advance). Spans keep their resolution at any
    /// time, where `time + span` may round to `time`.
    pub fn advance_by(&mut self, span: f64, command: &WingbeatCommand) -> Result<(), String> {
        let span = span.max(0.0);
        let wingbeats = span * command.frequency.max(1.0 / self.period);
        if wingbeats.is_nan() || wingbeats > MAX_WINGBEATS_PER_ADVANCE {
            return Err(format!(
                "a span of {span:.3e} s is {wingbeats:.3e} wingbeats, more than the \
                 {MAX_WINGBEATS_PER_ADVANCE:.0e} one step may take"
            ));
        }
        // where the present cycle's clock will stand at `time`
        let mut until = self.phase + span;
        loop {
            let cycle_end = self.period;
            let next_flip = self
                .wings
                .iter()
                .enumerate()
                .flat_map(|(i, w)| w.pending.iter().enumerate().map(move |(j, p)| (p.0, i, j)))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            match next_flip {
                Some((start, i, j)) if start <= cycle_end && start <= until => {
                    let (start, duration, toward) = self.wings[i].pending.remove(j);
                    let alpha = self.command.wings[i].angle_of_attack;
                    let wing = &mut self.wings[i];
                    // a flip waits for the one before it: never a jump
                    let start = match wing.flip {
                        Some(f) => {
                            wing.rotation = f.to;
                            start.max(f.start + f.duration)
                        }
                        None => start,
                    };
                    let to = match toward {
                        Toward::Backward => PI - alpha,
                        Toward::Forward => alpha,
                    };
                    wing.flip = Some(Flip {
                        start,
                        duration,
                        from: wing.rotation,
                        to,
                    });
                }
                _ if cycle_end <= until => {
                    Self::check(command)?;
                    until -= cycle_end;
                    self.begin_cycle(*command);
                }
                _ => break,
            }
        }
        (self.time, self.phase) = (self.time + span, until);
        for wing in &mut self.wings {
            if let Some(f) = wing.flip
                && f.start + f.duration <= until
            {
                wing.rotation = f.to;
                wing.flip = None;
            }
        }
        Ok(())
    }

    /// The wingbeat being flown (the command taken up at the last boundary).
    pub fn command(&self) -> &WingbeatCommand {
        &self.command
    }

    /// Both wings' kinematics at `time` (after [`advance`](Self::advance) to it).
    pub fn kinematics(&self, time: f64) -> [WingKinematics; 2] {
        self.kinematics_ahead(time - self.time)
    }

    /// Both wings' kinematics `offset` [s] after the time last advanced to (0: at it).
    pub fn kinematics_ahead(&self, offset: f64) -> [WingKinematics; 2] {
        let t = self.phase + offset;
        let period = self.period;
        self.wings.each_ref().map(|w| {
            let [stroke, stroke_rate, stroke_acceleration] = w.stroke.at(t, period);
            let (mut rotation, mut rotation_rate, mut rotation_acceleration) =
                (w.rotation, 0.0, 0.0);
            if let Some(f) = w.flip
                && t > f.start
            {
                let x = ((t - f.start) / f.duration).min(1.0);
                let delta = f.to - f.from;
                rotation = f.from + delta * x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
                rotation_rate = delta * 30.0 * x * x * (1.0 - x) * (1.0 - x) / f.duration;
                rotation_acceleration =
                    delta * 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / (f.duration * f.duration);
            }
            WingKinematics {
                stroke,
                stroke_rate,
                stroke_acceleration,
                rotation,
                rotation_rate,
                rotation_acceleration,
            }
        })
    }
}

impl WingbeatGenerator {
    /// Everything that evolves (the rotation duration is a parameter), restored checked like
    /// input: a command [`check`](Self::check) accepts, forward fractions within (0, 1), no flip
    /// of negative duration, no more flips pending than a cycle schedules, the phase within the
    /// cycle.
    pub fn state(&mut self, v: &mut impl StateVisitor) -> Result<(), String> {
        v.field(&mut self.time)?;
        v.field(&mut self.phase)?;
        v.field(&mut self.command.frequency)?;
        for (w, c) in self.wings.iter_mut().zip(&mut self.command.wings) {
            c.state(v)?;
            w.state(v)?;
        }
        if v.restoring() {
            self.check_restored()?;
        }
        Ok(())
    }

    fn check_restored(&mut self) -> Result<(), String> {
        Self::check(&self.command)?;
        for w in &self.wings {
            let fraction = w.stroke.forward_fraction;
            if !(fraction > 0.0 && fraction < 1.0) {
                return Err(format!(
                    "wingbeat state has a forward fraction {fraction} outside (0, 1)"
                ));
            }
            if w.flip.is_some_and(|f| f.duration < 0.0) || w.pending.iter().any(|p| p.1 < 0.0) {
                return Err("wingbeat state has a flip of negative duration".into());
            }
        }
        self.period = 1.0 / self.command.frequency;
        if !(0.0..self.period).contains(&self.phase) {
            return Err(format!(
                "wingbeat state has a phase {} s outside its cycle of {} s",
                self.phase, self.period
            ));
        }
        Ok(())
    }
}

impl WingCommand {
    fn state(&mut self, v: &mut impl StateVisitor) -> Result<(), String> {
        [
            &mut self.stroke_amplitude,
            &mut self.stroke_offset,
            &mut self.split_cycle,
            &mut self.angle_of_attack,
            &mut self.rotation_timing,
        ]
        .into_iter()
        .try_for_each(|x| v.field(x))
    }
}

impl WingState {
    fn state(&mut self, v: &mut impl StateVisitor) -> Result<(), String> {
        let s = &mut self.stroke;
        [
            &mut s.from,
            &mut s.peak,
            &mut s.back,
            &mut s.forward_fraction,
            &mut s.from_acceleration,
            &mut s.peak_acceleration,
            &mut s.back_acceleration,
            &mut self.rotation,
        ]
        .into_iter()
        .try_for_each(|x| v.field(x))?;
        let mut flipping = self.flip.is_some();
        v.flag(&mut flipping)?;
        match (flipping, &mut self.flip) {
            (false, flip) => *flip = None,
            (true, flip) => {
                let f = flip.get_or_insert(Flip {
                    start: 0.0,
                    duration: 0.0,
                    from: 0.0,
                    to: 0.0,
                });
                [&mut f.start, &mut f.duration, &mut f.from, &mut f.to]
                    .into_iter()
                    .try_for_each(|x| v.field(x))?;
            }
        }
        // each cycle schedules two flips per wing; one may still wait from the cycle before
        let mut pending = self.pending.len();
        v.count(&mut pending, 4)?;
        self.pending.resize(pending, (0.0, 0.0, Toward::Forward));
        for (start, duration, toward) in &mut self.pending {
            v.field(start)?;
            v.field(duration)?;
            let mut forward = *toward == Toward::Forward;
            v.flag(&mut forward)?;
            *toward = if forward {
                Toward::Forward
            } else {
                Toward::Backward
            };
        }
        Ok(())
    }
}
