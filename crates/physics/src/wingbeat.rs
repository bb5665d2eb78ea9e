//! Kinematic wingbeat generator with per-wingbeat rescheduling (Deng, Schenato & Sastry 2006,
//! Part II; Schenato, Deng & Sastry, IFAC 2002): the wings follow the commanded wingbeat
//! parameters, which are taken up only at wingbeat boundaries (the start of the forward stroke),
//! and every change is blended so angles, rates and accelerations never jump.
//!
//! Within a wingbeat of period T the stroke runs from where it is to `offset + amplitude/2` in the
//! forward-stroke fraction `(1 - split_cycle)/2` of the cycle and back to `offset - amplitude/2`,
//! each half a half-cosine (Doman et al. 2010's split-cycle). The rotation holds the angle of attack
//! (psi = alpha forward, pi - alpha backward) and flips at each stroke reversal in a fraction
//! `rotation_duration` of the cycle, centred `rotation_timing` cycles before the reversal, along a
//! quintic smooth step (continuous angle, rate and acceleration). The forward stroke keeps the
//! angle of attack set by the pronation that straddles the wingbeat boundary, so a new angle of
//! attack shows from the backward stroke of the wingbeat that takes it up.

use std::f64::consts::PI;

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

/// Half-cosine stroke of the present cycle: `from` -> `peak` (forward) -> `back`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct StrokeCycle {
    from: f64,
    peak: f64,
    back: f64,
    forward_fraction: f64,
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

