#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# massReport as a user runs it, on a tiny still-water run with representative masses (the hydrostatic
# tutorial, coarse, two writes): every option, regions of every type, the exit code of -tolerance (0 within,
# 2 beyond), and bad input (exit 1, one "--> FATAL ERROR:" line naming the file, the line, what was expected).
# Usage: massReport.sh SOURCE_DIR BIN_DIR
set -u
src="$1"; bin="$2"
app=massReport
. "$(dirname "$0")/TestFunctions"
dat() { echo "$work/$case/postProcessing/massReport/mass.dat"; }

# newRun NAME ENDTIME RHO: the coarse still-water case with representative masses, run to ENDTIME.
newRun() {
    cp -r "$src/tutorials/hydrostatic" "$work/$1"
    sed -i 's/h 0.02;/h 0.04;/' "$work/$1/system/pointCloudDict"
    sed -i "s/^endTime .*/endTime $2;/; s/^writeInterval .*/writeInterval 0.01;/" "$work/$1/system/controlDict"
    sed -i "s/^rho .*/rho $3;/" "$work/$1/constant/transportProperties"
    printf 'representativeMass { enabled yes; }\n' >> "$work/$1/system/gfdmSolution"
    "$bin/pointCloudGenerate" -case "$work/$1" -noReport > "$work/$1.generate" 2>&1 &&
        "$bin/meshfreeFoam" -case "$work/$1" > "$work/$1.run" 2>&1
}
newRun masses 0.02 1000
check "the fixture runs (pointCloudGenerate, meshfreeFoam with masses)" test $? -eq 0

# Default: no system/massRegions, so the total only; time 0 (the generated cloud) has no masses.
case=masses
run total
check "the total only exits 0 (got $rc)" test "$rc" -eq 0
check "says there are no regions" grep -q "no .*massRegions and no -regions: the total mass only" "$work/total.out"
check "skips time 0 and says why" grep -q "without a 'mass' field skipped: 0 " "$work/total.out"
check "writes mass.dat with a named header" grep -q "^# time nPoints mass inflow outflow massLedger closureError$" "$(dat)"
check "the header says what inflow and outflow are" grep -q "^# inflow, outflow: the mass that entered (injected drops, inflow patches) and left (outflow patches) since time" "$(dat)"
check "one row per time with masses (0.01 0.02)" test "$(rows)" -eq 2
check "no temporary file is left" test -z "$(find "$work/$case/postProcessing" -name '*.tmp.*')"
check "M = rho V = 1000 x 0.5 x 0.3 kg/m" close "$(column mass 0.02)" 150 0.01
check "the mass agrees with the conservation monitor" \
    close "$(column mass 0.02)" "$(awk '!/^#/ && $1 == 0.02 { print $6 }' "$work/$case/postProcessing/conservation/0/conservation.dat")" 1e-9
check "the ledger closes to round-off" awk -v e="$(column closureError 0.02)" 'BEGIN { exit !(e < 1e-12) }'
check "inflow and outflow columns are zero" test "$(column inflow 0.02)" = 0 -a "$(column outflow 0.02)" = 0

# system/massRegions: regions of every 2D type; left + right is the total; the tank box holds everything
# (closed regions: the wall points on its boundary count).
cat > "$work/$case/system/massRegions" <<'REGIONS'
FoamFile { version 2.0; format ascii; class dictionary; object massRegions; }
regions
{
    left    { type box; min (-1 -1); max (0.2513 1); }
    right   { type halfSpace; point (0.2513 0); normal (-1 0); }
    tank    { type box; min (0 0); max (0.5 0.4); }
    centre  { type circle; centre (0.25 0.15); radius 0.1; }
    wedge   { type polygon; points ((0 0) (0.5 0) (0 0.3)); }
    ring    { type difference; shapes ( { type circle; centre (0.25 0.15); radius 0.1; }
                                        { type circle; centre (0.25 0.15); radius 0.05; } ); }
}
REGIONS
run regions
check "regions exit 0 (got $rc)" test "$rc" -eq 0
check "a column pair per region" grep -q "closureError leftMass leftPoints rightMass rightPoints tankMass tankPoints centreMass" "$(dat)"
check "left + right = total" close "$(awk -v a="$(column leftMass 0.02)" -v b="$(column rightMass 0.02)" 'BEGIN { printf "%.12g", a + b }')" \
    "$(column mass 0.02)" 1e-8  # three numbers of 9 digits each
