#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# volumeCheck as a user runs it, on a tiny still-water run (the hydrostatic tutorial, coarse, two writes):
# every option, the exit code of -tolerance (0 within, 2 beyond), agreement with the run's conservation
# monitor, and bad input (exit 1, one "--> FATAL ERROR:" line naming what was expected).
# Usage: volumeCheck.sh SOURCE_DIR BIN_DIR
set -u
src="$1"; bin="$2"
app=volumeCheck
. "$(dirname "$0")/TestFunctions"
dat() { echo "$work/$case/postProcessing/volumeCheck/volumes.dat"; }

case=still
cp -r "$src/tutorials/hydrostatic" "$work/$case"
sed -i 's/h 0.02;/h 0.04;/' "$work/$case/system/pointCloudDict"
sed -i 's/^endTime .*/endTime 0.02;/; s/^writeInterval .*/writeInterval 0.01;/' "$work/$case/system/controlDict"
"$bin/pointCloudGenerate" -case "$work/$case" -noReport > "$work/generate.out" 2>&1 &&
    "$bin/meshfreeFoam" -case "$work/$case" > "$work/run.out" 2>&1
check "the fixture runs (pointCloudGenerate, meshfreeFoam)" test $? -eq 0

# Default: every time, every definition.
run all
check "all times exits 0 (got $rc)" test "$rc" -eq 0
check "writes volumes.dat with a named header" grep -q "^# time nPoints volumeExpected delaunayDual delaunayDualError" "$(dat)"
check "volumes.dat has a row per written time (0 0.01 0.02)" test "$(rows)" -eq 3
check "the header says where volumeExpected comes from" grep -q "^# volumeExpected = .*uniform/time" "$(dat)"
check "prints the table" grep -q "delaunayDualError" "$work/all.out"
check "no temporary file is left" test -z "$(find "$work/$case/postProcessing" -name '*.tmp.*')"
check "time 0 (no uniform/time): the expected volume is the initial Delaunay volume" awk -v e="$(column delaunayDualError 0)" 'BEGIN { exit !(e < 1e-12) }'
check "the tank is filled to 0.3 m: V close to 0.5 x 0.3" close "$(column delaunayDual 0.02)" 0.15 0.01
# The run's monitor and volumeCheck must agree: same expected volume, same delaunayDual error at 0.02.
monitor="$work/$case/postProcessing/conservation/0/conservation.dat"
check "volumeExpected agrees with the conservation monitor" \
    close "$(column volumeExpected 0.02)" "$(awk '!/^#/ && $1 == 0.02 { print $4 }' "$monitor")" 1e-9
check "the delaunayDual volume agrees with the monitor's" \
    close "$(column delaunayDual 0.02)" "$(awk '!/^#/ && $1 == 0.02 { print $3 }' "$monitor")" 1e-9

run latest -latestTime
check "-latestTime exits 0" test "$rc" -eq 0
check "-latestTime writes one row, t = 0.02" test "$(rows)" -eq 1 -a -n "$(column time 0.02)"
run oneTime -time 0.01
check "-time 0.01 writes one row, t = 0.01" test "$(rows)" -eq 1 -a -n "$(column time 0.01)"
run twoTimes -time 0,0.02
check "-time 0,0.02 writes two rows" test "$(rows)" -eq 2

run definition -definition delaunayDual
check "-definition delaunayDual exits 0" test "$rc" -eq 0
check "-definition: only that definition's columns" test "$(head -1 "$(dat)")" = "# time nPoints volumeExpected delaunayDual delaunayDualError"

# -tolerance: the still water keeps its volume to far better than 1 %; an expected volume 10 % too large
# (conservation volumeExpected in controlDict, which volumeCheck takes as the run does) fails it.
run within -tolerance 0.01
check "-tolerance 0.01 within: exits 0 (got $rc)" test "$rc" -eq 0
check "-tolerance within says so" grep -q "within the tolerance" "$work/within.out"
v=$(column delaunayDual 0.01)
case=offExpected
cp -r "$work/still" "$work/$case"
expected=$(awk -v v="$v" 'BEGIN { printf "%.9g", 1.1 * v }')
sed -i "/^functions\$/,/^{\$/ s/^{\$/{\n    conservation { type conservation; volumeExpected $expected; }/" "$work/$case/system/controlDict"
run beyond -tolerance 0.01
check "-tolerance 0.01 beyond: exits 2 (got $rc)" test "$rc" -eq 2
check "-tolerance beyond names the times" grep -q "exceeds the tolerance 0.01 at time 0" "$work/beyond.out"
check "volumeExpected from controlDict's conservation entry" grep -q "^# volumeExpected = volumeExpected of .*controlDict" "$(dat)"
check "the error is 1/11 against the controlDict volume" close "$(column delaunayDualError 0.01)" 0.0909090909 1e-6
run beyondOther -tolerance 0.5
check "-tolerance 0.5 passes the same case (exit 0, got $rc)" test "$rc" -eq 0
case=still

