//! The worker pool of the service (DESIGN §9): a fixed number of plain OS threads — never the
//! async runtime's — that claim runs from the database queue with leases, execute them, write
//! results only while holding the lease, and finish studies whose last run they completed.
//! A heartbeat on the runtime renews the leases of the runs in progress (`heartbeat.rs`); a run
//! whose worker died is claimed again when its lease expires. A result write that fails is
//! retried with backoff while the lease holds, then the run is given up and released. Any
//! number of processes (`flexloads worker`) share one PostgreSQL queue.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicI64, AtomicU64, AtomicUsize, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use tokio::runtime::Handle;

use super::executor::{DesignPointCache, RunOutput, execute};
use super::heartbeat::Leases;
use super::run_failure::{RunFailure, panic_message};
use super::run_spec::RunSpec;
use super::study_finish::{StudyOutcome, finish_study};
use crate::store::{
    ACQUIRE_TIMEOUT, ClaimedRun, Store, StoreError, StudyStatus, encode_series, now_ms,
};

/// How a worker pool behaves.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkerConfig {
    /// Compute threads (default: the number of cores).
    pub threads: usize,
    /// Lease of a claimed run; renewed every third of it while the run computes.
    pub lease: Duration,
    /// Wait between claims when the queue is empty.
    pub poll: Duration,
    /// Worker losses in a row, each while the run was running, after which the run is failed
    /// as one that kills its worker (see `store::leases`).
    pub max_losses: i64,
    /// How long a stopping pool waits for the runs in hand before it releases them.
    pub shutdown_grace: Duration,
    /// Identifies this process in the leases it holds.
    pub name: String,
}

impl WorkerConfig {
    pub fn new(threads: usize) -> WorkerConfig {
        WorkerConfig {
            threads,
            lease: Duration::from_secs(30),
            poll: Duration::from_millis(200),
            max_losses: 3,
            shutdown_grace: Duration::from_secs(10),
            name: format!(
                "{}-{}-{}",
                std::env::var("HOSTNAME").unwrap_or_else(|_| "worker".into()),
                std::process::id(),
                crate::store::random_hex(4).unwrap_or_else(|_| "0".into())
            ),
        }
    }
}

/// Counters of a pool (exported as metrics).
#[derive(Debug, Default)]
pub struct WorkerStats {
    pub completed: AtomicU64,
    pub failed: AtomicU64,
    /// Results discarded because the lease had expired and another worker took the run.
    pub lost_leases: AtomicU64,
    pub busy_threads: AtomicUsize,
    /// Sum of the compute time of completed runs [ms].
    pub compute_ms: AtomicU64,
    pub studies_finished: AtomicU64,
}

/// Stops a pool's claiming from anywhere (a signal handler) before it is shut down.
#[derive(Clone)]
pub struct StopClaiming(Arc<AtomicBool>);

impl StopClaiming {
    pub fn stop(&self) {
        self.0.store(true, Ordering::Relaxed);
    }
}

/// A running pool; [`WorkerPool::shutdown`] lets each thread finish its current run.
pub struct WorkerPool {
    stop: Arc<AtomicBool>,
    shared: Arc<Shared>,
    threads: Vec<JoinHandle<()>>,
    heartbeat: tokio::task::JoinHandle<()>,
    pub stats: Arc<WorkerStats>,
    pub config: WorkerConfig,
}

struct Shared {
    store: Store,
    runtime: Handle,
    config: WorkerConfig,
    stop: Arc<AtomicBool>,
    stats: Arc<WorkerStats>,
    cache: DesignPointCache,
    last_sweep_ms: AtomicI64,
    leases: Leases,
}

impl WorkerPool {
    /// Starts `config.threads` compute threads on `store`; `runtime` runs their database calls.
    pub fn start(store: Store, runtime: Handle, config: WorkerConfig) -> WorkerPool {
        let stop = Arc::new(AtomicBool::new(false));
        let stats = Arc::new(WorkerStats::default());
        let shared = Arc::new(Shared {
            store: store.clone(),
            runtime: runtime.clone(),
            config: config.clone(),
            stop: stop.clone(),
            stats: stats.clone(),
            cache: DesignPointCache::new(2 * config.threads.max(1)),
            last_sweep_ms: AtomicI64::new(0),
            leases: Leases::default(),
        });
        let threads = (0..config.threads)
            .filter_map(|i| {
                let shared = shared.clone();
                std::thread::Builder::new()
                    .name(format!("flexloads-compute-{i}"))
                    .spawn(move || compute_loop(&shared))
                    .map_err(|e| tracing::error!("cannot start compute thread {i}: {e}"))
                    .ok()
            })
            .collect();
        // Beats until the pool is shut down, past the stop of claiming, so that the runs
        // finishing in the grace period keep their leases.
        let heartbeat = {
            let shared = shared.clone();
            let lease = config.lease;
            runtime.spawn(async move {
                loop {
                    tokio::time::sleep(lease / 3).await;
                    shared.leases.beat(&store, lease, lease / 3).await;
                }
            })
        };
        tracing::info!(
            worker = %config.name,
            threads = config.threads,
            "worker pool started"
        );
        WorkerPool {
            stop,
            shared,
            threads,
            heartbeat,
            stats,
            config,
        }
    }

