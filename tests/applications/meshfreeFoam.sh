#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# meshfreeFoam as a user runs it: a good case runs to endTime and writes its times; bad input stops with
# exit code 1 and one "--> FATAL ERROR:" line naming the file, the line and what was expected; a solve
# that does not converge writes the last good time (none in the first step) and exits 1. Never a crash.
# Usage: meshfreeFoam.sh SOURCE_DIR BIN_DIR
set -u
src="$1"; bin="$2"
. "$(dirname "$0")/TestFunctions"

# newCase NAME: a copy of the still-water tutorial, coarse and short, with its cloud.
newCase() {
    cp -r "$src/tutorials/hydrostatic" "$work/$1"
    sed -i 's/h 0.02;/h 0.04;/' "$work/$1/system/pointCloudDict"
    sed -i 's/^endTime .*/endTime 0.02;/; s/^writeInterval .*/writeInterval 0.01;/' "$work/$1/system/controlDict"
    "$bin/pointCloudGenerate" -case "$work/$1" -noReport > "$work/$1.generate" 2>&1
}

# expectFailure NAME PATTERN...: the run exits 1 (not a signal) and its output has every pattern.
expectFailure() {
    local name="$1"; shift
    "$bin/meshfreeFoam" -case "$work/$name" > "$work/$name.out" 2>&1
    local rc=$?
    check "$name exits 1 (got $rc)" test "$rc" -eq 1
    check "$name prints FATAL ERROR" grep -q -- "--> FATAL ERROR" "$work/$name.out"
    local p
    for p in "$@"; do check "$name mentions '$p'" grep -q -- "$p" "$work/$name.out"; done
}

newCase good
# What a run killed while writing left (issue 28's probe: never cleaned): removed, and said so.
mkdir -p "$work/good/0.005.tmp.536870912" && echo half > "$work/good/0.005.tmp.536870912/cloud.vtp"
echo half > "$work/good/0/cloud.vtp.tmp.536870912"
"$bin/meshfreeFoam" -case "$work/good" > "$work/good.out" 2>&1
check "good case exits 0" test $? -eq 0
check "good case removes a killed run's temporary time folder" test ! -e "$work/good/0.005.tmp.536870912"
check "good case removes a killed run's temporary cloud" test ! -e "$work/good/0/cloud.vtp.tmp.536870912"
check "good case says what it removed" grep -q "removed .*0.005.tmp.536870912, left by an interrupted write" "$work/good.out"
check "good case leaves no temporary behind" test -z "$(find "$work/good" -name '*.tmp.*')"
check "good case writes 0.01/cloud.vtp" test -s "$work/good/0.01/cloud.vtp"
check "good case writes 0.02/uniform/time" test -s "$work/good/0.02/uniform/time"
check "good case writes the conservation monitor" test -s "$work/good/postProcessing/conservation/0/conservation.dat"
check "good case logs the cost table" grep -q "µs/point-step" "$work/good.out"
check "conservation.dat names its columns" grep -q "^# time nPoints volume volumeExpected volumeError mass massExpected massError" \
    "$work/good/postProcessing/conservation/0/conservation.dat"

# A time folder without uniform/time (made by hand, or by an older Conflux killed between the two files) starts
# a new run from its cloud, and the log says so.
cp -r "$work/good" "$work/noUniform"
rm -rf "$work/noUniform/0.02" "$work/noUniform/0.01/uniform"
"$bin/meshfreeFoam" -case "$work/noUniform" > "$work/noUniform.out" 2>&1
check "a time without uniform/time runs" test $? -eq 0
check "a time without uniform/time is said to start afresh" grep -q "0.01 has no uniform/time: the run starts from its cloud" "$work/noUniform.out"

# A second run continues from the latest time (nothing to do at endTime: it says so and exits 0).
"$bin/meshfreeFoam" -case "$work/good" > "$work/good2.out" 2>&1
check "rerun at endTime exits 0" test $? -eq 0
check "rerun restarts from the latest time" grep -q "Restart from" "$work/good2.out"

"$bin/meshfreeFoam" -help > "$work/help.out" 2>&1
check "-help exits 0" test $? -eq 0
"$bin/meshfreeFoam" -printDict gfdmSolution > "$work/print.out" 2>&1
check "-printDict gfdmSolution lists movement" grep -q "movement" "$work/print.out"

