#!/usr/bin/env python3
"""Bounded load on the dashboard's reads, loopback only (issue 17, acceptance 3).

Starts `flexloads serve` on 127.0.0.1 with a fresh SQLite database (or uses --url), stores the
GBJ and a 244-run study (the paper's Table 1 study, both gusts; by default at a coarse time step
so that it is stored in minutes — the reads do not depend on the step), then measures

1. the first render of each page: the time to fetch, in the browser's order, the page, its
   modules and every /v1 answer the page needs (JavaScript rendering excluded, measured by the
   browser test);
2. a fixed rate (default 200 requests/s, 20 s) of the pages' reads, mixed, while a second
   study computes on the server's workers: achieved rate, p50, p99 and the largest latency.

Standard library only. Exits non-zero when a bound (first render < 1 s, p99 < 50 ms, the rate
held within 5 %) is missed.
"""

import argparse
import http.client
import json
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ASSETS = ["app.js", "api.js", "format.js", "chart.js", "models.js", "planform.js", "analyses.js",
          "studies.js", "study_figures.js", "runs.js", "ranking.js", "style.css"]

local = threading.local()


def connection(host, port):
    c = getattr(local, "conn", None)
    if c is None:
        c = http.client.HTTPConnection(host, port, timeout=30)
        local.conn = c
    return c


def request(base, path, key, method="GET", body=None):
    u = urllib.parse.urlparse(base)
    headers = {"Authorization": f"Bearer {key}"} if key else {}
    if body is not None:
        headers["Content-Type"] = "application/json"
    for attempt in range(2):
        c = connection(u.hostname, u.port)
        try:
            c.request(method, path, body=body, headers=headers)
            r = c.getresponse()
            data = r.read()
            return r.status, data
        except (http.client.HTTPException, OSError):
            c.close()
            local.conn = None
            if attempt:
                raise
    raise RuntimeError("unreachable")


def get_json(base, path, key):
    status, data = request(base, path, key)
    if status != 200:
        raise SystemExit(f"GET {path}: {status} {data[:300]!r}")
    return json.loads(data)


def post_json(base, path, key, doc):
    status, data = request(base, path, key, "POST", json.dumps(doc).encode())
    if status not in (200, 201, 202):
        raise SystemExit(f"POST {path}: {status} {data[:300]!r}")
    return json.loads(data)


def start_server(binary, workers):
    db = os.path.join(tempfile.mkdtemp(prefix="flexloads-load-"), "load.db")
    p = subprocess.Popen([binary, "serve", "--bind", "127.0.0.1:0", "--database-url",
                          f"sqlite://{db}?mode=rwc", "--workers", str(workers)],
                         stdout=subprocess.PIPE, text=True, env=dict(os.environ, RUST_LOG="warn"))
    for line in p.stdout:
        m = re.search(r"listening on (http://127\.0\.0\.1:\d+)", line)
        if m:
            threading.Thread(target=lambda: [None for _ in p.stdout], daemon=True).start()
            return p, m.group(1)
    raise SystemExit("the server did not start")


def wait_study(base, key, sid, limit_s):
    start = time.time()
    while True:
        s = get_json(base, f"/v1/studies/{sid}", key)
        if s["status"] != "running":
            return s
        if time.time() - start > limit_s:
            raise SystemExit(f"study {sid} still running after {limit_s} s")
        time.sleep(1)


def study(model_id, options, parameters=None):
    doc = json.load(open(os.path.join(ROOT, "examples", "gbj-paper-study.json")))
    doc["model"] = model_id
    if options:
        doc["options"] = options
    if parameters:
        doc["parameters"] = parameters
    return doc


def first_renders(base, key, model_id, sid):
    """Per page: the requests it makes, in order; their summed time (a browser overlaps them)."""
    shell = ["/", *[f"/assets/{a}" for a in ASSETS]]
    pages = {
        "models": ["/v1/models?limit=200"],
        "model": [f"/v1/models/{model_id}", f"/v1/models/{model_id}/document"],
        "analyses": ["/v1/models?limit=200", "/v1/analyses?limit=50"],
        "studies": ["/v1/models?limit=200", "/v1/studies?limit=100"],
        "study": [f"/v1/studies/{sid}", f"/v1/studies/{sid}/sensitivities", f"/v1/studies/{sid}/results"],
        "runs": [f"/v1/runs?status={s}&limit=1" for s in ["queued", "running", "failed", "done", "cancelled"]]
        + ["/v1/runs?status=queued&limit=20", "/v1/runs?status=running&limit=50",
           "/v1/runs?status=failed&limit=50", "/health", "/metrics"],
        "ranking": ["/v1/aggregates/ranking"],
    }
    out = {}
    for name, paths in pages.items():
        local.conn = None  # a first visit opens its connection
        t0 = time.perf_counter()
        size = 0
        for p in shell + paths:
            status, data = request(base, p, key)
            if status != 200:
                raise SystemExit(f"{name}: GET {p}: {status}")
            size += len(data)
        out[name] = (time.perf_counter() - t0, size)
    return out


