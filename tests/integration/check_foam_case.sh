#!/bin/bash
# OpenFOAM case checks through the command line (label "foam"):
#   check_foam_case.sh exact      DMHS SCENE OUT   channel, matched, level 1: the exact solution of its drive
#                                                  (flux-controlled or constant g: Poiseuille; sinusoidal g:
#                                                  Womersley) within 0.5 % (check_foam_channel_exact.py)
#   check_foam_case.sh valve      DMHS SCENE OUT   valve, level 0: checkMesh passes, a short run ends ok, finite fields,
#                                                  probe series; level 1 started from its last state (--initial-from);
#                                                  a run continued until steady (--until-steady)
#   check_foam_case.sh paper      DMHS SCENE OUT   valve, level 0, inlet/outlet variant, 2 MPI processes: a short run ends ok,
#                                                  finite fields, a positive inlet-outlet pressure drop
#   check_foam_case.sh broken     DMHS SCENE OUT   a Courant limit far too high: reported as failed, with the cause
#   check_foam_case.sh levels     DMHS SCENE OUT   the meshes of levels 0-3 pass checkMesh, each about 4x the last
set -u
mode=$1 dmhs=$2 scene=$3 out=$4
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$out"
case $mode in
  exact)
    "$dmhs" foam generate "$scene" --out "$out" --level 1 || fail "generate"
    "$dmhs" foam run "$out" || fail "run"
    /usr/bin/python3 "$here/check_foam_channel_exact.py" "$out" 0.005 || fail "exact channel solution"
    ;;
  valve|paper)
    extra=()
    [ "$mode" = paper ] && extra=(--set 'foam.boundary="paper"')
    "$dmhs" foam generate "$scene" --out "$out" --level 0 --end-time 0.02 "${extra[@]}" || fail "generate"
    grep -q "Mesh OK." "$out/log.checkMesh" || fail "checkMesh"
    # The paper variant runs in parallel (decomposePar + mpirun -np 2 + reconstructPar).
    np=1
    [ "$mode" = paper ] && np=2
    "$dmhs" foam run "$out" --np $np || fail "run"
    grep -q '"status": "ok"' "$out/status.json" || fail "status"
    grep -q "\"processes\": $np" "$out/status.json" || fail "processes in status.json"
    /usr/bin/python3 - "$out" <<'PY' || fail "fields not finite"
import glob, sys
import numpy as np, vtk
from vtk.util.numpy_support import vtk_to_numpy
files = glob.glob(sys.argv[1] + "/VTK/*_*/internal.vtu")
assert len(files) >= 2, files
for f in files:
    r = vtk.vtkXMLUnstructuredGridReader(); r.SetFileName(f); r.Update()
    d = r.GetOutput().GetCellData()
    for name in ("U", "p"):
        a = vtk_to_numpy(d.GetArray(name))
        assert np.all(np.isfinite(a)), (f, name)
print(f"{len(files)} VTK time steps, U and p finite")
PY
    # The probe series in the particle run's columns.
    head -1 "$out/postProcessing/dmhs/probes.csv" | grep -q "upper_tip_u_m_per_s,upper_tip_v_m_per_s,upper_tip_p_pa" ||
      fail "probes.csv columns: $(head -1 "$out/postProcessing/dmhs/probes.csv")"
    if [ "$mode" = valve ]; then
      # A finer level started from this case's last state (mapFields): the mapped
      # chamber-centre velocity is the source's within the level-0 interpolation
      # error (a few per cent of a 0.3 m/s jet), not the scene's initial profile.
      "$dmhs" foam generate "$scene" --out "$out/mapped" --level 1 --end-time 0.001 --initial-from "$out" ||
        fail "generate --initial-from"
      grep -q '"initial_velocity": "mapped"' "$out/mapped/dmhs_case.json" || fail "mapped start not recorded"
      "$dmhs" foam run "$out/mapped" || fail "run mapped"
      /usr/bin/python3 - "$out" <<'PY' || fail "mapped state"
