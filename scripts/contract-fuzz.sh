#!/usr/bin/env bash
# Contract fuzzing of the live server (issue 19, deliverable 3): schemathesis (PyPI) generates
# requests from api/openapi.yaml — valid and invalid bodies, paths and query parameters — and
# fails on any 5xx, on a response that the contract does not document (status, content type or
# body schema), and on a response slower than the bound below. Loopback only, bounded in time.
#
#   scripts/contract-fuzz.sh [MAX_EXAMPLES] [DATABASE_URL]
#
# Defaults: 40 examples per operation, a fresh SQLite database in a temporary directory (pass
# postgres://postgres@127.0.0.1:5432/DB for PostgreSQL; the database must exist). The whole
# run is cut at FUZZ_SECONDS (default 170 s). Uses schemathesis $SCHEMATHESIS_VERSION (pinned
# below), installed with pip into a virtual environment under the target directory.
set -euo pipefail
cd "$(dirname "$0")/.."
examples="${1:-40}"
budget="${FUZZ_SECONDS:-170}"
target_dir="${CARGO_TARGET_DIR:-$PWD/target}"
tmp="$(mktemp -d)"
database="${2:-sqlite://$tmp/fuzz.db?mode=rwc}"

version="${SCHEMATHESIS_VERSION:-4.32.5}"
venv="$target_dir/schemathesis-venv"
st="$venv/bin/st"
if ! "$st" --version 2>/dev/null | grep -qF "$version"; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet "schemathesis==$version"
fi

# FLEXLOADS_BIN: a binary already built (CI passes the one `cargo test` built, which a plain
# `cargo build` would rebuild: the tests' dev-dependencies unify other features).
bin="${FLEXLOADS_BIN:-}"
if [ -z "$bin" ]; then
    cargo build --quiet --locked --bin flexloads
    bin="$target_dir/debug/flexloads"
fi
log="$tmp/serve.log"
"$bin" serve --bind 127.0.0.1:0 --database-url "$database" --workers 1 >"$log" 2>&1 &
server=$!
cleanup() { kill "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; rm -rf "$tmp"; }
trap cleanup EXIT
url=""
for _ in $(seq 1 100); do
    url="$(grep -o 'listening on [^ ]*' "$log" | awk '{print $3}' || true)"
    [ -n "$url" ] && break
    sleep 0.2
done
[ -n "$url" ] || { echo "server did not start:"; cat "$log"; exit 1; }
echo "contract fuzzing $url with $examples examples per operation (at most $budget s)"

# not_a_server_error: no 5xx. status_code_conformance, content_type_conformance,
# response_schema_conformance: every answer is one the contract documents.
# max_response_time: no request hangs (a validation is milliseconds; planning a study at its
# limits about a second).
timeout --signal=INT "$((budget + 60))" "$st" run "$PWD/api/openapi.yaml" \
    --url "$url" \
    --checks not_a_server_error,status_code_conformance,content_type_conformance,response_schema_conformance \
    --max-response-time 20 \
    --max-examples "$examples" \
    --phases examples,coverage,fuzzing \
    --max-time "$budget" \
    --generation-allow-x00 true \
    --workers 1 \
    --no-color \
    --suppress-health-check all \
    --request-timeout 30
