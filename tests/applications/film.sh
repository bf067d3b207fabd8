#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Issue 26's film cases (tests/cases/film) with both methods at their default h (0.008: the layer is four points
# deep), seed 1: each run reaches its end, the representative masses are conserved, the volume budget closes,
# and the figures tests/cases/film/README.md gives hold with their margins (seeds 1-3 measured; the runs are
# chaotic, so the bounds cover the three seeds' spread).
# Usage: film.sh SOURCE_DIR BIN_DIR
set -u
src="$1"; export CONFLUX_BIN="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0; checks=0
below() { awk -v v="$1" -v l="$2" 'BEGIN { exit !(v + 0 <= l + 0) }'; }
fail() { echo "FAILED: $*"; failures=$((failures + 1)); }
field() { # field LINE NAME: the word after NAME in a line of tests/cases/film/run
    awk -v name="$2" '{ for (i = 1; i < NF; i++) if ($i == name) { print $(i + 1); exit } }' <<< "$1"
}
declare -A written front
for c in layer incline; do
    for m in standard corrected; do
        line=$("$src/tests/cases/film/run" "$c" "$m" "$work") || { fail "$c $m did not run: $line"; continue; }
        echo "$line"
        d="$work/${c}_${m}_hdefault_s1"
        written[$c.$m]=$(field "$line" written)
        front[$c.$m]=$(field "$line" front)
        checks=$((checks + 3))
        grep -q "^End at t" "$d/log.meshfreeFoam" || fail "$c $m did not reach its end time"
        # Σ m̂ of the paper's method against the start: a few ulps of round-off. Measured (conservation.dat's
        # massError, the largest of the run; two runs gave the same digits): seed 1 layer 1.66e-15, incline
        # 1.10e-15; seeds 2-3 1.10e-15 to 2.40e-15. Bound 1e-14: 4-9 times those.
        if [ "$m" = corrected ]; then
            massError=$(awk '!/^#/ { if ($8 > e) e = $8 } END { print e + 0 }' "$d/postProcessing/conservation/0/conservation.dat")
            echo "$c $m: largest massError $massError"
            below "$massError" 1e-14 || fail "$c $m: the representative masses changed by $massError"
        fi
        # The budget closes to the 9 digits its file has. Measured (the largest |V - V0 - terms| / V0 of the run):
        # seed 1 layer 4.2e-9 (standard) and 3.2e-9 (corrected), incline 4.6e-9 and 7.1e-9; seeds 2-3 2.2e-9 to
        # 7.0e-9. Bound 3e-8: 4-9 times seed 1's.
        closure=$(awk '!/^#/ { if (!v0) v0 = $2 - $3 - $4 - $5; r = ($2 - v0 - $3 - $4 - $5) / v0; if (r < 0) r = -r; if (r > e) e = r }
            END { print e + 0 }' "$d/postProcessing/budget/0/budget.dat")
        echo "$c $m: largest budget closure error $closure"
        below "$closure" 3e-8 || fail "$c $m: the volume budget does not close ($closure)"
    done
done
# The layer: the paper's method loses less than the standard one (seeds 1-3: 15-23 % against 32-41 % at the
# written times), and neither more than its seeds' worst with a margin.
checks=$((checks + 3))
awk -v c="${written[layer.corrected]:-1}" -v s="${written[layer.standard]:-0}" 'BEGIN { exit !(c < s) }' ||
    fail "layer: the corrected method's volume error ${written[layer.corrected]:-?} is not below the standard one's ${written[layer.standard]:-?}"
below "${written[layer.corrected]:-1}" 0.30 || fail "layer corrected: largest volume error ${written[layer.corrected]:-?} > 0.30"
below "${written[layer.standard]:-1}" 0.55 || fail "layer standard: largest volume error ${written[layer.standard]:-?} > 0.55"
# The fronts (Ritter's 2 sqrt(g H0) would put the layer's at 0.89 m; seeds 1-3: 0.25-0.33 m, the film's tip is
# eaten by the near-wall deletion, see the README): ahead of the start, and not beyond the tank.
checks=$((checks + 2))
for m in standard corrected; do
    awk -v x="${front[layer.$m]:-0}" 'BEGIN { exit !(x > 0.21 && x < 1) }' || fail "layer $m: front ${front[layer.$m]:-?} m not in (0.21, 1)"
done
# The incline: the film runs down (seeds 1-3: fronts 0.47-0.60 m from 0.1 m at 0.5 s).
checks=$((checks + 2))
for m in standard corrected; do
    awk -v x="${front[incline.$m]:-0}" 'BEGIN { exit !(x > 0.35 && x < 1) }' || fail "incline $m: front ${front[incline.$m]:-?} m not in (0.35, 1)"
done
echo "film: $((checks - failures)) of $checks checks passed"
[ "$failures" -eq 0 ]
