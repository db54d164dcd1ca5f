#!/usr/bin/env bash
# check_validation_ci.sh DMHS OUT: the validation chain end to end on the coarse `ci`
# suite (scripts/validate --level ci): the particle run, the OpenFOAM case, the
# comparison, every threshold evaluated, the report written; then bad comparisons
# refused with a reason, exit 1 and no output.
set -u
dmhs=$1 out=$2
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$out"
"$root/scripts/validate" --level ci --out "$out" --dmhs "$dmhs" || fail "scripts/validate --level ci exited $?"
for f in summary.json report/index.html compare_valve_ci/comparison.json compare_valve_ci/comparison.vtu \
  report/compare_valve_ci/velocity.png report/compare_valve_ci/shear_stress.png report/compare_valve_ci/profiles.png; do
  [[ -s $out/$f ]] || fail "$f missing"
done
/usr/bin/python3 - "$out" <<'PY' || exit 1
import json, math, sys, pathlib
out = pathlib.Path(sys.argv[1])
s = json.loads((out / "summary.json").read_text())
ci = [c for c in s["checks"]]
assert len(ci) >= 5, f"only {len(ci)} checks evaluated"
for c in ci:
    assert c["value"] is not None and math.isfinite(c["value"]), f"check {c['name']} not evaluated: {c.get('error')}"
    assert c["passed"], f"check {c['name']} failed: {c['value']}"
j = json.loads((out / "compare_valve_ci" / "comparison.json").read_text())
for region in ("fluid", "chamber", "near_leaflet", "channel", "station_upstream", "station_leaflet_tip",
               "station_chamber_centre", "station_downstream"):
    assert region in j["errors"], f"region {region} missing"
    assert j["errors"][region]["velocity_magnitude"]["points"] > 0, f"region {region} empty"
for f in ("poiseuille_shape", "smooth_2d"):
    for m in ("shepard", "mls"):
        assert j["interpolation_error"][f][m]["rel_l2"] >= 0
for patch in ("walls", "leaflets"):
    w = j["wall_shear_stress"][patch]
    assert w["faces"] > 0 and w["faces_covered"] == w["faces"], f"{patch}: faces not covered"
    for side in ("upper", "lower"):
        assert w[side]["filtered"]["peak_distance_m"] >= 0
assert set(j["vortex_centres"]) == {"upper", "lower"}
html = (out / "report" / "index.html").read_text()
assert "checks passed" in html and "data:image/png;base64" in html and "Interpolation error alone" in html
assert "Wall shear stress on the walls and leaflets" in html
# The corner analysis (reports/wall_shear_corner.py): each leaflet's peak sits on the
# square corner of its root face, a 270-degree fluid angle with the Stokes exponent
# -0.4555 (the fit needs finer faces than level 0's).
assert "Wall shear stress next to the leaflet corner" in html and "Not analysed" not in html
c = json.loads((out / "report" / "compare_valve_ci" / "wall_shear_corner.json").read_text())
for side in ("upper", "lower"):
    r = c["sides"][side]
    assert r and abs(r["fluid_angle_deg"] - 270) < 1 and abs(r["theory"]["shear_exponent"] + 0.4555) < 1e-4, r
    assert r["bands"], f"{side}: no bands"
print(f"ok: {len(ci)} checks evaluated and passed; report {len(html)} bytes")
PY
# Phase matching: the samples at phase 1/2 of 0.2 s cycles in [0, 0.2] s are those at 0.1 s.
"$dmhs" compare --particles "$out/valve_ci" --mesh "$out/foam_valve_ci" --out "$out/phase" --window 0 0.2 \
  --phase 0.5 0.2 >/dev/null || fail "phase comparison failed"
/usr/bin/python3 -c "
import json, sys
j = json.load(open(sys.argv[1]))
assert j['mode'] == 'phase' and j['particle_sample_times_s'] == [0.1], j['particle_sample_times_s']
assert len(j['mesh_sample_times_s']) == 1 and abs(j['mesh_sample_times_s'][0] - 0.1) < 1e-6
" "$out/phase/comparison.json" || fail "phase selection"
# A time with no sample near it, and a window with none in it: refused, nothing written.
"$here/expect_failure.sh" 1 "nearest (mesh|particle) sample is at" "$out/bad_time" \
  "$dmhs" compare --particles "$out/valve_ci" --mesh "$out/foam_valve_ci" --out "$out/bad_time" --time 0.17 ||
  fail "a time between samples was not refused"
"$here/expect_failure.sh" 1 "no mesh sample in it" "$out/bad_window" \
  "$dmhs" compare --particles "$out/valve_ci" --mesh "$out/foam_valve_ci" --out "$out/bad_window" --window 5 6 ||
  fail "an empty window was not refused"
"$here/expect_failure.sh" 1 "scene.resolved.toml: no such file" "$out/bad_run" \
  "$dmhs" compare --particles "$out/foam_valve_ci" --mesh "$out/foam_valve_ci" --out "$out/bad_run" --time 0.1 ||
  fail "a mesh case given as the particle run was not refused"
echo "ok"
