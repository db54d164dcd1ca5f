#!/usr/bin/env bash
# check_stability_foam.sh DMHS MANIFEST OUT: the OpenFOAM map of
# tests/integration/scenes/stability_foam_tiny.toml: Co 1 accurate (with the log's
# largest Courant number near 1), Co 2 diverged with the log's cause; chart written.
set -euo pipefail
dmhs=$1 manifest=$2 out=$3
rm -rf "$out"
"$dmhs" stability "$manifest" --out "$out" > "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
cat "$out.log"
[[ -s "$out/report/map_foam.png" ]] || { echo "no chart"; exit 1; }
/usr/bin/python3 - "$out" <<'PY'
import json, sys
j = json.load(open(f"{sys.argv[1]}/stability.json"))
pts = {p["x"]: p for p in j["maps"][0]["points"]}
ok, bad = pts[1.0], pts[2.0]
assert j["maps"][0]["solver"] == "openfoam"
assert ok["outcome"] == "accurate" and 0 < ok["error"] <= 0.005 and 0.9 < ok["courant_max"] < 1.1, ok
assert bad["outcome"] == "failed" and bad["mode"] == "diverged" and bad["cause"] != "other", bad
PY
echo ok
