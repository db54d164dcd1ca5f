#!/usr/bin/env bash
# check_stability_pipeline.sh DMHS MANIFEST OUT: the two small maps of
# tests/integration/scenes/stability_tiny.toml, then the outputs: each point's
# outcome (from theory: the density-diffusion bound at 25 across, the added-mass
# limit of the explicit leaflet coupling, the scene check's lower limit of 10 across), the
# failure modes named by the guard, no NaN in any probe table, the report page with
# both charts embedded, the section of the validation report; a second call reuses every finished or failed run.
set -euo pipefail
dmhs=$1 manifest=$2 out=$3
rm -rf "$out"
args=(stability "$manifest" --out "$out" --threads 2)
"$dmhs" "${args[@]}" > "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
cat "$out.log"
[[ -s "$out/stability.json" && -s "$out/report/stability.html" && -s "$out/report/map_channel.png" ]] ||
  { echo "missing outputs"; exit 1; }
if grep -qi nan "$out"/runs/*/*/probes.csv; then echo "NaN in a probe table"; exit 1; fi
/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
j = json.load(open(f"{out}/stability.json"))
maps = {m["name"]: {(p["x"], p.get("y")): p for p in m["points"]} for m in j["maps"]}
ch, lf = maps["channel"], maps["leaflet"]
for x in (1.2, 1.3):
    p = ch[(x, 8)]
    assert p["outcome"] == "refused" and "particles_across" in p["detail"] and "allowed integers in [10," in p["detail"], p
ok, bad = ch[(1.2, 25)], ch[(1.3, 25)]
assert ok["outcome"] == "accurate" and 0 < ok["error"] <= 0.005, ok
assert bad["outcome"] == "failed" and bad["mode"] == "density blow-up" and bad["cause"] == "time step", bad
assert abs(bad["dt_over_limit"] - 1.3) < 1e-9 and bad["failed_at_s"] < 0.1, bad
for x in (150.0, 1000.0):
    assert lf[(x, 0.5)]["outcome"] == "accurate" and lf[(x, 0.5)]["error"] == 0, lf[(x, 0.5)]
    full = lf[(x, 1.0)]
    assert full["outcome"] == "accurate" and 0 < full["error"] <= 0.05, full
    p = lf[(x, 3.0)]
    assert p["outcome"] == "failed" and p["mode"] in ("leaflet blow-up", "density blow-up"), p
    assert p["cause"] == "added mass" or (p["cause"] == "time step" and "the added mass criterion" in p["detail"]), p
assert j["maps"][0]["failure_modes"] == {"density blow-up (time step)": 1}, j["maps"][0]["failure_modes"]
html = open(f"{out}/report/stability.html").read()
assert html.count("data:image/png;base64,") == 2 and "density blow-up" in html
PY
mkdir -p "$out/validate"
echo '{"checks": [], "failed": 0, "level": "ci"}' > "$out/validate/summary.json"
/usr/bin/python3 "$(dirname "$0")/../../reports/make_report.py" --results "$out/validate" --stability "$out"
grep -q "Stability maps: where each method fails" "$out/validate/report/index.html" || { echo "no stability section"; exit 1; }
[[ $(grep -o "data:image/png;base64," "$out/validate/report/index.html" | wc -l) -eq 2 ]] || { echo "charts missing"; exit 1; }
again=$("$dmhs" "${args[@]}" --no-report 2>&1)
[[ $(grep -c ", reused" <<<"$again") -eq 8 ]] || { echo "$again"; echo "finished runs not reused"; exit 1; }
echo ok
