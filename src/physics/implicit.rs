//! The implicit integrator of a whole lumped-mass system: its settings, each
//! line's integrator state ([`ImplicitLine`], the step itself in
//! [`crate::physics::implicit_step`]), the Newton counters, and the accelerations' part of the
//! checkpoint and of the saved state. Units SI (accelerations [m/s2]).

use crate::io::config::ImplicitSettings;
use crate::physics::implicit_step::{GenAlpha, ImplicitLine, NewtonStats};
use crate::physics::line::{LumpedLine, StepHealth};
use crate::physics::vector::Vec3;

/// The implicit integrator of a whole system: its settings, each line's state and the
/// counters ([`crate::physics::lumped::LumpedMass`] holds one when the file asks for it).
#[derive(Clone, Debug)]
pub struct Implicit {
    /// The settings from the system file.
    pub settings: ImplicitSettings,
    /// The scheme's parameters.
    pub alpha: GenAlpha,
    /// Each line's integrator state, in configuration order.
    pub(crate) lines: Vec<ImplicitLine>,
    /// The counters since the model was built.
    pub stats: NewtonStats,
    /// The accelerations of every line at the start of the current advance (rollback).
    checkpoint: Vec<Vec3>,
}

impl Implicit {
    /// The integrator with these settings (line states set by [`Implicit::restart`]).
    pub fn new(settings: ImplicitSettings) -> Implicit {
        Implicit {
            settings,
            alpha: GenAlpha::new(settings.rho_inf),
            lines: Vec::new(),
            stats: NewtonStats::default(),
            checkpoint: Vec::new(),
        }
    }

    /// Start every line from its current state (`a = qdd = A(q, v)`).
    pub fn restart(&mut self, lines: &[LumpedLine]) {
        self.lines = lines.iter().map(ImplicitLine::new).collect();
    }

    /// Advance line `i` by `h` [s] ([`ImplicitLine::step`]).
    pub fn step_line(
        &mut self,
        i: usize,
        line: &mut LumpedLine,
        h: f64,
        fair: &dyn Fn(f64) -> (Vec3, Vec3),
    ) -> Result<StepHealth, String> {
        self.lines[i].step(line, &self.alpha, &self.settings, h, fair, &mut self.stats)
    }

    /// Remember every line's accelerations (the node states are the caller's) at the start
    /// of an advance, and drop the factors: they are not carried from one advance to the
    /// next, so that a restored state continues bit-identically (the state is `q, v, qdd, a`
    /// alone).
    pub(crate) fn save_checkpoint(&mut self) {
        self.checkpoint.clear();
        for l in &mut self.lines {
            l.invalidate();
            self.checkpoint.extend_from_slice(&l.acc);
            self.checkpoint.extend_from_slice(&l.pseudo);
        }
    }

    /// Put back what [`Implicit::save_checkpoint`] remembered; the factors are dropped.
    pub(crate) fn restore_checkpoint(&mut self) {
        let mut k = 0;
        for l in &mut self.lines {
            let m = l.acc.len();
            l.acc.copy_from_slice(&self.checkpoint[k..k + m]);
            l.pseudo.copy_from_slice(&self.checkpoint[k + m..k + 2 * m]);
            l.invalidate();
            k += 2 * m;
        }
    }

    /// The numbers of a saved state: per line the accelerations then the auxiliary ones
    /// (x, y, z of nodes 0..=N each).
    pub(crate) fn state(&self) -> impl Iterator<Item = f64> + '_ {
        self.lines
            .iter()
            .flat_map(|l| l.acc.iter().chain(&l.pseudo).flat_map(|v| [v.x, v.y, v.z]))
    }

    /// Set the accelerations from the numbers [`Implicit::state`] wrote (length checked
    /// by the caller); the factors are dropped.
    pub(crate) fn set_state(&mut self, s: &[f64]) {
        let mut k = 0;
        for l in &mut self.lines {
            for v in l.acc.iter_mut().chain(l.pseudo.iter_mut()) {
                *v = Vec3::new(s[k], s[k + 1], s[k + 2]);
                k += 3;
            }
            l.invalidate();
        }
    }
}
