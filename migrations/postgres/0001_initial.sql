-- flexloads result store, PostgreSQL dialect. Times are Unix milliseconds; JSON documents are TEXT.
CREATE TABLE tenants (
    id              TEXT PRIMARY KEY,
    name            TEXT NOT NULL UNIQUE,
    max_queued_runs BIGINT NOT NULL,
    created_at      BIGINT NOT NULL
);

CREATE TABLE api_keys (
    id         TEXT PRIMARY KEY,
    tenant_id  TEXT NOT NULL REFERENCES tenants(id),
    key_hash   TEXT NOT NULL UNIQUE,
    label      TEXT NOT NULL,
    created_at BIGINT NOT NULL,
    revoked_at BIGINT
);

-- Canonical SI model documents by content hash, shared by tenants' model rows and runs.
CREATE TABLE model_documents (
    hash     TEXT PRIMARY KEY,
    document TEXT NOT NULL,
    bytes    BIGINT NOT NULL
);

CREATE TABLE models (
    id         TEXT PRIMARY KEY,
    tenant_id  TEXT NOT NULL REFERENCES tenants(id),
    hash       TEXT NOT NULL REFERENCES model_documents(hash),
    name       TEXT NOT NULL,
    summary    TEXT NOT NULL,
    created_at BIGINT NOT NULL,
    UNIQUE (tenant_id, hash)
);

-- The queue: one row per unique analysis of a tenant (content key), claimed with leases.
CREATE TABLE runs (
    id               BIGSERIAL PRIMARY KEY,
    tenant_id        TEXT NOT NULL REFERENCES tenants(id),
    run_key          TEXT NOT NULL,
    model_hash       TEXT NOT NULL REFERENCES model_documents(hash),
    spec             TEXT NOT NULL,
    kinematics       TEXT NOT NULL,
    status           TEXT NOT NULL,
    attempts         BIGINT NOT NULL DEFAULT 0,
    lease_owner      TEXT,
    lease_token      TEXT,
    lease_expires_at BIGINT,
    created_at       BIGINT NOT NULL,
    started_at       BIGINT,
    finished_at      BIGINT,
    result           TEXT,
    histories        BYTEA,
    error            TEXT,
    UNIQUE (tenant_id, run_key)
);
CREATE INDEX runs_claim ON runs (status, id);

CREATE TABLE studies (
    id           TEXT PRIMARY KEY,
    tenant_id    TEXT NOT NULL REFERENCES tenants(id),
    model_id     TEXT NOT NULL REFERENCES models(id),
    name         TEXT NOT NULL,
    definition   TEXT NOT NULL,
    parameters   TEXT NOT NULL,
    status       TEXT NOT NULL,
    total_runs   BIGINT NOT NULL,
    shared_runs  BIGINT NOT NULL,
    created_at   BIGINT NOT NULL,
    finished_at  BIGINT,
    results      TEXT,
    error        TEXT
);
CREATE INDEX studies_tenant ON studies (tenant_id, created_at);

CREATE TABLE study_runs (
    study_id       TEXT NOT NULL REFERENCES studies(id),
    analysis_index BIGINT NOT NULL,
    run_id         BIGINT NOT NULL REFERENCES runs(id),
    PRIMARY KEY (study_id, analysis_index)
);
CREATE INDEX study_runs_run ON study_runs (run_id);

CREATE TABLE analyses (
    id         TEXT PRIMARY KEY,
    tenant_id  TEXT NOT NULL REFERENCES tenants(id),
    model_id   TEXT NOT NULL REFERENCES models(id),
    request    TEXT NOT NULL,
    created_at BIGINT NOT NULL
);
CREATE INDEX analyses_tenant ON analyses (tenant_id, created_at);

CREATE TABLE analysis_runs (
    analysis_id TEXT NOT NULL REFERENCES analyses(id),
    position    BIGINT NOT NULL,
    run_id      BIGINT NOT NULL REFERENCES runs(id),
    PRIMARY KEY (analysis_id, position)
);