    /// A handle that stops the claiming of new runs.
    pub fn stop_claiming(&self) -> StopClaiming {
        StopClaiming(self.stop.clone())
    }

    /// Stops claiming, waits up to `config.shutdown_grace` for the runs in progress, releases
    /// the ones still computing (another worker claims them at once, no loss counted) and the
    /// given-up ones, stops the heartbeat. Call it on a blocking thread.
    pub fn shutdown(self) {
        self.stop.store(true, Ordering::Relaxed);
        let deadline = Instant::now() + self.config.shutdown_grace;
        let mut unfinished = 0;
        for t in self.threads {
            while !t.is_finished() && Instant::now() < deadline {
                std::thread::sleep(Duration::from_millis(20));
            }
            if t.is_finished() {
                let _ = t.join();
            } else {
                unfinished += 1;
            }
        }
        self.heartbeat.abort();
        let store = &self.shared.store;
        for run in self.shared.leases.take_all() {
            let released = self.shared.runtime.block_on(tokio::time::timeout(
                ACQUIRE_TIMEOUT + Duration::from_secs(1),
                store.release_run(&run),
            ));
            match released {
                Ok(Ok(r)) => tracing::info!(run = run.id, released = r, "run handed back"),
                Ok(Err(e)) => tracing::warn!(run = run.id, "releasing: {e}; its lease will expire"),
                Err(_) => {
                    tracing::warn!(run = run.id, "releasing timed out; its lease will expire")
                }
            }
        }
        tracing::info!(
            worker = %self.config.name,
            unfinished,
            "worker pool stopped"
        );
    }
}

fn lease_ms(config: &WorkerConfig) -> i64 {
    i64::try_from(config.lease.as_millis()).unwrap_or(i64::MAX)
}

fn compute_loop(shared: &Shared) {
    let c = &shared.config;
    while !shared.stop.load(Ordering::Relaxed) {
        let claimed =
            shared
                .runtime
                .block_on(shared.store.claim_run(&c.name, lease_ms(c), c.max_losses));
        match claimed {
            Ok(Some(run)) => {
                shared.leases.hold(&run, c.lease);
                shared.stats.busy_threads.fetch_add(1, Ordering::Relaxed);
                process(shared, &run);
                shared.stats.busy_threads.fetch_sub(1, Ordering::Relaxed);
                shared.leases.drop_run(run.id);
            }
            Ok(None) => {
                sweep(shared);
                std::thread::sleep(c.poll);
            }
            Err(e) => {
                tracing::warn!("claiming a run failed: {e}");
                std::thread::sleep(c.poll * 5);
            }
        }
    }
}

/// Computes a run on a thread of its own: a panic in the solver (a bug) ends that thread and
/// the run, as an internal failure, and this compute thread lives on. The cache survives one
/// (its lock recovers from poisoning; an unfinished entry stays empty).
fn compute(shared: &Shared, run: &ClaimedRun) -> Result<RunOutput, RunFailure> {
    let spec: RunSpec = serde_json::from_str(&run.spec)?;
    let document = || match shared
        .runtime
        .block_on(shared.store.document(&run.model_hash))
    {
        Ok(Some(d)) => Ok(d),
        Ok(None) => Err(RunFailure::MissingDocument(run.model_hash.clone())),
        Err(e) => Err(RunFailure::from(e)),
    };
    let solve = || execute(&shared.cache, &run.model_hash, document, &spec);
    std::thread::scope(|scope| {
        let spawned = std::thread::Builder::new()
            .name(format!("flexloads-run-{}", run.id))
            .spawn_scoped(scope, solve);
        match spawned {
            Ok(handle) => handle
                .join()
                .unwrap_or_else(|panic| Err(RunFailure::Panicked(panic_message(&*panic)))),
            Err(e) => {
                tracing::warn!(
                    run = run.id,
                    "no thread for the run ({e}); computing it here"
                );
                execute(&shared.cache, &run.model_hash, document, &spec)
            }
        }
    })
}

/// The stored result and histories of a completed run.
fn encoded(output: &RunOutput) -> Result<(String, Vec<u8>), RunFailure> {
    let result =
        serde_json::to_string(&output.result).map_err(|e| RunFailure::Encoding(e.to_string()))?;
    Ok((result, encode_series(&output.histories)?))
}

