#!/usr/bin/env bash
# Runs a tutorial's Allrun on a fresh copy of the case, as a user would, and checks what it leaves.
# Usage: tutorials.sh SOURCE_DIR BIN_DIR CASE
set -u
src="$1"; export CONFLUX_BIN="$2"; case="$3"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/tutorials" "$work/etc"
cp -r "$src/tutorials/$case" "$work/tutorials/"
cp "$src/etc/RunFunctions" "$work/etc/"
cd "$work/tutorials/$case" || exit 1
./Allrun || { echo "FAILED: Allrun of $case"; cat log.* 2>/dev/null | tail -20; exit 1; }
failures=0
for f in 0/cloud.vtp cloud.pvd log.pointCloudGenerate; do
    [ -s "$f" ] || { echo "FAILED: $case left no $f"; failures=$((failures + 1)); }
done
./Allclean
[ -e 0 ] && { echo "FAILED: Allclean left 0/"; failures=$((failures + 1)); }
echo "$((3 + 1 - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
