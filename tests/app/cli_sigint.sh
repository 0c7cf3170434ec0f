#!/bin/sh
# SIGINT writes a checkpoint and `run --restart` resumes from it (tests/app/CMakeLists.txt).
# The run is stopped after 3 s of wall time wherever it has got to, and the restart goes
# 2e-5 s beyond that stop, so the test holds for any speed of the machine and either
# integrator (a fixed end time did not: the multi-rate default case can pass it in 3 s).
#   sh tests/app/cli_sigint.sh EXE DIR
set -u
exe=$1
dir=$2
rm -rf "$dir"
"$exe" run --end-time 1e-2 --out "$dir" > "$dir.log" 2>&1 &
pid=$!
sleep 3
kill -INT $pid
wait $pid
status=$?
if [ $status -ne 2 ]; then echo "the run ended with status $status, not 2 (stopped by a signal)"; cat "$dir.log"; exit 1; fi
run=$(ls -d "$dir"/default-* | tail -n 1)
test -s "$run/checkpoint.bin" || { echo "no checkpoint in $run"; exit 1; }
grep -q interrupted "$run/manifest.json" || { echo "the manifest of $run does not say interrupted"; exit 1; }
t=$(sed -n 's/^stopped at t = \([^ ]*\) s by signal.*/\1/p' "$dir.log")
test -n "$t" || { echo "no stop time in the run's log"; cat "$dir.log"; exit 1; }
end=$(awk -v t="$t" 'BEGIN { printf "%.6g", t + 2e-5 }')
"$exe" run --restart "$run" --end-time "$end" || exit 1
grep -q completed "$run/manifest.json" || { echo "the resumed run did not complete"; exit 1; }
