#!/usr/bin/env python3
"""A design-tool client of the flexloads service, Python standard library only.

Uploads a stick model, submits a sensitivity study on it, waits while printing progress, and
prints the verdict table: per parameter the sensitivity zeta of the nonlinear increment, the
largest normalised prediction error, and whether the local sensitivity is adequate.

    python3 examples/client.py --url http://127.0.0.1:8080 \
        --model examples/gbj.json --study examples/gbj-paper-study.json [--key KEY]

Exit status: 0 when the study completed, 1 when it failed or was cancelled, 2 on a request error.
"""

import argparse
import json
import sys
import time
import urllib.error
import urllib.request


class ServiceError(Exception):
    """A non-2xx answer, with the service's error document."""

    def __init__(self, status, body):
        self.status = status
        self.body = body
        error = body.get("error", {}) if isinstance(body, dict) else {}
        where = f" at {error['path']}" if error.get("path") else ""
        super().__init__(f"HTTP {status} {error.get('code', '?')}{where}: {error.get('message', body)}")


class Client:
    def __init__(self, url, key=None, timeout=60.0):
        self.url = url.rstrip("/")
        self.key = key
        self.timeout = timeout

    def request(self, method, path, document=None):
        data = None if document is None else json.dumps(document).encode("utf-8")
        req = urllib.request.Request(self.url + path, data=data, method=method)
        if data is not None:
            req.add_header("Content-Type", "application/json")
        if self.key:
            req.add_header("Authorization", "Bearer " + self.key)
        try:
            with urllib.request.urlopen(req, timeout=self.timeout) as r:
                return r.status, json.loads(r.read().decode("utf-8"))
        except urllib.error.HTTPError as e:
            raw = e.read().decode("utf-8", "replace")
            try:
                body = json.loads(raw)
            except ValueError:
                body = raw
            raise ServiceError(e.code, body) from None

    def get(self, path):
        return self.request("GET", path)[1]

    def post(self, path, document):
        return self.request("POST", path, document)


def upload_model(client, path):
    with open(path, encoding="utf-8") as f:
        model = json.load(f)
    status, row = client.post("/v1/models", model)
    print(f"model {row['id']} ({row['name']}): {'stored' if status == 201 else 'already stored'}")
    return row["id"]


def wait(client, study_id, poll):
    last = None
    while True:
        study = client.get(f"/v1/studies/{study_id}")
        p = study["progress"]
        line = f"  {p['done'] + p['failed']}/{p['total']} runs ({p['running']} running, {p['failed']} failed)"
        if line != last:
            print(line, flush=True)
            last = line
        if study["status"] != "running":
            return study
        time.sleep(poll)


def verdict_table(sensitivities):
    rows = [("parameter", "scheme", "zeta+ [N·m/unit]", "zeta- [N·m/unit]", "max error", "verdict")]
    for p in sensitivities["parameters"]:
        name = p.get("label") or p["parameter"]
        zp = (p["positive"]["zeta"] or {}).get("value")
        zn = (p["negative"]["zeta"] or {}).get("value")
        rows.append((
            name,
            p["scheme"],
            f"{zp:+.4g}" if zp is not None else "-",
            f"{zn:+.4g}" if zn is not None else "-",
            f"{100 * p['max_error']:.3f} %",
            p["verdict"],
        ))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    for r in rows:
        print("  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--url", default="http://127.0.0.1:8080")
    ap.add_argument("--key", help="API key (needed unless the server runs on loopback without keys)")
    ap.add_argument("--model", required=True, help="stick model JSON file")
    ap.add_argument("--study", required=True, help="study definition JSON file (flexloads/study/1)")
    ap.add_argument("--poll", type=float, default=1.0, help="seconds between progress polls")
    args = ap.parse_args()
    client = Client(args.url, args.key)
    try:
        model_id = upload_model(client, args.model)
        with open(args.study, encoding="utf-8") as f:
            definition = json.load(f)
        definition["model"] = model_id
        _, study = client.post("/v1/studies", definition)
        print(f"study {study['id']}: {study['total_runs']} runs ({study['shared_runs']} shared)")
        study = wait(client, study["id"], args.poll)
        if study["status"] != "completed":
            print(f"study {study['status']}: {study.get('error', '')}")
            return 1
        sens = client.get(f"/v1/studies/{study['id']}/sensitivities")
        print(f"station {sens['station']}, allowable error {100 * sens['allowable_error']:.2f} %")
        verdict_table(sens)
        return 0
    except ServiceError as e:
        print(f"flexloads: {e}", file=sys.stderr)
        return 2
    except (urllib.error.URLError, OSError) as e:
        print(f"flexloads: cannot reach {args.url}: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