import sys
import numpy as np
src = np.genfromtxt(sys.argv[1] + "/postProcessing/dmhs/probes.csv", delimiter=",", names=True)
dst = np.genfromtxt(sys.argv[1] + "/mapped/postProcessing/dmhs/probes.csv", delimiter=",", names=True)
a, b = src["chamber_centre_u_m_per_s"][-1], dst["chamber_centre_u_m_per_s"][0]
print(f"chamber-centre u: source {a:.5f}, mapped {b:.5f} m/s")
sys.exit(0 if abs(b - a) <= 0.05 * abs(a) else 1)
PY
      # --until-steady continues the run (one averaging window at a time) until the
      # time average begins after the flow is statistically steady: 0.05 s steadiness
      # windows, a first run to 0.2 s whose 0.1 s average starts at 0.1 s.
      "$dmhs" foam generate "$scene" --out "$out/until" --level 0 --end-time 0.2 --set averaging.steady_window=0.05 \
        --set averaging.window=0.1 || fail "generate (until-steady)"
      "$dmhs" foam run "$out/until" --until-steady 2.0 || fail "run --until-steady"
      /usr/bin/python3 - "$out/until" <<'PY' || fail "until-steady"
import json, sys
import numpy as np
st = json.load(open(sys.argv[1] + "/status.json"))
info = json.load(open(sys.argv[1] + "/dmhs_case.json"))
print({k: st.get(k) for k in ("continuations", "first_steady_time_s", "averaged_after_steady", "warning")},
      "end", info["end_time_s"], "average from", info["average_start_s"])
pr = np.genfromtxt(sys.argv[1] + "/postProcessing/dmhs/probes.csv", delimiter=",", names=True)
ok = st["averaged_after_steady"] and st["continuations"] >= 1 and st["first_steady_time_s"] <= info["average_start_s"]
# the probe series runs on across the continuations to the new end, without repeats
ok = ok and abs(pr["time_s"][-1] - info["end_time_s"]) < 1e-6 and np.all(np.diff(pr["time_s"]) > 0)
sys.exit(0 if ok else 1)
PY
      # A source of another set-up is refused, and nothing is written.
      "$dmhs" foam generate "$scene" --out "$out/refused" --level 1 --initial-from "$out" --set 'foam.boundary="paper"' \
        2> "$out/refused.err" && fail "a paper case mapped from a matched one was accepted"
      grep -q "same scene and boundary set-up" "$out/refused.err" || fail "refusal: $(cat "$out/refused.err")"
      [ -e "$out/refused" ] && fail "refused case left a directory"
    fi
    if [ "$mode" = paper ]; then
      /usr/bin/python3 -c "import json,sys; d=json.load(open('$out/status.json'))['inlet_outlet_pressure_drop_pa']; print('inlet-outlet drop', d); sys.exit(0 if d['mean'] > 0 else 1)" || fail "pressure drop"
    fi
    ;;
  broken)
    "$dmhs" foam generate "$scene" --out "$out" --level 0 --end-time 0.5 --set foam.max_courant=5 || fail "generate"
    "$dmhs" foam run "$out"; rc=$?
    [ $rc -eq 3 ] || fail "exit status $rc, expected 3"
    [ -f "$out/FAILED" ] || fail "no FAILED marker"
    grep -Eq "Courant number .* above the limit|NaN|diverg" "$out/FAILED" || fail "cause not named: $(cat "$out/FAILED")"
    grep -q '"status": "failed"' "$out/status.json" || fail "status.json"
    echo "reported: $(cat "$out/FAILED")"
    ;;
  levels)
    prev=0
    for level in 0 1 2 3; do
      "$dmhs" foam generate "$scene" --out "$out/level$level" --level $level --end-time 0.001 || fail "generate level $level"
      grep -q "Mesh OK." "$out/level$level/log.checkMesh" || fail "checkMesh level $level"
      cells=$(/usr/bin/python3 -c "import json; print(json.load(open('$out/level$level/dmhs_case.json'))['cells'])")
      echo "level $level: $cells cells, checkMesh OK"
      if [ $prev -gt 0 ]; then
        # Halving every cell size quadruples the count in 2D (3.2-4.5 allows for the graded bands).
        /usr/bin/python3 -c "import sys; r=$cells/$prev; sys.exit(0 if 3.2 <= r <= 4.5 else 1)" || fail "level $level: $cells cells after $prev"
      fi
      prev=$cells
    done
    ;;
  *) fail "unknown mode $mode" ;;
esac
echo "ok: $mode"
