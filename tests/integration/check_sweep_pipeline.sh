#!/usr/bin/env bash
# check_sweep_pipeline.sh DMHS MANIFEST SCENE OUT: the sweep of
# tests/integration/scenes/sweep_tiny.toml (both methods, two resolutions each),
# then sweep.json (a fit per method with the cell size falling by 2 between
# OpenFOAM's levels, a Pareto front), the chart page, and `dmhs check --target-error`
# on the family's scene: it names a mesh level for OpenFOAM, whose error falls with
# the cell size, and the cheapest method.
set -euo pipefail
dmhs=$1 manifest=$2 scene=$3 out=$4
rm -rf "$out"
"$dmhs" sweep "$manifest" --out "$out" --threads 2 > "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
cat "$out.log"
[[ -s "$out/report/sweep.html" && -s "$out/report/sweep_channel.png" ]] || { echo "missing report"; exit 1; }
/usr/bin/python3 - "$out" <<'PY'
import json, sys
j = json.load(open(f"{sys.argv[1]}/sweep.json"))
fits = {f["map"]: f for f in j["fits"]}
assert set(fits) == {"channel_dmhs", "channel_openfoam"}, fits.keys()
foam = fits["channel_openfoam"]
assert foam["error_vs_h"]["points"] == 2 and foam["observed_order"] > 0, foam
hs = foam["h_range_m"]
assert abs(hs[1] / hs[0] - 2) < 1e-9, hs
assert j["pareto_front"]["channel"], j["pareto_front"]
for m in j["maps"]:
    for p in m["points"]:
        assert p["outcome"] in ("accurate", "inaccurate") and p["wall_time_s"] > 0 and p["cost"] > 0, p
PY
mkdir -p "$out/validate"
echo '{"checks": [], "failed": 0, "level": "ci"}' > "$out/validate/summary.json"
/usr/bin/python3 "$(dirname "$0")/../../reports/make_report.py" --results "$out/validate" --sweep "$out"
grep -q "Speed against accuracy: both methods" "$out/validate/report/index.html" || { echo "no sweep section"; exit 1; }
check=$("$dmhs" check "$scene" --target-error 1e-4 --sweep "$out")
echo "$check" | tail -4
grep -Eq "openfoam +mesh level [0-9]+" <<<"$check" || { echo "no OpenFOAM choice"; exit 1; }
grep -q "cheapest:" <<<"$check" || { echo "no cheapest method"; exit 1; }
echo ok
