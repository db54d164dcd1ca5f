#!/usr/bin/env bash
# check_run_outputs.sh DMHS SCENE OUTDIR: a run writes every promised file, the .pvd
# lists readable .vtp snapshots, and metrics.json carries the run figures.
set -eu
dmhs=$1 scene=$2 out=$3
rm -rf "$out"
"$dmhs" run "$scene" --out "$out" --quiet
for f in scene.resolved.toml particles.pvd probes.csv metrics.json snapshots/particles_00000.vtp; do
  [[ -s "$out/$f" ]] || { echo "missing $f"; exit 1; }
done
n_pvd=$(grep -c '<DataSet' "$out/particles.pvd")
n_vtp=$(ls "$out"/snapshots/*.vtp | wc -l)
[[ $n_pvd -eq $n_vtp && $n_vtp -ge 2 ]] || { echo "pvd lists $n_pvd files, $n_vtp written"; exit 1; }
grep -q '"particle_steps_per_second"' "$out/metrics.json"
grep -q '"threads"' "$out/metrics.json"
head -c 200 "$out/snapshots/particles_00000.vtp" | grep -q 'PolyData'
# The resolved scene is itself a valid scene that resolves to the same numbers.
"$dmhs" check "$out/scene.resolved.toml" > "$out/check.txt"
grep -q "20 particles across" "$out/check.txt"
# dmhs groups takes U from the run (the largest |centreline velocity| of a channel
# run's probes.csv) and the rest from its resolved scene: Re = rho U Z / mu.
"$dmhs" groups --run "$out" --json > "$out/groups.json"
/usr/bin/python3 - "$out" <<'PY'
import csv, json, sys, tomllib
out = sys.argv[1]
g = json.load(open(f"{out}/groups.json"))
rows = list(csv.DictReader(open(f"{out}/probes.csv")))
u = max(abs(float(r["centreline_velocity_m_per_s"])) for r in rows)
s = tomllib.load(open(f"{out}/scene.resolved.toml", "rb"))
re = s["fluid"]["density"] * u * s["geometry"]["half_width"] / s["fluid"]["viscosity"]
assert abs(g["inputs"]["velocity_m_per_s"] / u - 1) < 1e-9, (g["inputs"], u)
assert abs(g["groups"]["reynolds"] / re - 1) < 1e-9, (g["groups"], re)
assert g["groups"]["n_r"] is None and g["leaflet"] is None
PY
# A second run into the same directory is refused without --overwrite (exit 1), accepted with it.
if "$dmhs" run "$scene" --out "$out" --quiet 2>/dev/null; then echo "re-run not refused"; exit 1; fi
"$dmhs" run "$scene" --out "$out" --quiet --overwrite
ls "$out"/.*.tmp >/dev/null 2>&1 && { echo "temporary files left"; exit 1; }
# --resume with another scene than the run's is refused before anything is touched
# (exit 1), naming the keys that differ; with the same scene it continues.
ck=$out/resume
"$dmhs" run "$scene" --out "$ck" --quiet --set run.checkpoint_interval=0.025
cp "$ck/scene.resolved.toml" "$out/resolved.before"
cp "$ck/metrics.json" "$out/metrics.before"
if err=$("$dmhs" run "$scene" --out "$ck" --quiet --resume --set run.checkpoint_interval=0.025 \
  --set run.end_time=0.1 2>&1); then echo "resume with another end time not refused"; exit 1; fi
grep -q "holds a run of another scene: run.end_time = 0.1 (the run's: 0.05" <<<"$err" || { echo "refusal does not name the key: $err"; exit 1; }
cmp -s "$ck/scene.resolved.toml" "$out/resolved.before" || { echo "refused resume changed scene.resolved.toml"; exit 1; }
cmp -s "$ck/metrics.json" "$out/metrics.before" || { echo "refused resume changed metrics.json"; exit 1; }
"$dmhs" run "$scene" --out "$ck" --quiet --resume --set run.checkpoint_interval=0.025
echo ok