#[derive(Clone, Debug, PartialEq)]
struct WingState {
    stroke: StrokeCycle,
    rotation: f64,
    flip: Option<Flip>,
    /// Scheduled flips: start time, duration, direction.
    pending: Vec<(f64, f64, Toward)>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct WingbeatGenerator {
    /// Fraction of a cycle a rotation takes.
    pub rotation_duration: f64,
    cycle_start: f64,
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
        let wings = command.wings.map(|w| {
            let back = w.stroke_offset - 0.5 * w.stroke_amplitude;
            WingState {
                stroke: StrokeCycle {
                    from: back,
                    peak: back,
                    back,
                    forward_fraction: 0.5,
                },
                rotation: w.angle_of_attack,
                flip: None,
                pending: Vec::new(),
            }
        });
        let mut g = WingbeatGenerator {
            rotation_duration,
            cycle_start: time,
            period: 1.0 / command.frequency,
            command,
            wings,
        };
        g.begin_cycle(time, command);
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

    fn begin_cycle(&mut self, time: f64, command: WingbeatCommand) {
        self.command = command;
        self.cycle_start = time;
        self.period = 1.0 / command.frequency;
        let period = self.period;
        for (wing, c) in self.wings.iter_mut().zip(command.wings) {
            let d = forward_fraction(c.split_cycle);
            wing.stroke = StrokeCycle {
                from: wing.stroke.back,
                peak: c.stroke_offset + 0.5 * c.stroke_amplitude,
                back: c.stroke_offset - 0.5 * c.stroke_amplitude,
                forward_fraction: d,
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
                    time + (centre - 0.5 * duration) * period,
                    duration * period,
                    toward,
                ));
            }
        }
    }

    /// Advances to `time`, taking up `command` if a wingbeat begins on the way.
    pub fn advance(&mut self, time: f64, command: &WingbeatCommand) -> Result<(), String> {
        loop {
            let cycle_end = self.cycle_start + self.period;
            let next_flip = self
                .wings
                .iter()
                .enumerate()
                .flat_map(|(i, w)| w.pending.iter().enumerate().map(move |(j, p)| (p.0, i, j)))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            match next_flip {
                Some((start, i, j)) if start <= cycle_end && start <= time => {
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
                _ if cycle_end <= time => {
                    Self::check(command)?;
                    self.begin_cycle(cycle_end, *command);
                }
                _ => break,
            }
        }
        for wing in &mut self.wings {
            if let Some(f) = wing.flip
                && f.start + f.duration <= time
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
        let t = time - self.cycle_start;
        let period = self.period;
        self.wings.each_ref().map(|w| {
            let s = w.stroke;
            let (span, start, length, from) = if t < s.forward_fraction * period {
                (s.peak - s.from, 0.0, s.forward_fraction * period, s.from)
            } else {
                (
                    s.back - s.peak,
                    s.forward_fraction * period,
                    (1.0 - s.forward_fraction) * period,
                    s.peak,
                )
            };
            let x = PI * ((t - start) / length).clamp(0.0, 1.0);
            let k = PI / length;
            let (mut rotation, mut rotation_rate, mut rotation_acceleration) =
                (w.rotation, 0.0, 0.0);
            if let Some(f) = w.flip
                && time > f.start
            {
                let x = ((time - f.start) / f.duration).min(1.0);
                let delta = f.to - f.from;
                rotation = f.from + delta * x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
                rotation_rate = delta * 30.0 * x * x * (1.0 - x) * (1.0 - x) / f.duration;
                rotation_acceleration =
                    delta * 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / (f.duration * f.duration);
            }
            WingKinematics {
                stroke: from + 0.5 * span * (1.0 - x.cos()),
                stroke_rate: 0.5 * span * k * x.sin(),
                stroke_acceleration: 0.5 * span * k * k * x.cos(),
                rotation,
                rotation_rate,
                rotation_acceleration,
            }
        })
    }
}

impl WingbeatGenerator {
    /// Everything that evolves, as numbers (for FMU state serialisation).
    pub fn to_state(&self) -> Vec<f64> {
        let mut x = vec![self.cycle_start, self.period, self.command.frequency];
        for (w, c) in self.wings.iter().zip(&self.command.wings) {
            x.extend([
                c.stroke_amplitude,
                c.stroke_offset,
                c.split_cycle,
                c.angle_of_attack,
                c.rotation_timing,
            ]);
            x.extend([
                w.stroke.from,
                w.stroke.peak,
                w.stroke.back,
                w.stroke.forward_fraction,
                w.rotation,
            ]);
            match w.flip {
                Some(f) => x.extend([1.0, f.start, f.duration, f.from, f.to]),
                None => x.extend([0.0; 5]),
            }
            x.push(w.pending.len() as f64);
            for &(start, duration, toward) in &w.pending {
                x.extend([
                    start,
                    duration,
                    if toward == Toward::Forward { 1.0 } else { 0.0 },
                ]);
            }
        }
        x
    }

    /// The generator [`to_state`](Self::to_state) described.
    pub fn from_state(rotation_duration: f64, x: &[f64]) -> Result<WingbeatGenerator, String> {
        let mut it = x.iter().copied();
        let mut next = || {
            it.next()
                .ok_or_else(|| "wingbeat state is truncated".to_string())
        };
        let (cycle_start, period, frequency) = (next()?, next()?, next()?);
        let mut commands = Vec::new();
        let mut wings = Vec::new();
        for _ in 0..2 {
            commands.push(WingCommand {
                stroke_amplitude: next()?,
                stroke_offset: next()?,
                split_cycle: next()?,
                angle_of_attack: next()?,
                rotation_timing: next()?,
            });
            let stroke = StrokeCycle {
                from: next()?,
                peak: next()?,
                back: next()?,
                forward_fraction: next()?,
            };
            let rotation = next()?;
            let has_flip = next()? != 0.0;
            let flip = Flip {
                start: next()?,
                duration: next()?,
                from: next()?,
                to: next()?,
            };
            let pending = (0..next()? as usize)
                .map(|_| {
                    Ok((
                        next()?,
                        next()?,
                        if next()? == 1.0 {
                            Toward::Forward
                        } else {
                            Toward::Backward
                        },
                    ))
                })
                .collect::<Result<Vec<_>, String>>()?;
            wings.push(WingState {
                stroke,
                rotation,
                flip: has_flip.then_some(flip),
                pending,
            });
        }
        let [left, right]: [WingState; 2] = wings.try_into().expect("two wings");
        Ok(WingbeatGenerator {
            rotation_duration,
            cycle_start,
            period,
            command: WingbeatCommand {
                frequency,
                wings: [commands[0], commands[1]],
            },
            wings: [left, right],
        })
    }
}
