#!/usr/bin/env python3
"""Soak of the service (issue 19, deliverable 4): runs a study while reader threads poll the
read endpoints a dashboard uses, and reports requests per second, p50/p99 latency and errors.
Loopback only, standard library only, bounded in time.

    scripts/soak.py [--seconds 120] [--readers 8] [--paper] [--url http://127.0.0.1:PORT]
                    [--database-url URL] [--binary target/debug/flexloads]

The study is the GBJ's with one parameter (28 runs), or with --paper the paper study (244
runs). Without --url it starts `flexloads serve` on an OS-chosen loopback port (a fresh SQLite
database in a temporary directory unless --database-url is given) and stops it at the end.
Exit status 1 on any error (a 5xx, a refused or timed-out request) or a study not complete
within --seconds.
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.parse
import urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def loopback(url):
    host = urllib.parse.urlparse(url).hostname
    return host in ("127.0.0.1", "localhost", "::1")


def request(base, method, path, body=None, timeout=30):
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(base + path, data=data, method=method)
    if data is not None:
        req.add_header("Content-Type", "application/json")
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


def start_server(binary, database_url):
    if not os.access(binary, os.X_OK):
        sys.exit(f"{binary} not found: run `cargo build --bin flexloads` or pass --binary")
    proc = subprocess.Popen(
        [binary, "serve", "--bind", "127.0.0.1:0", "--database-url", database_url],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    deadline = time.time() + 60
    while time.time() < deadline:
        line = proc.stdout.readline()
        m = re.search(r"listening on (http://\S+)", line)
        if m:
            threading.Thread(target=proc.stdout.read, daemon=True).start()
            return proc, m.group(1)
        if not line and proc.poll() is not None:
            break
    proc.kill()
    sys.exit("the server did not start")


def submit_study(base, paper):
    with open(os.path.join(ROOT, "examples", "gbj.json")) as f:
        model = json.load(f)
    s, body = request(base, "POST", "/v1/models", model)
    if s not in (200, 201):
        sys.exit(f"model upload: {s} {body[:300]!r}")
    with open(os.path.join(ROOT, "examples", "gbj-paper-study.json")) as f:
        study = json.load(f)
    study["model"] = json.loads(body)["id"]
    if not paper:
        # One parameter, 7 design points x 2 gusts x 2 kinematics = 28 runs (the fault suite's).
        study["parameters"] = [
            {"parameter": "engine_mass", "baseline": 0.0, "lower": -0.03, "upper": 0.03,
             "step": 0.01, "scheme": "central"}
        ]
    s, body = request(base, "POST", "/v1/studies", study)
    if s != 202:
        sys.exit(f"study submission: {s} {body[:300]!r}")
    submitted = json.loads(body)
    return submitted["id"], submitted["total_runs"]


class Tally:
    def __init__(self):
        self.lock = threading.Lock()
        self.latencies = []
        self.errors = {}

    def record(self, path, seconds, status):
        with self.lock:
            self.latencies.append(seconds)
            if status is None or status >= 500:
                key = f"{path.split('?')[0]} -> {status}"
                self.errors[key] = self.errors.get(key, 0) + 1


def reader(base, study, tally, stop):
    paths = [
        "/health",
        f"/v1/studies/{study}",
        f"/v1/studies/{study}/runs?limit=50",
        f"/v1/studies/{study}/results",
        "/v1/runs?limit=20",
        "/v1/aggregates/ranking?limit=10",
    ]
    i = 0
    while not stop.is_set():
        path = paths[i % len(paths)]
        i += 1
        t = time.perf_counter()
        try:
            status, _ = request(base, "GET", path, timeout=10)
        except (urllib.error.URLError, OSError):
            status = None
        tally.record(path, time.perf_counter() - t, status)


def percentile(sorted_values, q):
    if not sorted_values:
        return float("nan")
    k = min(len(sorted_values) - 1, int(round(q * (len(sorted_values) - 1))))
    return sorted_values[k]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=120.0)
    ap.add_argument("--readers", type=int, default=8)
    ap.add_argument("--paper", action="store_true", help="the full GBJ paper study (244 runs)")
    ap.add_argument("--url")
    ap.add_argument("--database-url")
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
    ap.add_argument("--binary", default=os.path.join(target, "debug", "flexloads"))
    args = ap.parse_args()

    tmp = tempfile.TemporaryDirectory()
    proc = None
    base = args.url
    if base is None:
        db = args.database_url or f"sqlite://{tmp.name}/soak.db?mode=rwc"
        proc, base = start_server(args.binary, db)
    if not loopback(base):
        sys.exit(f"{base} is not a loopback address")
    try:
        study, total = submit_study(base, args.paper)
        tally, stop = Tally(), threading.Event()
        threads = [
            threading.Thread(target=reader, args=(base, study, tally, stop))
            for _ in range(args.readers)
        ]
        start = time.perf_counter()
        for t in threads:
            t.start()
        status = None
        while time.perf_counter() - start < args.seconds:
            s, body = request(base, "GET", f"/v1/studies/{study}")
            status = json.loads(body).get("status") if s == 200 else None
            if status in ("completed", "failed", "cancelled"):
                break
            time.sleep(0.5)
        elapsed = time.perf_counter() - start
        stop.set()
        for t in threads:
            t.join()
    finally:
        if proc is not None:
            proc.terminate()
            proc.wait(timeout=30)
        tmp.cleanup()

    lat = sorted(tally.latencies)
    n_err = sum(tally.errors.values())
    print(f"study {study}: {total} runs, status {status} after {elapsed:.1f} s")
    print(
        f"{len(lat)} reads by {args.readers} readers: {len(lat) / elapsed:.0f} req/s, "
        f"p50 {1000 * percentile(lat, 0.5):.1f} ms, p99 {1000 * percentile(lat, 0.99):.1f} ms, "
        f"max {1000 * (lat[-1] if lat else float('nan')):.1f} ms, errors {n_err}"
    )
    for key, count in sorted(tally.errors.items()):
        print(f"  {count} × {key}")
    return 0 if n_err == 0 and status == "completed" else 1


if __name__ == "__main__":
    sys.exit(main())
