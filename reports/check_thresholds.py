#!/usr/bin/python3
"""Evaluate the validation thresholds against the metrics.json of each case.

Every check names a case (an output folder), a metric (a path into metrics.json,
or into the file the check names with `file`, e.g. comparison.json; with [k] for
list entries, [-1] for the last, or the special forms listed below) and a limit. Prints a table, writes summary.json, exits 1 if any check fails or
cannot be evaluated. Standard library only (Python 3.11 tomllib).

A check may name `reference_gci`: a quantity of the mesh study whose GCI the
comparison carries (comparison.json: reference_uncertainty.scalars, from `dmhs
compare --reference-gci`); its relative GCI is reported beside the value (the
reference's own uncertainty on what the check measures). It does not change the
verdict; where the comparison has no such quantity the row says so.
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


def reference_gci(check, results):
    """{gci_fine, reliable} of the check's reference_gci quantity in its comparison file,
    or {note} where the comparison carries no mesh study or not that quantity; with
    "text", the one wording the console and the report show."""
    name = check["reference_gci"]
    try:
        j = json.loads((results / check["case"] / check.get("file", "comparison.json")).read_text())
    except (OSError, ValueError):
        return {"quantity": name, "note": "no comparison file", "text": "no comparison file"}
    q = ((j.get("reference_uncertainty") or {}).get("scalars") or {}).get(name)
    if q is None:
        note = "the comparison's mesh study has no such quantity"
        return {"quantity": name, "note": note, "text": note}
    reliable = bool(q.get("reliable"))
    formal = q.get("formal_order", 2.0)
    return {"quantity": name, "gci_fine": q["gci_fine"], "reliable": reliable, "formal_order": formal,
            "text": f"{q['gci_fine']:.3g}" + ("" if reliable else " (order not asymptotic)") +
            ("" if formal == 2.0 else f" (formal order {formal:.3g}: a corner singularity)")}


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
        if "reference_gci" in check:
            row["reference_gci"] = reference_gci(check, args.results)
        failed += not ok
        rows.append(row)
    args.summary.write_text(json.dumps({"level": args.level, "checks": rows, "failed": failed}, indent=2) + "\n")
    print(f"\n{'check':44s} {'value':>12s} {'limit':>14s}  result")
    for r in rows:
        limit = f"<= {r['max']:g}" if r.get("max") is not None else f">= {r['min']:g}"
        value = f"{r['value']:.4g}" if r["value"] is not None else "n/a"
        gci = r.get("reference_gci")
        note = "" if gci is None else f"  (reference GCI: {gci['text']})"
        print(f"{r['name']:44s} {value:>12s} {limit:>14s}  {'pass' if r['passed'] else 'FAIL ' + r.get('error', '')}"
              f"{note}")
    print(f"\n{len(rows) - failed} passed, {failed} failed")
    print(f"results: {args.results.resolve()}  (summary: {args.summary.resolve()})")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
