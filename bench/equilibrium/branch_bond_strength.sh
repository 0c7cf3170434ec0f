#!/usr/bin/env bash
# Sensitivity of a late state to the bond strength (issue 11): a branch of MEMBER (a run folder
# with a checkpoint, e.g. a long run of bench/equilibrium/paper_to_equilibrium.sh) with its own
# case and &fragmentation bond_strength_N multiplied by FACTOR, to END_S or its dynamic
# equilibrium (&run stop_at_equilibrium). The branch's time series, PSDs and floc events start
# with the member's history (docs/checkpoint.md "Branches").
#   bash bench/equilibrium/branch_bond_strength.sh BUILD MEMBER OUT FACTOR [END_S]
set -euo pipefail
build=${1:?build dir}; member=${2:?run folder with a checkpoint}; out=${3:?output dir}
factor=${4:?factor on bond_strength_N}; end_s=${5:-0.05}
mkdir -p "$out"
case_file="$out/$(basename "$member")_bond_x${factor}.nml"
python3 - "$member/case_resolved.nml" "$case_file" "$factor" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
m = re.search(r"^(\s*bond_strength_N\s*=\s*)([0-9.eE+-]+)", text, flags=re.M)
if not m:
    sys.exit(sys.argv[1] + ": no &fragmentation bond_strength_N to scale")
value = float(m.group(2)) * float(sys.argv[3])
text = text[:m.start(2)] + repr(value) + text[m.end(2):]
open(sys.argv[2], "w").write(text)
print(f"bond_strength_N = {value!r} N ({sys.argv[3]} x {m.group(2)})")
PY
exec "$build/bin/asphaltene-floc" run "$case_file" --from "$member" --out "$out" --end-time "$end_s"