# -restHeight: still water 0.3 m deep in a tank 0.5 m wide: the level is the surface, the volume 0.15 m².
run rest -restHeight -latestTime
check "-restHeight exits 0 (got $rc)" test "$rc" -eq 0
check "-restHeight: rest height 0.3 m" close "$(column restHeight 0.02)" 0.3 0.01
check "-restHeight: rest volume 0.15 m^2" close "$(column restVolume 0.02)" 0.15 0.01
check "-restHeight: a flat surface has a small spread" awk -v s="$(column restSpread 0.02)" 'BEGIN { exit !(s < 0.005) }'
check "-restHeight documents the tank width" grep -q "restHeight x 0.5" "$(dat)"

# -plot: a PNG (gnuplot is a dependency, etc/debian-packages).
run plot -plot
check "-plot exits 0 (got $rc)" test "$rc" -eq 0
check "-plot writes a PNG" bash -c "head -c 4 '$work/$case/postProcessing/volumeCheck/volumes.png' | grep -q PNG"

"$bin/volumeCheck" -help > "$work/help.out" 2>&1
check "-help lists -definition, -tolerance, -restHeight, -plot, -time, -latestTime" \
    bash -c "grep -q -- -definition '$work/help.out' && grep -q -- -tolerance '$work/help.out' && grep -q -- -restHeight '$work/help.out' && grep -q -- -plot '$work/help.out' && grep -q -- '-time LIST' '$work/help.out' && grep -q -- -latestTime '$work/help.out'"
"$bin/volumeCheck" -printDict volume > "$work/print.out" 2>&1
check "-printDict volume lists delaunayDual" grep -q delaunayDual "$work/print.out"

# Bad input.
run missingTime -time 0.5
expectFailure missingTime "command line" "-time" "0 0.01 0.02" "'0.5'"
run badRange -time 0.5:0.9
expectFailure badRange "-time" "none in it"
run bothTimes -time 0 -latestTime
expectFailure bothTimes "not both"
run unknownDefinition -definition delaunayDaul
expectFailure unknownDefinition "-definition" "delaunayDual" "did you mean 'delaunayDual'"
run badTolerance -tolerance abc
expectFailure badTolerance "-tolerance" "a number"
run negativeTolerance -tolerance -1
expectFailure negativeTolerance "-tolerance" ">= 0"
run unknownOption -bogus
expectFailure unknownOption "unknown option '-bogus'"

case=diagonalG
cp -r "$work/still" "$work/$case"
sed -i 's/^value .*/value   (-1 -9.81);/' "$work/$case/constant/g"
run diagonalG -restHeight -latestTime
expectFailure diagonalG "constant/g:" "'value'" "coordinate axis"

# Issue 28's probe: NaN or infinite coordinates went into the volumes silently.
case=nanPoint
cp -r "$work/still" "$work/$case"
setCloudValue "$work/$case/0.01/cloud.vtp" Points 4 nan
run nanPoint -time 0.01
expectFailure nanPoint "0.01/cloud.vtp" "'Points'" "finite coordinates" "at point 1"
setCloudValue "$work/$case/0.01/cloud.vtp" Points 4 0
setCloudValue "$work/$case/0.01/cloud.vtp" Points 10 -inf
run infPoint -time 0.01
expectFailure infPoint "0.01/cloud.vtp" "'Points'" "-inf) at point 3"

# Issue 28's probe: a negative stored volume (kept by isolated points) and a kind that contradicts the point's role
# were read silently. Point 0 is made a wall point of patch 0 whose normal is zero.
case=badRole
cp -r "$work/still" "$work/$case"
setCloudValue "$work/$case/0.01/cloud.vtp" volume 5 -1e-4
run negativeVolume -time 0.01
expectFailure negativeVolume "0.01/cloud.vtp" "'volume'" "point volumes >= 0 and finite" "-0.0001 at point 5"
setCloudValue "$work/$case/0.01/cloud.vtp" volume 5 0
setCloudValue "$work/$case/0.01/cloud.vtp" kind 0 2 Int32
setCloudValue "$work/$case/0.01/cloud.vtp" patch 0 0 Int32
for c in 0 1 2; do setCloudValue "$work/$case/0.01/cloud.vtp" normal $c 0; done
run zeroWallNormal -time 0.01
expectFailure zeroWallNormal "0.01/cloud.vtp" "'normal'" "a unit normal at a wall point" "(0 0) at point 0 (a wall point, |n| = 0)"

case=noTimes
mkdir -p "$work/$case/system"
run noTimes
expectFailure noTimes "-case" "pointCloudGenerate"

case=badUniform
cp -r "$work/still" "$work/$case"
sed -i '/volumeExpected/d' "$work/$case/0.02/uniform/time"
run badUniform -latestTime
expectFailure badUniform "0.02/uniform/time" "volumeExpected"

summary