fn process(shared: &Shared, run: &ClaimedRun) {
    let store = &shared.store;
    let rt = &shared.runtime;
    let start = Instant::now();
    let written = match compute(shared, run).and_then(|output| encoded(&output)) {
        Ok((result, blob)) => {
            let ok = write_within_lease(shared, run, || {
                rt.block_on(store.complete_run(run, &result, &blob))
            });
            if matches!(ok, Ok(true)) {
                shared.stats.completed.fetch_add(1, Ordering::Relaxed);
                let ms = u64::try_from(start.elapsed().as_millis()).unwrap_or(u64::MAX);
                shared.stats.compute_ms.fetch_add(ms, Ordering::Relaxed);
            }
            ok
        }
        Err(failure) => {
            let (kind, reason) = (failure.kind(), failure.to_string());
            tracing::info!(run = run.id, kind = kind.as_str(), %reason, "run failed");
            let ok = write_within_lease(shared, run, || {
                rt.block_on(store.fail_run(run, kind, &reason))
            });
            if matches!(ok, Ok(true)) {
                shared.stats.failed.fetch_add(1, Ordering::Relaxed);
            }
            ok
        }
    };
    shared.leases.drop_run(run.id);
    match written {
        Ok(true) => {}
        Ok(false) => {
            shared.stats.lost_leases.fetch_add(1, Ordering::Relaxed);
            tracing::warn!(
                run = run.id,
                "lease lost before the result was written; another worker owns the run"
            );
            return;
        }
        Err(e) => {
            tracing::warn!(
                run = run.id,
                "writing the result failed within its lease: {e}; the run is given up"
            );
            shared.leases.give_up(run);
            return;
        }
    }
    match rt.block_on(store.open_studies_of_run(run.id)) {
        Ok(studies) => {
            for (study, tenant) in studies {
                try_finish(shared, &study, &tenant);
            }
        }
        Err(e) => tracing::warn!("finding the studies of run {}: {e}", run.id),
    }
}

/// Runs `write` until the database answers, with exponential backoff, while the run's lease
/// (as last renewed) holds; the last error once it has run out.
fn write_within_lease(
    shared: &Shared,
    run: &ClaimedRun,
    write: impl Fn() -> Result<bool, StoreError>,
) -> Result<bool, StoreError> {
    let mut wait = Duration::from_millis(100);
    loop {
        let e = match write() {
            Ok(written) => return Ok(written),
            Err(e) => e,
        };
        let holds = shared
            .leases
            .lease_until(run.id)
            .is_some_and(|until| Instant::now() + wait < until);
        if !holds {
            return Err(e);
        }
        tracing::warn!(
            run = run.id,
            "writing the result failed: {e}; again in {wait:?}"
        );
        std::thread::sleep(wait);
        wait = (wait * 2).min(shared.config.lease / 4);
    }
}

/// Finishes every open study whose runs are all done; runs at most every two seconds per
/// process while idle (a worker killed between its last run and the study's end leaves the
/// study to this sweep).
fn sweep(shared: &Shared) {
    let now = now_ms();
    let last = shared.last_sweep_ms.load(Ordering::Relaxed);
    if now - last < 2000
        || shared
            .last_sweep_ms
            .compare_exchange(last, now, Ordering::Relaxed, Ordering::Relaxed)
            .is_err()
    {
        return;
    }
    let rt = &shared.runtime;
    match rt.block_on(shared.store.open_studies()) {
        Ok(studies) => {
            for (study, tenant) in studies {
                try_finish(shared, &study, &tenant);
            }
        }
        Err(e) => tracing::warn!("listing open studies: {e}"),
    }
}

fn try_finish(shared: &Shared, study_id: &str, tenant: &str) {
    let store = &shared.store;
    let rt = &shared.runtime;
    let loaded = rt.block_on(async {
        let progress = store.study_progress(study_id).await?;
        if !progress.finished() {
            return Ok(None);
        }
        let Some(study) = store.study(tenant, study_id).await? else {
            return Ok(None);
        };
        let Some(model) = store.model(tenant, &study.model_id).await? else {
            return Ok(None);
        };
        let baseline = store.document(&model.content_hash).await?;
        let runs = store.study_runs(study_id).await?;
        Ok::<_, crate::store::StoreError>(Some((study, baseline, runs)))
    });
    let (study, baseline, runs) = match loaded {
        Ok(Some((s, Some(b), r))) => (s, b, r),
        Ok(_) => return,
        Err(e) => {
            tracing::warn!(study = study_id, "loading a finished study: {e}");
            return;
        }
    };
    let (status, results, error) = match finish_study(&study.definition, &baseline, &runs) {
        StudyOutcome::Completed { station, results } => {
            let doc = serde_json::json!({ "station": station, "results": results });
            (StudyStatus::Completed, Some(doc.to_string()), None)
        }
        StudyOutcome::Failed(reason) => (StudyStatus::Failed, None, Some(reason)),
    };
    match rt.block_on(store.finish_study(study_id, status, results.as_deref(), error.as_deref())) {
        Ok(true) => {
            shared
                .stats
                .studies_finished
                .fetch_add(1, Ordering::Relaxed);
            tracing::info!(study = study_id, status = status.as_str(), "study finished");
        }
        Ok(false) => {}
        Err(e) => tracing::warn!(study = study_id, "storing the study outcome: {e}"),
    }
}
