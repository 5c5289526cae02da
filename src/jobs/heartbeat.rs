//! The leases a worker process holds: the runs its compute threads are executing, renewed by
//! a heartbeat on the runtime with each run's own token, and the runs they gave up (a result
//! that could not be written within the lease), released back to the queue as soon as the
//! database answers. A run that is neither is never renewed, so its lease expires and another
//! claim takes it.

use std::collections::BTreeMap;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use crate::store::{ClaimedRun, Store};

/// The runs in hand (with the time their lease was last known to run to) and the given-up ones.
#[derive(Default)]
pub(super) struct Leases {
    held: Mutex<BTreeMap<i64, (ClaimedRun, Instant)>>,
    given_up: Mutex<Vec<ClaimedRun>>,
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    match m.lock() {
        Ok(g) => g,
        Err(poisoned) => poisoned.into_inner(),
    }
}

impl Leases {
    /// `run` was claimed with a lease of `lease` from about now.
    pub fn hold(&self, run: &ClaimedRun, lease: Duration) {
        lock(&self.held).insert(run.id, (run.clone(), Instant::now() + lease));
    }

    /// The run is no longer executed here (its result written, or its lease lost).
    pub fn drop_run(&self, id: i64) {
        lock(&self.held).remove(&id);
    }

    /// The run is given up: no longer renewed, released when the database answers.
    pub fn give_up(&self, run: &ClaimedRun) {
        self.drop_run(run.id);
        lock(&self.given_up).push(run.clone());
    }

    /// Until when the lease of run `id` is known to hold (None: not in hand).
    pub fn lease_until(&self, id: i64) -> Option<Instant> {
        lock(&self.held).get(&id).map(|(_, t)| *t)
    }

    fn renewed(&self, id: i64, until: Instant) {
        if let Some(entry) = lock(&self.held).get_mut(&id) {
            entry.1 = until;
        }
    }

    /// Every run in hand or given up, forgotten here (the pool stops).
    pub fn take_all(&self) -> Vec<ClaimedRun> {
        let mut runs: Vec<ClaimedRun> = std::mem::take(&mut *lock(&self.held))
            .into_values()
            .map(|(r, _)| r)
            .collect();
        runs.append(&mut lock(&self.given_up));
        runs
    }

    /// One beat: renews the lease of every run in hand, releases the given-up runs. Each
    /// database call is bounded by `limit`, so a hung connection cannot stall the beat.
    pub async fn beat(&self, store: &Store, lease: Duration, limit: Duration) {
        let lease_ms = i64::try_from(lease.as_millis()).unwrap_or(i64::MAX);
        let held: Vec<ClaimedRun> = lock(&self.held).values().map(|(r, _)| r.clone()).collect();
        for run in held {
            let asked = Instant::now();
            match tokio::time::timeout(limit, store.renew_lease(&run, lease_ms)).await {
                Ok(Ok(true)) => self.renewed(run.id, asked + lease),
                Ok(Ok(false)) => {
                    tracing::warn!(run = run.id, "lease lost; another worker owns the run")
                }
                Ok(Err(e)) => tracing::warn!(run = run.id, "lease renewal failed: {e}"),
                Err(_) => tracing::warn!(run = run.id, "lease renewal timed out"),
            }
        }
        let given_up = std::mem::take(&mut *lock(&self.given_up));
        for run in given_up {
            match tokio::time::timeout(limit, store.release_run(&run)).await {
                Ok(Ok(released)) => {
                    tracing::info!(run = run.id, released, "given-up run handed back")
                }
                _ => lock(&self.given_up).push(run),
            }
        }
    }
}
