#!/usr/bin/env bash
# check_geometry_outputs.sh DMHS SCENE OUTDIR: `dmhs geometry` writes the boundary
# curves (JSON with the four valve curves, VTK polylines), the particle set-up (VTP,
# SVG) and setup.json; the JSON curves close the leaflet outlines and span one period.
set -eu
dmhs=$1 scene=$2 out=$3
rm -rf "$out"
"$dmhs" geometry "$scene" --out "$out" --set resolution.particles_across=50
for f in boundary_curves.json boundary_curves.vtp setup_particles.vtp setup.svg setup.json; do
  [[ -s "$out/$f" ]] || { echo "FAIL: $f missing or empty"; exit 1; }
done
/usr/bin/python3 - "$out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1] + "/boundary_curves.json"))
names = sorted(c["name"] for c in d["curves"])
assert names == ["lower_leaflet", "lower_wall", "upper_leaflet", "upper_wall"], names
L = d["length_m"]
for c in d["curves"]:
    xs = [p[0] for p in c["points"]]
    if c["name"].endswith("wall"):
        assert abs(min(xs)) < 1e-12 and abs(max(xs) - L) < 1e-12, (c["name"], min(xs), max(xs))
    else:
        assert c["closed"], c["name"]
s = json.load(open(sys.argv[1] + "/setup.json"))
assert s["particles"]["fluid"] > 1000 and s["particles"]["leaflet"] > 0, s
print("ok")
PY
grep -q "<circle" "$out/setup.svg" || { echo "FAIL: svg has no particles"; exit 1; }
