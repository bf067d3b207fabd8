#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# setCloudFields as a user runs it: a 2D drop thrown sideways (defaults and a region with an expression, a dye
# of the user's own), the solver starting from that velocity, -printDict, and bad input (exit 1, one
# "--> FATAL ERROR:" line naming the file, the line and what was expected).
# Usage: setCloudFields.sh SOURCE_DIR BIN_DIR
set -u
src="$1"; bin="$2"
app=setCloudFields
. "$(dirname "$0")/TestFunctions"
case=drop
mkdir -p "$work/$case/system" "$work/$case/constant"
cat > "$work/$case/system/pointCloudDict" <<'DICT'
dimension 2;
spacing { h 0.02; }
fluid { type sphere; centre (0 0); radius 0.075; }
walls ();
DICT
cat > "$work/$case/system/controlDict" <<'DICT'
startFrom latestTime; endTime 0.01; deltaT 1e-3; adjustTimeStep no; writeControl timeStep; writeInterval 10;
DICT
printf 'walls { }\npressure { solver gmres; preconditioner boomerAMG; tolerance 1e-12; }\n' > "$work/$case/system/gfdmSolution"
printf 'rho 1000; nu 1e-6;\n' > "$work/$case/constant/transportProperties"
printf 'value (0 -9.81);\n' > "$work/$case/constant/g"
cat > "$work/$case/system/setFieldsDict" <<'DICT'
FoamFile { version 2.0; format ascii; class dictionary; object setFieldsDict; }
defaultFieldValues
{
    velocity    (1.5 0.5);
    dye         0;
}
regions
(
    {
        shape       { type box; min (-1 -1); max (0 1); }
        fieldValues { dye "1 + x"; }
    }
);
DICT

run noCloud
expectFailure noCloud "0/cloud.vtp" "run pointCloudGenerate on the case first"

"$bin/pointCloudGenerate" -case "$work/$case" -noReport > "$work/generate.out" 2>&1
check "the fixture's cloud is generated" test $? -eq 0
run set
check "setCloudFields exits 0 (got $rc)" test "$rc" -eq 0
check "reports the default on every fluid point" grep -q "default velocity on every fluid point" "$work/set.out"
check "reports the region's points and fields" grep -Eq "region 1 \(.*setFieldsDict:10\): [0-9]+ points: dye" "$work/set.out"
check "no temporary file is left" test -z "$(find "$work/$case/0" -name '*.tmp.*')"
"$bin/meshfreeFoam" -case "$work/$case" > "$work/solve.out" 2>&1
check "meshfreeFoam runs from the set velocity" test $? -eq 0
check "the solver starts from 1.58 m/s, a translation its projection leaves" \
    grep -Eq "Initial velocity: up to 1.58[0-9]* m/s; its projection changed it by up to [0-9.]+e-(1[3-9]|[2-9][0-9]) m/s" "$work/solve.out"
check "the dye is written with the cloud" grep -q 'Name="dye"' "$work/$case/0.01/cloud.vtp"

run printDict -printDict setFieldsDict
check "-printDict setFieldsDict exits 0" test "$rc" -eq 0
check "-printDict documents defaultFieldValues and regions" grep -q "defaultFieldValues" "$work/printDict.out"

bad() { # bad NAME DICT PATTERN...: setCloudFields with this setFieldsDict fails naming file:line and the patterns
    local name="$1" dict="$2"; shift 2
    printf '%s\n' "$dict" > "$work/$case/system/setFieldsDict"
    run "$name"
    expectFailure "$name" "$@"
}
bad unknownField $'regions\n(\n { shape { type box; min (-1 -1); max (0 1); }\n   fieldValues { velocty (1 0); } }\n);' \
    "system/setFieldsDict:4: keyword 'velocty'" "a field of the cloud (velocity, pressure, dye)"
bad typeMismatch $'defaultFieldValues\n{\n    velocity 1;\n}' "system/setFieldsDict:3: keyword 'velocity': expected a vector (2 components)"
bad emptyRegion $'regions\n(\n { shape { type box; min (1 1); max (2 2); } fieldValues { dye 1; } }\n);' \
    "system/setFieldsDict:3: keyword 'shape': expected a region that holds fluid points"
bad badShape $'regions ( { shape { type boxx; } fieldValues { dye 1; } } );' "setFieldsDict:1" "boxx"
bad badExpression $'defaultFieldValues { velocity ("2*" 0); }' "system/setFieldsDict:1: keyword 'velocity'" "at column 3"
bad solverField $'defaultFieldValues { acceleration (0 0); }' "'acceleration' is computed by meshfreeFoam"
rm "$work/$case/system/setFieldsDict"
run noDict
expectFailure noDict "setFieldsDict"
summary
