#!/usr/bin/env bash
# check_similarity_pipeline.sh DMHS SET_DIR OUT: two scenes of the similarity set
# (different N_R groups) for 0.04 s at the coarse level, then the outputs: the
# runs, similarity.json (members, distance matrix, verdict), motion.csv, and the
# report with its four figures embedded, the section of the validation report
# (reports/make_report.py --similarity); a second call reuses the finished runs.
set -euo pipefail
dmhs=$1 set_dir=$2 out=$3
rm -rf "$out"
args=(similarity "$set_dir" --out "$out" --only soft_base,hard_base --startup-cycles 0 --cycles 0.04 --threads 2)
"$dmhs" "${args[@]}" > "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
cat "$out.log"
for f in similarity.json motion.csv report/similarity.html report/collapse_tip.png report/collapse_opening.png \
         report/distance.png report/distance_vs_nr.png runs/soft_base/leaflets.csv runs/hard_base/metrics.json; do
  [[ -s "$out/$f" ]] || { echo "missing $f"; exit 1; }
done
/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
j = json.load(open(f"{out}/similarity.json"))
assert [m["name"] for m in j["members"]] == ["soft_base", "hard_base"], j["members"]
assert all(m["status"] == "ok" for m in j["members"])
d = j["distance"]["tip_rms_over_L"]
assert d[0][0] == 0 and d[0][1] == d[1][0] and d[0][1] > 0, d
assert j["verdict"] in ("supported", "partly supported", "not supported", "undetermined")
assert j["findings"], j
rows = open(f"{out}/motion.csv").read().splitlines()
assert len(rows) == 1 + 2 * (round(0.04 * 200) + 1), len(rows)
html = open(f"{out}/report/similarity.html").read()
assert html.count("data:image/png;base64,") == 4 and "Verdict" in html
PY
mkdir -p "$out/validate"
echo '{"checks": [], "failed": 0, "level": "ci"}' > "$out/validate/summary.json"
/usr/bin/python3 "$(dirname "$0")/../../reports/make_report.py" --results "$out/validate" --similarity "$out"
grep -q "N_R similarity study (level coarse)" "$out/validate/report/index.html" || { echo "no similarity section"; exit 1; }
again=$("$dmhs" "${args[@]}" 2>&1)
[[ $(grep -c "reusing the finished run" <<<"$again") -eq 2 ]] || { echo "$again"; echo "finished runs not reused"; exit 1; }
echo ok
