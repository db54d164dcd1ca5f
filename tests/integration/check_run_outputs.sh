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
# A second run into the same directory is refused without --overwrite (exit 1), accepted with it.
if "$dmhs" run "$scene" --out "$out" --quiet 2>/dev/null; then echo "re-run not refused"; exit 1; fi
"$dmhs" run "$scene" --out "$out" --quiet --overwrite
ls "$out"/.*.tmp >/dev/null 2>&1 && { echo "temporary files left"; exit 1; }
echo ok