newCase noTransport
rm "$work/noTransport/constant/transportProperties"
expectFailure noTransport "transportProperties"

newCase negativeViscosity
sed -i 's/^nu .*/nu -1e-6;/' "$work/negativeViscosity/constant/transportProperties"
expectFailure negativeViscosity "transportProperties:" "nu"

newCase unknownWallType
sed -i 's/{ type slip; }/{ type sticky; }/' "$work/unknownWallType/system/gfdmSolution"
expectFailure unknownWallType "gfdmSolution:" "sticky" "slip"

newCase missingWall
sed -i 's/tank        { type slip; }/wrongName { type slip; }/' "$work/missingWall/system/gfdmSolution"
expectFailure missingWall "gfdmSolution:" "wrongName"

newCase outsideWalls
# Walls smaller than the cloud: the cloud's fluid lies outside them.
sed -i 's/max (0.5 0.4); }/max (0.3 0.4); }/' "$work/outsideWalls/system/pointCloudDict"
expectFailure outsideWalls "cloud.vtp" "outside"

# Issue 28's probe: a kind that contradicts the point's role was read silently. Point 0 made a wall point without
# its wall patch; then an inflow point (no boundary condition acts on one yet).
newCase wallWithoutPatch
setCloudValue "$work/wallWithoutPatch/0/cloud.vtp" kind 0 2 Int32
setCloudValue "$work/wallWithoutPatch/0/cloud.vtp" patch 0 -1 Int32
expectFailure wallWithoutPatch "0/cloud.vtp" "'patch'" "an index into the 1 wallPatches (0 to 0: tank) at a wall point" \
    "got -1 at point 0"
newCase inflowPoint
setCloudValue "$work/inflowPoint/0/cloud.vtp" kind 0 3 Int32
setCloudValue "$work/inflowPoint/0/cloud.vtp" patch 0 -1 Int32
expectFailure inflowPoint "0/cloud.vtp" "'kind'" "inflows and outflows are wall points whose patch" "3 (inflow) at point 0"

newCase diverging
sed -i "s/tolerance       1e-10;/tolerance 1e-15; maxIter 1; directFallback no;/" "$work/diverging/system/gfdmSolution"
expectFailure diverging "hydrostatic pressure solve did not converge (relative residual" "at time 0"

# A solve that fails in the run's first step, after the start: exit 1, and the start folder is left as the user
# made it (issue 28's probe: the solver's version of the state was written over the generated 0/cloud.vtp, its
# normals and fields changed, and a uniform/time turned it into a restart). A failure in a later step writes the
# state that step started from (FlowSolver::fail).
newCase divergingLater
sed -i 's/^nu .*/nu 1e-3;/' "$work/divergingLater/constant/transportProperties"
echo 'velocity { solver bicgstab; preconditioner jacobi; tolerance 1e-15; maxIter 1; directFallback no; }' >> "$work/divergingLater/system/gfdmSolution"
cp "$work/divergingLater/0/cloud.vtp" "$work/divergingLater.cloud"
expectFailure divergingLater "viscous predictor solve did not converge" "in the run's first step: .*0 is left as it was"
check "divergingLater left 0/cloud.vtp as generated" cmp -s "$work/divergingLater/0/cloud.vtp" "$work/divergingLater.cloud"
check "divergingLater wrote no 0/uniform/time" test ! -e "$work/divergingLater/0/uniform/time"

# A run whose fluid is gone stops with an error (issue 28's probe: fixed steps of 0.05 s lose the dam break's water
# by t = 0.3 s, and the run wrote empty time folders to its end and exited 0).
cp -r "$src/tutorials/damBreak" "$work/fluidGone"
rm -rf "$work/fluidGone"/[0-9]* "$work/fluidGone"/log.* "$work/fluidGone/postProcessing"
sed -i 's/^\( *h  *\)[0-9.e-]*;/\10.016;/' "$work/fluidGone/system/pointCloudDict"
sed -i 's/^deltaT .*/deltaT 0.05;/; s/^adjustTimeStep .*/adjustTimeStep no;/; s/^endTime .*/endTime 1;/' "$work/fluidGone/system/controlDict"
"$bin/pointCloudGenerate" -case "$work/fluidGone" -noReport > "$work/fluidGone.generate" 2>&1
expectFailure fluidGone "no fluid is left: its last points were merged or deleted" "deltaT and maxCo"
check "fluidGone wrote no time folder at its end time" test ! -e "$work/fluidGone/1"

