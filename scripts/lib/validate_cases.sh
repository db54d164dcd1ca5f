# Case runners for scripts/validate (sourced; needs DMHS, out, resume, threads).
# On success each runner records the command it ran in CASE/.validate_done; with
# resume=1 a case whose .validate_done holds the same command is kept (a suite
# interrupted or run in pieces continues where it stopped). Comparisons are cheap
# and always redone.

case_is_done() {  # dir command-key
  wait_for_other_run "$1"
  [[ ${resume:-0} == 1 && -f $1/.validate_done && $(<"$1/.validate_done") == "$2" ]]
}

# A case another validate is running right now (CASE/.validate_running holds its
# process id) is waited for, not started twice into the same folder.
wait_for_other_run() {  # dir
  local pid
  [[ -f $1/.validate_running ]] || return 0
  pid=$(<"$1/.validate_running")
  if [[ $pid != "$$" ]] && kill -0 "$pid" 2>/dev/null; then
    echo "   ($1 is being run by process $pid: waiting)"
    while kill -0 "$pid" 2>/dev/null; do sleep 10; done
  fi
}

mark_running() { mkdir -p "$1" && echo "$$" >"$1/.validate_running"; }

mark_done() { printf '%s\n' "$2" >"$1/.validate_done"; }

run_case() {  # name scene [--set ...]: a particle run
  local name=$1 scene=$2
  shift 2
  local dir=$out/$name key="run reference_cases/$scene $*"
  if case_is_done "$dir" "$key"; then echo "== $name (kept: finished earlier)"; return 0; fi
  echo "== $name"
  local thread_opt=()
  [[ -n ${threads:-} ]] && thread_opt=(--threads "$threads")
  mark_running "$dir"
  if "$DMHS" run "reference_cases/$scene" --out "$dir" --overwrite --quiet "${thread_opt[@]}" "$@"; then
    mark_done "$dir" "$key"
  else
    echo "   (run failed: see $dir/failure.txt)"
  fi
}

foam_case() {  # name scene level end_time [--set K=V] [--initial-from CASE_NAME] [--until-steady T]: an OpenFOAM reference
  local name=$1 scene=$2 level=$3 end=$4
  shift 4
  local gen=() run=()
  while (($#)); do
    case "$1" in
      --set) gen+=(--set "$2"); shift 2 ;;
      --initial-from) gen+=(--initial-from "$out/$2"); shift 2 ;;
      --until-steady) run+=(--until-steady "$2"); shift 2 ;;
      *) echo "foam_case: unknown option $1" >&2; return 2 ;;
    esac
  done
  local dir=$out/$name key="foam $scene level $level end $end ${gen[*]} ${run[*]}"
  if case_is_done "$dir" "$key"; then echo "== $name (kept: finished earlier)"; return 0; fi
  echo "== $name (OpenFOAM level $level)"
  # (generate --overwrite empties the folder: the running mark is written after it)
  if "$DMHS" foam generate "reference_cases/$scene" --out "$dir" --level "$level" --end-time "$end" --overwrite \
    "${gen[@]}" >/dev/null && mark_running "$dir" && "$DMHS" foam run "$dir" "${run[@]}" >"$out/$name.log" 2>&1; then
    mark_done "$dir" "$key"
  else
    echo "   (OpenFOAM case failed: see $dir and $out/$name.log)"
  fi
}

last_snapshot() {  # case name: the path of its last snapshot (particles.pvd), or fails
  local pvd=$out/$1/particles.pvd file
  [[ -f $pvd ]] || return 1
  file=$(grep -o 'file="[^"]*"' "$pvd" | tail -1 | cut -d'"' -f2)
  [[ -n $file && -f $out/$1/$file ]] && echo "$out/$1/$file"
}

compare_case() {  # name particle_case foam_case [dmhs compare options ...]
  local name=$1 particles=$2 mesh=$3
  shift 3
  local dir=$out/$name
  echo "== $name"
  "$DMHS" compare --particles "$out/$particles" --mesh "$out/$mesh" --out "$dir" --overwrite "$@" ||
    echo "   (comparison failed)"
}