def steady_load(base, key, paths, rate, seconds, threads):
    n = int(rate * seconds)
    latencies = [None] * n
    errors = []
    t0 = time.perf_counter() + 0.2

    def one(i):
        due = t0 + i / rate
        delay = due - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
        start = time.perf_counter()
        try:
            status, _ = request(base, paths[i % len(paths)], key)
            if status != 200:
                errors.append(f"{paths[i % len(paths)]}: {status}")
        except Exception as e:  # noqa: BLE001 — every failure is counted and reported
            errors.append(f"{paths[i % len(paths)]}: {e}")
        latencies[i] = time.perf_counter() - start

    with ThreadPoolExecutor(max_workers=threads) as pool:
        list(pool.map(one, range(n)))
    elapsed = time.perf_counter() - t0
    lat = sorted(x for x in latencies if x is not None)
    pick = lambda q: lat[min(len(lat) - 1, int(q * len(lat)))]  # noqa: E731
    return {"requests": n, "achieved_rate": n / elapsed, "p50_ms": pick(0.5) * 1e3,
            "p99_ms": pick(0.99) * 1e3, "max_ms": lat[-1] * 1e3, "errors": errors}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--binary", default=os.path.join(ROOT, "target", "debug", "flexloads"),
                    help="flexloads binary to start (default target/debug/flexloads)")
    ap.add_argument("--url", help="use a running loopback server instead of starting one")
    ap.add_argument("--key", default=os.environ.get("FLEXLOADS_KEY"), help="API key (or FLEXLOADS_KEY)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--rate", type=float, default=200.0)
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--threads", type=int, default=16)
    ap.add_argument("--paper-options", action="store_true",
                    help="store the 244-run study at the paper's time step (slower)")
    args = ap.parse_args()

    server = None
    base = args.url
    if base:
        if urllib.parse.urlparse(base).hostname not in ("127.0.0.1", "localhost", "::1"):
            raise SystemExit("loopback only: --url must be 127.0.0.1, localhost or ::1")
    else:
        server, base = start_server(args.binary, args.workers)
    try:
        gbj = json.load(open(os.path.join(ROOT, "examples", "gbj.json")))
        model = post_json(base, "/v1/models", args.key, gbj)
        coarse = None if args.paper_options else {
            "step": 0.005, "duration": 0.6, "spectral_radius": 0.9, "damping_ratio": 0.02,
            "vlm_correction": True}
        t = time.time()
        stored = post_json(base, "/v1/studies", args.key, study(model["id"], coarse))
        print(f"storing a {stored['total_runs']}-run study {stored['id']} …", flush=True)
        done = wait_study(base, args.key, stored["id"], 3600)
        print(f"  {done['status']} in {time.time() - t:.0f} s", flush=True)
        if stored["total_runs"] != 244 or done["status"] != "completed":
            raise SystemExit("the stored study is not a completed 244-run study")

        renders = first_renders(base, args.key, model["id"], stored["id"])
        print("first render (page, modules and its /v1 reads, sequential):")
        for name, (secs, size) in renders.items():
            print(f"  {name:9s} {secs * 1e3:7.1f} ms  {size / 1024:8.1f} KiB")

        # A second study computes meanwhile (new runs: another time step).
        busy = post_json(base, "/v1/studies", args.key, study(model["id"], {
            "step": 0.004, "duration": 1.2, "spectral_radius": 0.9, "damping_ratio": 0.02,
            "vlm_correction": True}, [{"parameter": "wing_stiffness", "baseline": 1.0, "lower": 0.25,
                                       "upper": 1.0, "step": 0.075, "scheme": "backward"}]))
        sid = stored["id"]
        reads = ["/v1/studies?limit=100", f"/v1/studies/{sid}", f"/v1/studies/{sid}/sensitivities",
                 f"/v1/studies/{sid}/runs?limit=50", "/v1/runs?status=running&limit=50",
                 "/v1/runs?status=done&limit=1", "/v1/aggregates/ranking", "/v1/models?limit=200",
                 f"/v1/studies/{busy['id']}", "/assets/studies.js", "/"]
        load = steady_load(base, args.key, reads, args.rate, args.seconds, args.threads)
        still = get_json(base, f"/v1/studies/{busy['id']}", args.key)
        print(f"steady reads while study {busy['id']} computes "
              f"({still['progress']['done']}/{still['progress']['total']} runs done at the end):")
        print(f"  {load['requests']} requests at {load['achieved_rate']:.1f}/s: p50 {load['p50_ms']:.1f} ms, "
              f"p99 {load['p99_ms']:.1f} ms, max {load['max_ms']:.1f} ms, {len(load['errors'])} errors")
        if still["status"] != "running" or still["progress"]["done"] == 0 and still["progress"]["running"] == 0:
            print("  note: the second study was not computing during the whole window")
        ok = (all(s < 1.0 for s, _ in renders.values()) and load["p99_ms"] < 50.0
              and load["achieved_rate"] >= 0.95 * args.rate and not load["errors"])
        for e in load["errors"][:5]:
            print(f"  error: {e}")
        print("PASS" if ok else "FAIL")
        return 0 if ok else 1
    finally:
        if server:
            server.terminate()
            server.wait(timeout=30)


if __name__ == "__main__":
    sys.exit(main())
