//! The run queue of the store on SQLite and PostgreSQL: concurrent claims never hand one run
//! to two workers, a lease guards the result, an expired lease re-queues its run, workers lost
//! while running different runs fail none of them (issue 19, C), and a run that kills every
//! worker that runs it is failed with a stated reason.

mod service_support;

use std::collections::BTreeSet;
use std::sync::Arc;

use flexloads::store::{NewAnalysis, NewRun, Store};
use service_support::{fresh_postgres, fresh_sqlite};

async fn with_runs(url: &str, batch: &str, n: usize) -> (Store, flexloads::store::Tenant) {
    let store = Store::connect(url).await.expect("connect");
    let tenant = store
        .ensure_tenant("queue-test", 10_000)
        .await
        .expect("tenant");
    let model = store
        .put_model(&tenant.id, "m", "hash-m", "{}", "{}")
        .await
        .expect("model");
    let runs = (0..n)
        .map(|i| NewRun {
            key: format!("{batch}-{i}"),
            model_hash: "hash-m".into(),
            spec: "{}".into(),
            kinematics: "linear".into(),
        })
        .collect();
    store
        .create_analysis(
            &tenant,
            &NewAnalysis {
                model_id: model.row.id,
                request: "{}".into(),
                runs,
            },
        )
        .await
        .expect("store")
        .expect("within quota");
    (store, tenant)
}

async fn queue_semantics(url: &str) {
    let (store, _) = with_runs(url, "race", 40).await;
    let store = Arc::new(store);
    // Eight claimers race for 40 runs: each run is handed out exactly once.
    let mut tasks = Vec::new();
    for w in 0..8 {
        let store = store.clone();
        tasks.push(tokio::spawn(async move {
            let mut got = Vec::new();
            while let Some(run) = store
                .claim_run(&format!("w{w}"), 60_000, 3)
                .await
                .expect("claim")
            {
                got.push(run.id);
            }
            got
        }));
    }
    let mut all = Vec::new();
    for t in tasks {
        all.extend(t.await.expect("task"));
    }
    let distinct: BTreeSet<i64> = all.iter().copied().collect();
    assert_eq!(all.len(), 40, "every run claimed");
    assert_eq!(distinct.len(), 40, "no run claimed twice");

    // A lease guards the result: an expired lease lets another worker take the run, and the
    // first worker's late result is refused.
    let (store, _) = with_runs(url, "lease", 1).await;
    let first = store
        .claim_run("slow", 1, 3)
        .await
        .expect("claim")
        .expect("a run");
    tokio::time::sleep(std::time::Duration::from_millis(20)).await;
    let second = store
        .claim_run("fast", 60_000, 3)
        .await
        .expect("claim")
        .expect("re-queued");
    assert_eq!(first.id, second.id);
    assert_eq!(second.attempts, 2);
    assert!(
        !store
            .complete_run(&first, "{\"late\":true}", b"")
            .await
            .expect("write")
    );
    assert!(
        store
            .complete_run(&second, "{\"ok\":true}", b"")
            .await
            .expect("write")
    );
    assert!(
        !store
            .complete_run(&second, "{\"twice\":true}", b"")
            .await
            .expect("write")
    );
    assert!(
        store
            .claim_run("any", 60_000, 3)
            .await
            .expect("claim")
            .is_none()
    );

    // Workers that die: two runs, each worker lost while holding one of them, alternately, six
    // times each. No run was running at three losses in a row, so none is failed, however
    // often it was claimed; both are then completed.
    let (store, tenant) = with_runs(url, "crashes", 2).await;
    let mut held = Vec::new();
    for round in 0..7 {
        held.clear();
        for side in ["a", "b"] {
            let run = store
                .claim_run(&format!("{side}{round}"), 300, 3)
                .await
                .expect("claim")
                .unwrap_or_else(|| panic!("round {round}: no run for worker {side}{round}"));
            held.push(run);
        }
        assert_ne!(held[0].id, held[1].id);
        if round < 6 {
            tokio::time::sleep(std::time::Duration::from_millis(350)).await;
        }
    }
    for run in &held {
        assert_eq!(run.attempts, 7);
        assert!(store.complete_run(run, "{}", b"").await.expect("write"));
        let row = store
            .run(&tenant.id, run.id)
            .await
            .expect("read")
            .expect("run");
        assert_eq!(row.status.as_str(), "done");
    }

    // A run that kills its worker: its lease expires on three different workers in a row, with
    // no other worker lost in between, and it is failed with that reason.
    let (store, tenant) = with_runs(url, "poison", 1).await;
    let mut poison = 0;
    for w in ["a", "b", "c"] {
        let run = store
            .claim_run(w, 1, 3)
            .await
            .expect("claim")
            .expect("a run");
        poison = run.id;
        tokio::time::sleep(std::time::Duration::from_millis(20)).await;
    }
    assert!(
        store
            .claim_run("d", 60_000, 3)
            .await
            .expect("claim")
            .is_none()
    );
    let run = store
        .run(&tenant.id, poison)
        .await
        .expect("read")
        .expect("run");
    assert_eq!(run.status.as_str(), "failed");
    assert!(
        run.error
            .as_deref()
            .is_some_and(|e| e.contains("abandoned") && e.contains("kills its worker")),
        "{:?}",
        run.error
    );
}

fn block_on(f: impl std::future::Future<Output = ()>) {
    tokio::runtime::Builder::new_multi_thread()
        .worker_threads(4)
        .enable_all()
        .build()
        .expect("runtime")
        .block_on(f);
}

#[test]
fn sqlite_queue() {
    let url = fresh_sqlite();
    block_on(queue_semantics(&url));
}

#[test]
fn postgres_queue() {
    let url = fresh_postgres();
    block_on(queue_semantics(&url));
}
