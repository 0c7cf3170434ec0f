#!/usr/bin/env bash
# Continues a long run of a paper case as a branch with the three late-state options of the
# multi-rate integrator (docs/multirate.md): fine_step_fluid_hold = 10, sub_step_margin =
# 'scaled', fine_step_multiple_max = 20. The branch is a new run folder under OUT that starts
# from MEMBER's checkpoint, with MEMBER's time series as its history (docs/checkpoint.md
# "Branches"), and ends at its dynamic equilibrium (the member's &run stop_at_equilibrium) or
# at END_S.
#   bash bench/equilibrium/branch_with_late_options.sh BUILD MEMBER OUT [END_S]
# Used for docs/results.md: paper_u050 from 18.6 ms and paper_u075 (ensemble seed 2) from 13.0 ms.
set -euo pipefail
build=${1:?build dir}; member=${2:?run folder with a checkpoint}; out=${3:?output dir}; end_s=${4:-0.05}
mkdir -p "$out"
case_file="$out/$(basename "$member")_late_options.nml"
# the member's resolved case with the three keys added to &particles (the checkpoint of an
# older build has no line for them: run --from names them among the differences)
python3 - "$member/case_resolved.nml" "$case_file" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
for key in ("fine_step_fluid_hold", "fine_step_multiple_max"):
    text = re.sub(r"^\s*%s\s*=.*\n" % key, "", text, flags=re.M)
text = re.sub(r"^(\s*sub_step_margin\s*=\s*)'[a-z]+'", r"\1'scaled'", text, flags=re.M)
text = text.replace("&particles", "&particles\n  fine_step_fluid_hold = 10\n  fine_step_multiple_max = 20", 1)
open(sys.argv[2], "w").write(text)
PY
exec "$build/bin/asphaltene-floc" run "$case_file" --from "$member" --out "$out" --end-time "$end_s"
