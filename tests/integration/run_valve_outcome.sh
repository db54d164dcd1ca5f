#!/bin/bash
# run_valve_outcome.sh DMHS CASE SCENE OUT: the flexible valve CASE (soft,
# intermediate, hard) over two cycles at the coarse level (25 across; the fluid
# then needs 2 mm plates, the membrane keeps the scene's mechanics), then the
# paper's outcome checked on its leaflets.csv (check_valve_outcome.py).
set -euo pipefail
dmhs=$1 case=$2 scene=$3 out=$4
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"
"$dmhs" run "$scene" --out "$out" --quiet --threads 1 \
  --set resolution.particles_across=25 --set valve.leaflet_thickness=0.002 \
  --set run.end_time=2.0 --set output.snapshots=20
/usr/bin/python3 "$here/check_valve_outcome.py" "$case" "$out"