check "the tank region holds all the mass" close "$(column tankMass 0.02)" "$(column mass 0.02)" 1e-12
check "the circle holds about pi 0.1^2 rho" close "$(column centreMass 0.02)" 31.4159 0.1
check "the ring holds the circle minus the inner one" close "$(column ringMass 0.02)" 23.56 0.15
check "the header lists the regions with their lines" grep -q "left (box, .*massRegions:4)" "$(dat)"

mkdir -p "$work/$case/custom"
printf 'regions { bottom { type box; min (0 0); max (0.5 0.1); } }\n' > "$work/$case/custom/regionsDict"
run custom -regions custom/regionsDict -latestTime
check "-regions FILE (relative to the case) exits 0 (got $rc)" test "$rc" -eq 0
check "-regions FILE: its region, not system/massRegions" grep -q "closureError bottomMass bottomPoints$" "$(dat)"
check "-latestTime: one row, t = 0.02" test "$(rows)" -eq 1 -a -n "$(column time 0.02)"
run oneTime -time 0.01
check "-time 0.01: one row, t = 0.01" test "$(rows)" -eq 1 -a -n "$(column time 0.01)"

run within -tolerance 1e-9
check "-tolerance 1e-9 within: exits 0 (got $rc)" test "$rc" -eq 0
check "-tolerance within says so" grep -q "within the tolerance" "$work/within.out"

# Beyond: the last time's cloud replaced by one of a run with 1 % more density (its masses are 1 % larger).
newRun heavier 0.01 1010
check "the heavier fixture runs" test $? -eq 0
case=tampered
cp -r "$work/masses" "$work/$case"
cp "$work/heavier/0.01/cloud.vtp" "$work/$case/0.02/cloud.vtp"
run beyond -tolerance 0.005
check "-tolerance 0.005 beyond: exits 2 (got $rc)" test "$rc" -eq 2
check "-tolerance beyond names the time" grep -q "exceeds the tolerance 0.005 at time 0.02" "$work/beyond.out"
check "the closure error is 1 %" close "$(column closureError 0.02)" 0.01 0.01
run beyondWide -tolerance 0.02
check "-tolerance 0.02 passes it (exit 0, got $rc)" test "$rc" -eq 0

case=masses
run plot -plot
check "-plot exits 0 (got $rc)" test "$rc" -eq 0
check "-plot writes a PNG" bash -c "head -c 4 '$work/$case/postProcessing/massReport/mass.png' | grep -q PNG"

"$bin/massReport" -help > "$work/help.out" 2>&1
check "-help lists -regions, -tolerance, -plot, -time, -latestTime" \
    bash -c "grep -q -- -regions '$work/help.out' && grep -q -- -tolerance '$work/help.out' && grep -q -- -plot '$work/help.out' && grep -q -- '-time LIST' '$work/help.out' && grep -q -- -latestTime '$work/help.out'"
"$bin/massReport" -printDict massRegions > "$work/print.out" 2>&1
check "-printDict massRegions documents regions" grep -q "regions" "$work/print.out"
# The annotated example in etc/ is a valid region file.
run etcExample -regions "$src/etc/massRegions"
check "etc/massRegions reads (exit 0, got $rc)" test "$rc" -eq 0