newCase correctionWithoutMasses
echo 'volumeCorrection { enabled yes; }' >> "$work/correctionWithoutMasses/system/gfdmSolution"
expectFailure correctionWithoutMasses "gfdmSolution:" "representativeMass { enabled yes; }"

newCase massOverDensityVolume
echo 'volume { type massOverDensity; rho 1000; }' >> "$work/massOverDensityVolume/system/gfdmSolution"
expectFailure massOverDensityVolume "gfdmSolution:" "type" "volumeCheck"

newCase badMovement
sed -i 's/^movement .*/movement thirdOrder;/' "$work/badMovement/system/gfdmSolution"
expectFailure badMovement "gfdmSolution:" "movement" "secondOrder"

newCase closingAboveAlpha
printf 'freeSurface\n{\n    alpha 0.6;\n    closingAlpha 0.7;\n}\n' >> "$work/closingAboveAlpha/system/gfdmSolution"
expectFailure closingAboveAlpha "gfdmSolution:" "closingAlpha" "up to freeSurface/alpha"
check "closingAboveAlpha names the line of closingAlpha" \
    grep -q "gfdmSolution:$(grep -n closingAlpha "$work/closingAboveAlpha/system/gfdmSolution" | cut -d: -f1)" \
    "$work/closingAboveAlpha.out"

# Moving walls (constant/geometry): the dictionary reference, a good moving case, and its bad input.
for name in motion wall geometry body rotatingMotion; do
    "$bin/meshfreeFoam" -printDict $name > "$work/print.$name" 2>&1
    check "-printDict $name exits 0" test $? -eq 0
done
check "-printDict motion lists tabulatedRotatingMotion" grep -q tabulatedRotatingMotion "$work/print.motion"
check "-printDict wall lists movingWall" grep -q movingWall "$work/print.wall"
check "-printDict wall lists inflow and its table" grep -q "table" "$work/print.wall"
check "-printDict wall lists outflow" grep -q outflow "$work/print.wall"

newCase movingTank
printf 'bodies\n{\n    tank { motion { type linearMotion; velocity (0.5 0); } }\n}\n' > "$work/movingTank/constant/geometry"
sed -i 's/{ type slip; }/{ type movingWall; }/' "$work/movingTank/system/gfdmSolution"
"$bin/meshfreeFoam" -case "$work/movingTank" > "$work/movingTank.out" 2>&1
check "moving tank exits 0" test $? -eq 0
check "moving tank runs to t = 0.02" awk '/^Time = 0.02 / { found = 1 } END { exit !found }' "$work/movingTank.out"

newCase unknownMotion
printf 'bodies\n{\n    tank\n    {\n        motion { type wobble; }\n    }\n}\n' > "$work/unknownMotion/constant/geometry"
expectFailure unknownMotion "constant/geometry:5" "wobble" "oscillatingRotatingMotion"

newCase parentCycle
printf 'bodies\n{\n    tank { parent frame; motion { type linearMotion; velocity (1 0); } }\n    frame { parent tank; motion { type linearMotion; velocity (1 0); } }\n}\n' \
    > "$work/parentCycle/constant/geometry"
expectFailure parentCycle "constant/geometry:" "cycle" "tank -> frame -> tank"

newCase noSlipMoving
printf 'bodies { tank { motion { type linearMotion; velocity (1 0); } } }\n' > "$work/noSlipMoving/constant/geometry"
sed -i 's/{ type slip; }/{ type noSlip; }/' "$work/noSlipMoving/system/gfdmSolution"
expectFailure noSlipMoving "gfdmSolution:" "movingWall" "tank"

newCase tableBackwards
printf 'bodies { tank { motion { type tabulatedLinearMotion;\n table ((0 0 0) (1 0.1 0) (0.5 0.2 0)); } } }\n' > "$work/tableBackwards/constant/geometry"
expectFailure tableBackwards "constant/geometry:2" "increase"

summary
