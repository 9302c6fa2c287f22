#!/usr/bin/env bash
# Instructions per step of the no_std heading autopilot (glidefish-control), under callgrind:
# the firmware_loop example is run for two stream lengths and the difference of the total
# instruction counts is divided by the difference of the step counts, so that start-up
# (loading, reading and parsing the stream) cancels.
#
# usage: bench/firmware_callgrind.sh [N1 N2] [--law yaw|full]     (defaults 2000 and 22000, yaw)
# needs valgrind; builds the example in release (CARGO_TARGET_DIR is honoured).
set -euo pipefail
cd "$(dirname "$0")/.."
N1=2000
N2=22000
LAW=yaw
NS=()
while [ $# -gt 0 ]; do
    case "$1" in
        --law) LAW=${2:?--law needs yaw or full}; shift 2 ;;
        *) NS+=("$1"); shift ;;
    esac
done
if [ ${#NS[@]} -eq 2 ]; then N1=${NS[0]}; N2=${NS[1]}; elif [ ${#NS[@]} -ne 0 ]; then echo "usage: $0 [N1 N2] [--law yaw|full]" >&2; exit 2; fi
cargo build --release -q -p glidefish-control --example firmware_loop
BIN="${CARGO_TARGET_DIR:-target}/release/examples/firmware_loop"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
count() {
    valgrind --tool=callgrind --callgrind-out-file="$TMP/cg.$1" "$BIN" --steps "$1" --law "$LAW" >/dev/null 2>"$TMP/log.$1"
    # "summary: N" (or "totals: N") in the callgrind output: the total instructions (Ir)
    awk '/^(summary|totals):/ {print $2; exit}' "$TMP/cg.$1"
}
I1=$(count "$N1")
I2=$(count "$N2")
echo "law: $LAW"
echo "instructions: $I1 for $N1 steps, $I2 for $N2 steps"
awk -v a="$I1" -v b="$I2" -v n1="$N1" -v n2="$N2" 'BEGIN { printf "instructions per step: %.1f\n", (b - a) / (n2 - n1) }'