# Bad input.
run missingTime -time 0.5
expectFailure missingTime "command line" "-time" "0 0.01 0.02"
run noMassAtTime -time 0
expectFailure noMassAtTime "0/cloud.vtp" "'mass'" "representativeMass"
# Issue 28's probe: negative or NaN masses and NaN coordinates went into the sums silently.
case=badValues
cp -r "$work/masses" "$work/$case"
setCloudValue "$work/$case/0.01/cloud.vtp" mass 2 -1e-3
run negativeMass -time 0.01
expectFailure negativeMass "0.01/cloud.vtp" "'mass'" ">= 0 and finite" "-0.001 at point 2"
setCloudValue "$work/$case/0.01/cloud.vtp" mass 2 nan
run nanMass -time 0.01
expectFailure nanMass "0.01/cloud.vtp" "'mass'" "nan at point 2"
setCloudValue "$work/$case/0.01/cloud.vtp" mass 2 0.001
setCloudValue "$work/$case/0.01/cloud.vtp" Points 0 nan
run nanPoint -time 0.01
expectFailure nanPoint "0.01/cloud.vtp" "'Points'" "finite coordinates" "at point 0"
# Issue 28's probe: a kind that contradicts the point's role was read silently: here an interior point on the
# tank's wall patch.
setCloudValue "$work/$case/0.01/cloud.vtp" Points 0 0.1 # finite again
setCloudValue "$work/$case/0.01/cloud.vtp" kind 0 0 Int32
setCloudValue "$work/$case/0.01/cloud.vtp" patch 0 0 Int32
run fluidOnWallPatch -time 0.01
expectFailure fluidOnWallPatch "0.01/cloud.vtp" "'patch'" "-1 at an interior point (only wall points lie on a wall patch)" \
    "got 0 ('tank') at point 0"
run missingRegions -regions nowhere
expectFailure missingRegions "-regions" "nowhere"
run badTolerance -tolerance x
expectFailure badTolerance "-tolerance" "a number"

cp "$work/$case/system/massRegions" "$work/goodRegions"
sed -i 's/type circle; centre (0.25 0.15); radius 0.1; }$/type blob; }/' "$work/$case/system/massRegions"
run unknownType
expectFailure unknownType "massRegions:7" "blob" "halfSpace"
printf 'regions\n{\n    a   1;\n}\n' > "$work/$case/system/massRegions"
run notADict
expectFailure notADict "massRegions:3" "region sub-dictionary"
printf 'regoins { }\n' > "$work/$case/system/massRegions"
run misspelt
expectFailure misspelt "massRegions:1" "regions"
printf 'regions { a { type box; min (0 0 0); max (1 1 1); } }\n' > "$work/$case/system/massRegions"
run wrongDimension
expectFailure wrongDimension "massRegions:1" "min"
cp "$work/goodRegions" "$work/$case/system/massRegions"

# A region with a frame moves with its body: constant/geometry moves the tank at (1 0) m/s (written after the run:
# massReport only places the regions), so at t = 0.02 the region given at [0, 0.25] x [0, 0.1] lies at
# [0.02, 0.27] x [0, 0.1] and holds what the fixed box there holds. An unknown body: an error at the frame's line.
case=masses
cp "$work/$case/system/massRegions" "$work/goodRegions"
printf 'bodies { tank { motion { type linearMotion; velocity (1 0); } } }\n' > "$work/$case/constant/geometry"
printf 'regions\n{\n    riding { type box; min (0 0); max (0.25 0.1); frame tank; }\n    there  { type box; min (0.02 0); max (0.27 0.1); }\n}\n' \
    > "$work/$case/system/massRegions"
run frame -time 0.02
check "a region with a frame: exit 0 (got $rc)" test "$rc" -eq 0
check "it moved with its body: it holds what the box where the body took it holds" \
    close "$(column ridingMass 0.02)" "$(column thereMass 0.02)" 1e-12
check "and the same points" test "$(column ridingPoints 0.02)" = "$(column therePoints 0.02)"
sed -i 's/frame tank;/frame car;/' "$work/$case/system/massRegions"
run unknownFrame -time 0.02
expectFailure unknownFrame "massRegions:3" "frame" "a body of constant/geometry (tank)" "'car'"
rm "$work/$case/constant/geometry"
cp "$work/goodRegions" "$work/$case/system/massRegions"

# A case without masses at all (only the generated cloud).
case=noMasses
mkdir -p "$work/$case"
cp -r "$work/masses/0" "$work/masses/system" "$work/masses/constant" "$work/$case/"
run noMasses
expectFailure noMasses "cloud.vtp" "'mass'" "representativeMass"

summary
