#!/usr/bin/python3
"""Evaluate the validation thresholds against the metrics.json of each case.

Every check names a case (an output folder), a metric (a path into metrics.json,
or into the file the check names with `file`, e.g. comparison.json; with [k] for
list entries, [-1] for the last, or the special forms listed below) and a limit. Prints a table, writes summary.json, exits 1 if any check fails or
cannot be evaluated. Standard library only (Python 3.11 tomllib).
"""
import argparse
import json
import math
import pathlib
import re
import sys
import tomllib


def lookup(metrics, path):
    """Follow a path like reference.profiles[-1].rel_l2; max(...) / order(a,b) forms handled by caller."""
    node = metrics
    for part in re.findall(r"[^.\[\]]+|\[-?\d+\]", path):
        if part.startswith("["):
            node = node[int(part[1:-1])]
        else:
            node = node[part]
    return node


def evaluate(check, results):
    metric = check["metric"]
    m = re.fullmatch(r"order\((\w+),(\w+),(.+)\)", metric)
    if m:  # observed convergence order between two cases, h halving
        a, b, path = m.groups()
        ea = lookup(json.loads((results / a / "metrics.json").read_text()), path)
        eb = lookup(json.loads((results / b / "metrics.json").read_text()), path)
        return math.log2(ea / eb)
    m = re.fullmatch(r"max_abs\((.+)\[\*\]\.(\w+)\)", metric)
    name = check.get("file", "metrics.json")
    metrics = json.loads((results / check["case"] / name).read_text())
    if name == "metrics.json" and metrics.get("status") != "ok":
        raise RuntimeError(f"run status {metrics.get('status')}: {metrics.get('failure', {}).get('what', '')}")
    if m:
        return max(abs(e[m.group(2)]) for e in lookup(metrics, m.group(1)))
    return abs(lookup(metrics, metric)) if check.get("absolute", True) else lookup(metrics, metric)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--results", required=True, type=pathlib.Path)
    ap.add_argument("--thresholds", required=True, type=pathlib.Path)
    ap.add_argument("--level", default="default")
    ap.add_argument("--summary", required=True, type=pathlib.Path)
    args = ap.parse_args()
    spec = tomllib.loads(args.thresholds.read_text())
    rows, failed = [], 0
    for check in spec["check"]:
        if args.level not in check.get("levels", ["default", "full"]):
            continue
        row = {k: check.get(k) for k in ("name", "case", "file", "metric", "max", "min", "source")}
        try:
            value = evaluate(check, args.results)
            ok = ("max" not in check or value <= check["max"]) and ("min" not in check or value >= check["min"])
            row.update(value=value, passed=ok)
        except Exception as e:  # a missing or failed case is a failed check
            row.update(value=None, passed=False, error=str(e))
            ok = False
        failed += not ok
        rows.append(row)
    args.summary.write_text(json.dumps({"level": args.level, "checks": rows, "failed": failed}, indent=2) + "\n")
    print(f"\n{'check':44s} {'value':>12s} {'limit':>14s}  result")
    for r in rows:
        limit = f"<= {r['max']:g}" if r.get("max") is not None else f">= {r['min']:g}"
        value = f"{r['value']:.4g}" if r["value"] is not None else "n/a"
        print(f"{r['name']:44s} {value:>12s} {limit:>14s}  {'pass' if r['passed'] else 'FAIL ' + r.get('error', '')}")
    print(f"\n{len(rows) - failed} passed, {failed} failed")
    print(f"results: {args.results.resolve()}  (summary: {args.summary.resolve()})")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
