-- flexloads result store, SQLite dialect. Lost leases: a worker whose lease on a run expired
-- (it died, or lost the database), recorded once when another worker claims one of its runs.
CREATE TABLE worker_losses (
    id          INTEGER PRIMARY KEY AUTOINCREMENT,
    worker      TEXT NOT NULL UNIQUE,
    detected_at BIGINT NOT NULL
);

-- lost_owner: the worker whose lease had expired when the run was last claimed; losses: the
-- worker losses in a row, with no other worker lost in between, that happened while the run
-- was running; last_loss: the id of the latest of them.
ALTER TABLE runs ADD COLUMN lost_owner TEXT;
ALTER TABLE runs ADD COLUMN losses BIGINT NOT NULL DEFAULT 0;
ALTER TABLE runs ADD COLUMN last_loss BIGINT;
