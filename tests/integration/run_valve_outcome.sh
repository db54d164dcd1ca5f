#!/bin/bash
# run_valve_outcome.sh DMHS SCENE OUT CRITERION...: a flexible-valve scene over two
# cycles at the coarse level (25 across; the fluid then needs 2 mm plates, the
# membrane keeps the scene's mechanics), then the criteria checked on its
# leaflets.csv (check_valve_outcome.py). DMHS_OUTCOME_THREADS: OpenMP threads (2).
set -euo pipefail
dmhs=$1 scene=$2 out=$3
shift 3
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"
"$dmhs" run "$scene" --out "$out" --quiet --threads ${DMHS_OUTCOME_THREADS:-2} \
  --set resolution.particles_across=25 --set valve.leaflet_thickness=0.002 \
  --set run.end_time=2.0 --set output.snapshots=20
/usr/bin/python3 "$here/check_valve_outcome.py" "$out" "$@"
