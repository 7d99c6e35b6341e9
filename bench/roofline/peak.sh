#!/bin/bash
# The machine's side of the roofline in docs/performance.md: builds peak.c with the machine's
# gcc for its own instruction set and prints one core's FMA rate (256-bit and scalar), its rate
# of independent square roots and divisions, and its read bandwidth from L1, L2, L3 and memory,
# as `key=value` lines.
# usage: bench/roofline/peak.sh         (about 30 s; run it on an otherwise idle machine)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
grep -m1 "model name" /proc/cpuinfo | sed 's/.*: /cpu=/; s/ /_/g'
gcc -O2 -march=native -fno-math-errno -Wall -o "$work/peak" "$here/peak.c" -lm
"$work/peak"
