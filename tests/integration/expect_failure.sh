#!/usr/bin/env bash
# expect_failure.sh EXPECTED_RC REGEX OUTDIR -- command...
# Runs the command; passes when it exits with EXPECTED_RC, its stderr matches REGEX,
# and (for scene errors, EXPECTED_RC = 1) OUTDIR was not created.
set -u
want_rc=$1 regex=$2 outdir=$3
shift 3
rm -rf "$outdir"
err=$("$@" 2>&1 >/dev/null)
rc=$?
echo "$err"
if [[ $rc -ne $want_rc ]]; then echo "FAIL: exit code $rc, expected $want_rc"; exit 1; fi
if ! grep -Eq -- "$regex" <<<"$err"; then echo "FAIL: stderr does not match /$regex/"; exit 1; fi
if [[ $want_rc -eq 1 && -e "$outdir" ]]; then echo "FAIL: $outdir was written for bad input"; exit 1; fi
if [[ $want_rc -eq 3 ]]; then
  [[ -f "$outdir/last_valid.vtp" ]] || { echo "FAIL: no last_valid.vtp"; exit 1; }
  [[ -f "$outdir/failure.txt" ]] || { echo "FAIL: no failure.txt"; exit 1; }
  if grep -qi "nan" "$outdir/probes.csv"; then echo "FAIL: NaN in probes.csv"; exit 1; fi
fi
if ls "$outdir"/.*.tmp "$outdir"/snapshots/.*.tmp >/dev/null 2>&1; then echo "FAIL: temporary files left"; exit 1; fi
echo "ok"
