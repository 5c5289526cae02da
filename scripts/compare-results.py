#!/usr/bin/env python3
"""Compares two result sets field by field: JSON documents (every number, string, key and list
length) and CSV tables (every cell), or two directories of them (matched by relative path).

Prints the largest relative difference |a - b| / max(|a|, |b|) over all numbers, where it
occurs, and every structural difference. Fields that measure the machine rather than the
physics (wall times; see IGNORED) are skipped. Exit status 0 when the sets agree within
--tolerance (default 0: bit-identical), 1 otherwise.

    python3 scripts/compare-results.py BEFORE AFTER [--tolerance 1e-12] [--ignore KEY ...]

Standard library only.
"""

import argparse
import csv
import json
import math
import os
import sys

# Keys whose values are timings of the run, not results.
IGNORED = {"wall_time_s"}


class Comparison:
    def __init__(self, ignored):
        self.ignored = ignored
        self.numbers = 0
        self.worst = 0.0
        self.worst_at = None
        self.problems = []

    def number(self, a, b, path):
        self.numbers += 1
        if a == b or (math.isnan(a) and math.isnan(b)):
            return
        if math.isinf(a) or math.isinf(b) or math.isnan(a) or math.isnan(b):
            rel = math.inf
        else:
            rel = abs(a - b) / max(abs(a), abs(b))
        if rel > self.worst:
            self.worst, self.worst_at = rel, f"{path}: {a!r} vs {b!r}"

    def value(self, a, b, path):
        if isinstance(a, bool) or isinstance(b, bool):
            if a is not b:
                self.problems.append(f"{path}: {a!r} vs {b!r}")
        elif isinstance(a, (int, float)) and isinstance(b, (int, float)):
            self.number(float(a), float(b), path)
        elif isinstance(a, dict) and isinstance(b, dict):
            for k in sorted(set(a) | set(b)):
                if k in self.ignored:
                    continue
                if k not in a or k not in b:
                    side = "after" if k not in a else "before"
                    self.problems.append(f"{path}.{k}: only {side}")
                    continue
                self.value(a[k], b[k], f"{path}.{k}")
        elif isinstance(a, list) and isinstance(b, list):
            if len(a) != len(b):
                self.problems.append(f"{path}: length {len(a)} vs {len(b)}")
            for i, (x, y) in enumerate(zip(a, b)):
                self.value(x, y, f"{path}[{i}]")
        elif a != b:
            self.problems.append(f"{path}: {a!r} vs {b!r}")

    def cell(self, a, b, path):
        try:
            x, y = float(a), float(b)
        except ValueError:
            if a != b:
                self.problems.append(f"{path}: {a!r} vs {b!r}")
            return
        self.number(x, y, path)

    def table(self, a, b, path):
        if len(a) != len(b):
            self.problems.append(f"{path}: {len(a)} vs {len(b)} rows")
        for i, (ra, rb) in enumerate(zip(a, b)):
            if len(ra) != len(rb):
                self.problems.append(f"{path} row {i}: {len(ra)} vs {len(rb)} cells")
            for j, (x, y) in enumerate(zip(ra, rb)):
                self.cell(x, y, f"{path} row {i} column {j}")


def read(path):
    if path.endswith(".csv"):
        with open(path, newline="") as f:
            return "csv", list(csv.reader(f))
    with open(path) as f:
        return "json", json.load(f)


def files(root):
    if os.path.isfile(root):
        return {"": root}
    out = {}
    for d, _, names in os.walk(root):
        for n in names:
            if n.endswith((".json", ".csv")):
                p = os.path.join(d, n)
                out[os.path.relpath(p, root)] = p
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("--tolerance", type=float, default=0.0)
    ap.add_argument("--ignore", nargs="*", default=[], help="further keys to skip")
    args = ap.parse_args()
    c = Comparison(IGNORED | set(args.ignore))
    before, after = files(args.before), files(args.after)
    for name in sorted(set(before) | set(after)):
        if name not in before or name not in after:
            c.problems.append(f"{name}: only {'before' if name in before else 'after'}")
            continue
        (kind, a), (_, b) = read(before[name]), read(after[name])
        label = name or os.path.basename(args.before)
        if kind == "csv":
            c.table(a, b, label)
        else:
            c.value(a, b, label)
    print(f"files: {len(set(before) & set(after))}, numbers compared: {c.numbers}")
    print(f"max relative difference: {c.worst:.3e}" + (f" at {c.worst_at}" if c.worst_at else ""))
    for p in c.problems[:50]:
        print("difference:", p)
    if len(c.problems) > 50:
        print(f"… and {len(c.problems) - 50} more differences")
    ok = not c.problems and c.worst <= args.tolerance
    print("agree" if ok else "DIFFER")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
