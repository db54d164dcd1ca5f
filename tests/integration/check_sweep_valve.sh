#!/usr/bin/env bash
# check_sweep_valve.sh DMHS MANIFEST OUT: the sweep of
# tests/integration/scenes/sweep_valve_tiny.toml, whose errors are measured against
# a mesh level (accuracy "mesh"): the particle run through the comparator, mesh level
# 0 through the mesh-on-mesh transfer, level 1 the reference. Bounds (|u| relative
# L2 over 0.05-0.1 s from the developed start): the particles differ from mesh level
# 2 by 1.2 % and from level 0 by 5.4 % over 0.1-0.2 s (thresholds.toml, ci checks),
# so level 0's own error is at most 6.6 % and level 1's, at second order, a quarter
# of it: particles against level 1 at most 1.2 + 1.7 % (< the map's 5 %), level 0
# against level 1 at most 6.6 + 1.7 % (< 10 %). A chain that matches wrong times or
# mis-registers the meshes gives tens of per cent.
set -euo pipefail
dmhs=$1 manifest=$2 out=$3
rm -rf "$out"
"$dmhs" sweep "$manifest" --out "$out" --threads 2 > "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
cat "$out.log"
[[ -s "$out/report/sweep.html" ]] || { echo "missing report"; exit 1; }
[[ -s "$out/runs/valve_dmhs/particles_across-50/comparison/comparison.json" ]] || { echo "no comparison"; exit 1; }
/usr/bin/python3 - "$out" <<'PY'
import json, sys
j = json.load(open(f"{sys.argv[1]}/sweep.json"))
pts = {(m["name"], p["name"]): p for m in j["maps"] for p in m["points"]}
d = pts[("valve_dmhs", "particles_across-50")]
assert d["outcome"] == "accurate" and 0 < d["error"] <= 0.05, d
l0 = pts[("valve_openfoam", "level-0")]
assert l0["outcome"] in ("accurate", "inaccurate") and 0 < l0["error"] < 0.10, l0
l1 = pts[("valve_openfoam", "level-1")]
assert l1["outcome"] == "unmeasured" and "reference case" in l1["detail"] and "error" not in l1, l1
assert j["pareto_front"]["valve"], j["pareto_front"]
print(f"valve: dmhs 50 across {d['error']:.4f}, OpenFOAM level 0 {l0['error']:.4f} against level 1")
PY
echo ok
