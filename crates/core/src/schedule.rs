//! Camera frames on a stepped clock (the twin's physics, the reduced model): frame k is taken at the
//! step nearest `origin + k·period`, counted in whole steps from the origin. A time rounded to a step
//! and carried from frame to frame drifts off the run loop's ticks (a 30 Hz frame is 1,666.67 steps
//! of 20 µs) until a frame due at a tick is taken a step after it and read one tick, 33 ms, late.

/// The frame grid of a simulated clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameSchedule {
    origin_s: f64,
    step_s: f64,
    period_s: f64,
    /// The next frame to take.
    next: u64,
}

impl FrameSchedule {
    /// Frames every `period_s` of a clock that advances in steps of `step_s`, the first at
    /// `origin_s` (a step of that clock).
    pub fn new(origin_s: f64, step_s: f64, period_s: f64) -> Self {
        assert!(step_s > 0.0 && period_s > 0.0, "positive step and period");
        Self {
            origin_s,
            step_s,
            period_s,
            next: 0,
        }
    }

    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// The step (from the origin) frame `k` is taken at.
    pub fn frame_step(&self, k: u64) -> i64 {
        (k as f64 * self.period_s / self.step_s).round() as i64
    }

    /// The step nearest `t_s`; a time within a millionth of a step of a frame's step is that step
    /// (ticks computed as `start + k·period` in floating point land on their frame, ties included).
    pub fn step_at(&self, t_s: f64) -> i64 {
        let x = (t_s - self.origin_s) / self.step_s;
        let k = ((t_s - self.origin_s) / self.period_s).round().max(0.0) as u64;
        let frame = self.frame_step(k);
        if (x - frame as f64).abs() < 1e-6 {
            frame
        } else {
            x.round() as i64
        }
    }

    /// The step the next frame is due at.
    pub fn next_frame_step(&self) -> i64 {
        self.frame_step(self.next)
    }

    /// Whether a frame is due at the clock's time `now_s` (its step has been reached).
    pub fn due(&self, now_s: f64) -> bool {
        self.step_at(now_s) >= self.next_frame_step()
    }

    /// Records a frame taken at `now_s`: the next is the first of the grid after it (frames a
    /// caller stepped past are skipped, never taken late in a burst).
    pub fn taken(&mut self, now_s: f64) {
        let now = self.step_at(now_s);
        while self.next_frame_step() <= now {
            self.next += 1;
        }
    }

    /// How many steps to take from `now_s` towards `t_s` before stopping: up to the next frame's
    /// step or `t_s`'s, whichever is first (0 when `t_s`'s step is reached).
    pub fn steps_towards(&self, now_s: f64, t_s: f64) -> usize {
        let now = self.step_at(now_s);
        let until = self.step_at(t_s).min(self.next_frame_step().max(now + 1));
        (until - now).max(0) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A loop that ticks every frame period, stepping the clock the way the rigs do, finds every
    /// frame taken at its own tick: none is left for the next one.
    #[test]
    fn every_frame_is_taken_at_its_tick_not_one_tick_later() {
        for (step_s, period_s) in [(20e-6, 1.0 / 30.0), (1e-3, 1.0 / 30.0), (2e-4, 0.1)] {
            let mut schedule = FrameSchedule::new(0.25, step_s, period_s);
            let mut steps = 0i64;
            let now = |steps: i64| 0.25 + steps as f64 * step_s;
            assert!(schedule.due(now(0)));
            schedule.taken(now(0));
            let mut tick = 0.25;
            for k in 1..400u64 {
                tick += period_s;
                loop {
                    let n = schedule.steps_towards(now(steps), tick);
                    if n == 0 {
                        break;
                    }
                    steps += n as i64;
                    if schedule.due(now(steps)) {
                        schedule.taken(now(steps));
                    }
                }
                // the tick's frame was taken, within half a step of the tick
                assert_eq!(schedule.next, k + 1, "frame {k} at step {steps} ({step_s})");
                assert!((now(steps) - tick).abs() <= 0.5 * step_s + 1e-12);
            }
        }
    }

    #[test]
    fn frames_stepped_past_are_skipped() {
        let mut schedule = FrameSchedule::new(0.0, 0.01, 0.1);
        schedule.taken(0.0);
        assert!(!schedule.due(0.09));
        assert!(schedule.due(0.35));
        schedule.taken(0.35);
        assert_eq!(schedule.next_frame_step(), 40);
    }
}
