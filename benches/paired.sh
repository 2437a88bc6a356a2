#!/usr/bin/env bash
# Paired whole-process timings on a noisy machine: one warm-up run of each command, then
# A and B in turn N times; prints each pair's CPU (user + sys) and wall seconds and the
# median of the ratios A/B, which holds while the machine's speed drifts.
#
#   benches/paired.sh N "A COMMAND" "B COMMAND"
#
# Each command is split into words as the shell splits them; its output is discarded. A
# command may fail (a study that exits 3 is timed as well): time notes the status on a
# line of its own, above the times, so only its last line is read.
set -euo pipefail
n=$1; a=$2; b=$3
t="$(mktemp)"
trap 'rm -f "$t"' EXIT
run() { /usr/bin/time -f '%U %S %e' -o "$t" $1 >/dev/null 2>&1 || true; tail -n 1 "$t" | awk '{printf "%.3f %.3f\n", $1 + $2, $3}'; }
run "$a" >/dev/null; run "$b" >/dev/null
cpu=(); wall=()
for ((k = 1; k <= n; k++)); do
  read -r ca wa < <(run "$a"); read -r cb wb < <(run "$b")
  echo "pair $k: A cpu $ca s wall $wa s, B cpu $cb s wall $wb s"
  cpu+=("$(awk -v x="$ca" -v y="$cb" 'BEGIN { printf "%.4f", x / y }')")
  wall+=("$(awk -v x="$wa" -v y="$wb" 'BEGIN { printf "%.4f", x / y }')")
done
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
echo "A/B cpu median $(median "${cpu[@]}") (min $(printf '%s\n' "${cpu[@]}" | sort -g | head -1), max $(printf '%s\n' "${cpu[@]}" | sort -g | tail -1))"
echo "A/B wall median $(median "${wall[@]}")"
