//! Counted work: the budget that bounds a plan, and the clock of its progress reports.

use serde::Serialize;

/// Work units a plan may spend by default: about a second native on the reference machine (1.4 s
/// in wasm) — the paper tray, the tray, the telescope tray and the lidded tray plan within it;
/// FEFCO 0201 and 0427, or the lidded tray ranked by reach, need a larger `budget`.
pub const DEFAULT_BUDGET: u64 = 300_000_000;
/// Units between two progress calls (about a millisecond of work).
pub const TICK: u64 = 300_000;
/// What the reference machine spends per second, native (about 210 M/s in wasm under node).
pub const UNITS_PER_SECOND: u64 = 300_000_000;

/// Why metered work stopped before its end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Halt {
    /// The progress hook returned `false`.
    Cancelled,
    /// The budget is spent.
    OverBudget,
}

/// What a running search reports.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct Progress {
    /// States (folded sets, or tree nodes) expanded so far.
    pub states_done: u64,
    /// States known so far (expanded or waiting).
    pub states_total: u64,
    /// The most folded sets the running search can visit: 2^n for the counting search over n
    /// folded creases, the sum of the groups' 2^n when it counts independent groups (see
    /// [`crate::groups`]); 0 where there is no such bound (the tree search, the best-first
    /// search), whose share of the run is `work` of `budget`.
    pub states_bound: u64,
    /// Complete sequences found so far (memo: known once the search ends).
    pub sequences_found: u64,
    /// Work units spent so far (see `crate::work`).
    pub work: u64,
    /// The plan's budget of work units.
    pub budget: u64,
}

/// The hook a meter calls every [`TICK`] units: `false` cancels.
pub type Hook<'a> = Box<dyn FnMut(Progress) -> bool + 'a>;

/// Counts work units against a budget and calls a progress hook at a fixed rate of work.
pub struct Meter<'a> {
    used: u64,
    budget: u64,
    next_tick: u64,
    hook: Option<Hook<'a>>,
    /// What the search has reached, passed on with each call of the hook.
    pub progress: Progress,
    halt: Option<Halt>,
}

impl std::fmt::Debug for Meter<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Meter")
            .field("used", &self.used)
            .field("budget", &self.budget)
            .field("halt", &self.halt)
            .finish_non_exhaustive()
    }
}

impl<'a> Meter<'a> {
    /// A meter with no budget and no hook (checks outside a plan: an export, a single state).
    #[must_use]
    pub fn unlimited() -> Self {
        Self::new(u64::MAX, None)
    }

    /// A meter stopping at `budget` units, calling `hook` every [`TICK`] units.
    #[must_use]
    pub fn new(budget: u64, hook: Option<Hook<'a>>) -> Self {
        let next_tick = TICK.min(budget.saturating_add(1));
        Meter { used: 0, budget, next_tick, hook, progress: Progress::default(), halt: None }
    }

    /// Spends `units`; `false` once the work must stop (cancelled or over budget), and from then on.
    #[inline]
    pub fn spend(&mut self, units: u64) -> bool {
        self.used = self.used.saturating_add(units);
        if self.used >= self.next_tick {
            self.tick();
        }
        self.halt.is_none()
    }

    /// Calls the hook now (and sets the next call [`TICK`] units on).
    pub fn report(&mut self) {
        // The next call comes a tick on, or where the budget is crossed if that is sooner.
        self.next_tick = self.used.saturating_add(TICK).min(self.budget.saturating_add(1));
        if self.halt.is_none() && self.used > self.budget {
            self.halt = Some(Halt::OverBudget);
        }
        if self.halt.is_some() {
            return;
        }
        self.progress.work = self.used;
        if let Some(hook) = &mut self.hook {
            if !hook(self.progress) {
                self.halt = Some(Halt::Cancelled);
            }
        }
    }

    #[cold]
    fn tick(&mut self) {
        self.report();
    }

    /// Why the work stopped, if it did.
    #[must_use]
    pub fn halted(&self) -> Option<Halt> {
        self.halt
    }

    /// Units spent so far.
    #[must_use]
    pub fn used(&self) -> u64 {
        self.used
    }

    /// The budget.
    #[must_use]
    pub fn budget(&self) -> u64 {
        self.budget
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hook_runs_every_tick_and_the_budget_stops_the_spend_that_crosses_it() {
        let mut calls = Vec::new();
        let mut meter = Meter::new(
            10 * TICK,
            Some(Box::new(|p: Progress| {
                calls.push(p.work);
                true
            })),
        );
        while meter.spend(1000) {}
        assert_eq!(meter.halted(), Some(Halt::OverBudget));
        assert_eq!(meter.used(), 10 * TICK + 1000);
        drop(meter);
        assert_eq!(calls, (1..=10).map(|k| k * TICK).collect::<Vec<_>>());

        let mut small = Meter::new(1_500, None);
        assert!(small.spend(1_000));
        assert!(!small.spend(1_000), "a budget below a tick still stops where it is crossed");
        let mut cancelled = Meter::new(u64::MAX, Some(Box::new(|_| false)));
        assert!(cancelled.spend(TICK - 1));
        assert!(!cancelled.spend(1));
        assert_eq!(cancelled.halted(), Some(Halt::Cancelled));
    }
}
