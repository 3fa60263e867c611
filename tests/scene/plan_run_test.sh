#!/usr/bin/env bash
# ctest (label unit): a plan is kept. `isph plan` picks, from the committed
# speed-accuracy chart, the cheapest configuration that met 3 mm of mean
# surface RMS against the physical flow on the gate; this runs exactly the
# command it prints, in a fresh directory, and checks that the run meets
# the target: the mean RMS of its surface at the chart's times (0.04, 0.10,
# 0.14 s) against the committed physical VOF reference is at most 3 mm.
# (The run is deterministic, so it should repeat the chart's own number;
# the bound is the target, not a tolerance fitted to it.) Its cost is
# printed, never asserted.
#   usage: plan_run_test.sh ISPH VOF_CASE SOURCE_DIR WORK_DIR
set -euo pipefail
isph=$1 vof_case=$2 root=$3 work=$4
target=0.003
rm -rf "$work" && mkdir -p "$work"
cd "$root"
plan=$("$isph" plan reproduce/scenes/gate.json --set accuracy.surface_rms=$target)
echo "$plan"
command=$(echo "$plan" | sed -n 's/^run it: isph run //p')
[ -n "$command" ] || { echo "plan_run_test: no 'run it:' line in the plan"; exit 1; }
# The plan's command, into the work directory (its overrides have no spaces).
# shellcheck disable=SC2086
"$isph" run $command --out "$work/run" --quiet
ref=$(ls -d verification/vof/reference/gate_physical_* | sort -t_ -k3 -g | head -1)
sum=0
for k in 1 2 3; do
  t=$(echo "0.04 0.1 0.14" | cut -d' ' -f$k)
  rms=$("$vof_case" compare "$work/run/surface_000$k.csv" "$ref/surface_t$t.csv")
  echo "t = $t s: RMS $rms m against $ref"
  sum=$(awk -v a="$sum" -v b="$rms" 'BEGIN { printf "%.12g", a + b }')
done
mean=$(awk -v s="$sum" 'BEGIN { printf "%.12g", s / 3 }')
echo "mean RMS $mean m, target $target m; wall time $(sed -n 's/.*"wall_time_s": \([0-9.e+-]*\).*/\1/p' "$work/run/run.json") s (reported, not asserted)"
awk -v m="$mean" -v t="$target" 'BEGIN { exit !(m <= t) }' || { echo "plan_run_test: the planned run misses its target"; exit 1; }
