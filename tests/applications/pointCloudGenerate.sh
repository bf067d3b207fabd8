#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# pointCloudGenerate as a user runs it: good cases write 0/cloud.vtp and cloud.pvd; bad input exits
# non-zero with one "--> FATAL ERROR:" line naming the file, the line and the keyword; never a crash.
# Usage: pointCloudGenerate.sh BIN_DIR
set -u
bin="$1"
. "$(dirname "$0")/TestFunctions"

newCase() { # newCase NAME DICT_TEXT
    mkdir -p "$work/$1/system"
    printf '%s\n' "$2" > "$work/$1/system/pointCloudDict"
}

# expectFailure NAME PATTERN...: the run fails with exit code 1 (not a signal) and its message has every pattern.
expectFailure() {
    local name="$1"; shift
    "$bin/pointCloudGenerate" -case "$work/$name" > "$work/$name.out" 2>&1
    local rc=$?
    check "$name exits 1 (got $rc)" test "$rc" -eq 1
    check "$name prints FATAL ERROR" grep -q -- "--> FATAL ERROR" "$work/$name.out"
    local p
    for p in "$@"; do check "$name mentions '$p'" grep -q -- "$p" "$work/$name.out"; done
}

good='dimension 2;
spacing { h 0.02; }
fluid { type box; min (0 0); max (0.2 0.1); }
walls ( { name tank; shape { type box; min (0 0); max (0.4 0.3); } } );'
newCase good "$good"
"$bin/pointCloudGenerate" -case "$work/good" > "$work/good.out" 2>&1
check "good case exits 0" test $? -eq 0
check "good case writes 0/cloud.vtp" test -s "$work/good/0/cloud.vtp"
check "good case writes cloud.pvd listing 0/cloud.vtp" grep -q 'file="0/cloud.vtp"' "$work/good/cloud.pvd"
check "good case reports quality" grep -q "largest empty ball" "$work/good.out"
check "good case logs the defaults it used" grep -q "spacingRatio" "$work/good.out"
check "no temporary file is left" test -z "$(find "$work/good" -name '*.tmp.*')"

mkdir -p "$work/noDict/system"
expectFailure noDict "pointCloudDict"

newCase negativeH 'dimension 2;
spacing
{
    h -0.01;
}
fluid { type box; min (0 0); max (1 1); }'
expectFailure negativeH "pointCloudDict:4" "'h'"

newCase emptyFluid 'dimension 2;
spacing { h 0.05; }
fluid
{
    type intersection;
    shapes ( { type box; min (0 0); max (1 1); } { type box; min (2 2); max (3 3); } );
}'
expectFailure emptyFluid "pointCloudDict:3" "fluid"

newCase outsideWalls 'dimension 2;
spacing { h 0.05; }
fluid { type box; min (0 0); max (1 1.5); }
walls
(
    { name tank; shape { type box; min (0 0); max (1 1); } }
);'
expectFailure outsideWalls "pointCloudDict:6" "tank"

newCase badWallPoints 'dimension 2;
spacing { h 0.05; }
fluid { type box; min (0 0); max (0.5 0.5); }
walls
(
    { name tank; shape { type box; min (0 0); max (1 1); } wallPoints dry; }
);'
expectFailure badWallPoints "pointCloudDict:6" "wallPoints" "whole" "wetted"

newCase badDimension 'dimension 4;
spacing { h 0.05; }
fluid { type box; min (0 0); max (1 1); }'
expectFailure badDimension "pointCloudDict:1" "dimension"

newCase wrongVectorSize 'dimension 2;
spacing { h 0.05; }
fluid { type box; min (0 0 0); max (1 1); }'
expectFailure wrongVectorSize "pointCloudDict:3" "min"

newCase missingSemicolon 'dimension 2
spacing { h 0.05; }
fluid { type box; min (0 0); max (1 1); }'
expectFailure missingSemicolon "pointCloudDict"

"$bin/pointCloudGenerate" -printDict pointCloudDict > "$work/printDict.out" 2>&1
check "-printDict pointCloudDict exits 0" test $? -eq 0
check "-printDict documents spacingRatio and its default" grep -q "spacingRatio.*0.37" "$work/printDict.out"
"$bin/pointCloudGenerate" -printDict nonsense > "$work/printDict2.out" 2>&1
check "-printDict of an unknown name exits 1" test $? -eq 1
"$bin/pointCloudGenerate" -bogus > "$work/bogus.out" 2>&1
check "an unknown option exits 1" test $? -eq 1
"$bin/pointCloudGenerate" -help > "$work/help.out" 2>&1
check "-help exits 0 and lists -case" grep -q -- "-case" "$work/help.out"

summary
