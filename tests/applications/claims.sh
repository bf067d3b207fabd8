#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The README's claims about how meshfreeFoam stops that no other test held (issue 28, item 5): "A solve that does
# not converge, a NaN, a collapsing time step or a fluid that is gone ... writes the state the step started from
# and exits 1" (the solve and the fluid gone: meshfreeFoam.sh). Each run here takes a second or two.
# Usage: claims.sh SOURCE_DIR BIN_DIR
set -u
src="$1"; bin="$2"
. "$(dirname "$0")/TestFunctions"

# dropCase NAME ENDTIME: a free drop (no walls; radius 0.075 m, h 0.02, 309 points) falling under gravity from
# rest, no time written before ENDTIME.
dropCase() {
    local d="$work/$1"
    mkdir -p "$d/system" "$d/constant"
    cat > "$d/system/pointCloudDict" << 'EOF'
FoamFile { version 2.0; format ascii; class dictionary; object pointCloudDict; }
dimension 2;
spacing { h 0.02; }
spacingRatio 0.37;
fluid { type sphere; centre (0 0); radius 0.075; }
walls ();
EOF
    cat > "$d/system/controlDict" << EOF
FoamFile { version 2.0; format ascii; class dictionary; object controlDict; }
startFrom latestTime; endTime $2; deltaT 1e-3; adjustTimeStep yes; maxCo 0.2;
writeControl timeStep; writeInterval 100000;
EOF
    cat > "$d/system/gfdmSolution" << 'EOF'
FoamFile { version 2.0; format ascii; class dictionary; object gfdmSolution; }
walls { }
pressure { solver gmres; preconditioner boomerAMG; tolerance 1e-10; }
EOF
    echo 'FoamFile { version 2.0; format ascii; class dictionary; object gfdmSchemes; } stencil { weightCoeff 4; }' \
        > "$d/system/gfdmSchemes"
    echo 'FoamFile { version 2.0; format ascii; class dictionary; object transportProperties; } rho 1000; nu 1e-6;' \
        > "$d/constant/transportProperties"
    echo 'FoamFile { version 2.0; format ascii; class dictionary; object g; } value (0 -9.81);' > "$d/constant/g"
    "$bin/pointCloudGenerate" -case "$d" -noReport > "$work/$1.generate" 2>&1 ||
        { echo "FAILED: pointCloudGenerate of $1"; cat "$work/$1.generate"; failures=$((failures + 1)); }
}

# solverFails NAME PATTERN...: meshfreeFoam on $work/NAME exits 1 (not a signal) and its output has every pattern
# (TestFunctions' run and expectFailure).
app=meshfreeFoam
solverFails() {
    local name="$1"; shift
    case="$name"
    run "$name"
    expectFailure "$name" "$@"
}

# The collapsing time step. The solver stops when the stable step (maxCo h/|v|max, sqrt(h/g), the walls' speed)
# falls below 1e-9 of the run's length (endTime - startTime): the velocities exploded. Over a long enough run the
# drop's own free fall does it, deterministically: from rest the step grows to about 0.2 sqrt(h/g) = 9 ms, and once
# |v| passes sqrt(g h) it is 0.2 h/|v|, falling as |v|^2 grows by 0.4 g h a step. endTime 4e6 s makes 4 ms the smallest
# step allowed: the collapse comes once |v| passes 1 m/s (measured: in step 23, at t = 0.104 s with |v|max
# 1.02 m/s). The state that step started from (t = 0.100 s, the last step logged) is written, its time folder
# complete with uniform/time, and nothing else.
dropCase collapse 4e6
solverFails collapse "the time step collapsed (|v|max" "the last good state was written to"
written=$(cd "$work/collapse" && ls -d [0-9]* | grep -vx 0)
check "collapse wrote one time folder (got: $written)" test "$(echo "$written" | wc -w)" -eq 1
check "collapse's folder has its cloud" test -s "$work/collapse/$written/cloud.vtp"
check "collapse's folder has its uniform/time" test -s "$work/collapse/$written/uniform/time"
check "collapse's message names the folder it wrote" grep -q "the last good state was written to .*/$written\$" "$work/collapse.out"
steps=$(grep -c "^Time = " "$work/collapse.out")
check "collapse came after a few steps (got $steps)" test "$steps" -ge 5
# The folder is the start of the failed step: the last step logged (6 digits), before the time the error names.
last=$(awk '/^Time = / { t = $3 } END { print t }' "$work/collapse.out")
failed=$(sed -n 's/.*the time step collapsed.* at time \([0-9.e+-]*\);.*/\1/p' "$work/collapse.out")
check "the folder ($written s) is the last step logged ($last s)" \
    awk -v a="$written" -v b="$last" 'BEGIN { d = a - b; exit !(d < 1e-6 && d > -1e-6) }'
check "the folder ($written s) is before the failed step ($failed s)" \
    awk -v a="$written" -v b="$failed" 'BEGIN { exit !(a + 0 < b + 0) }'

# The same in the run's first step (endTime 4e9: the first step's 9 ms is already below 1e-9 of it): exit 1 and
# 0/ is left as pointCloudGenerate made it, no time folder written.
dropCase collapseAtOnce 4e9
cp "$work/collapseAtOnce/0/cloud.vtp" "$work/collapseAtOnce.cloud"
solverFails collapseAtOnce "the time step collapsed" "in the run's first step: .*0 is left as it was"
check "collapseAtOnce left 0/cloud.vtp as generated" cmp -s "$work/collapseAtOnce/0/cloud.vtp" "$work/collapseAtOnce.cloud"
check "collapseAtOnce wrote no 0/uniform/time" test ! -e "$work/collapseAtOnce/0/uniform/time"
check "collapseAtOnce wrote no other time" test "$(cd "$work/collapseAtOnce" && ls -d [0-9]* | grep -vxc 0)" -eq 0

# setNaN FILE FIELD POINT: the first component of the 3-vector Float64 array FIELD of the cloud FILE (raw appended
# data, UInt64 block headers, as writeCloud writes it) becomes NaN at point POINT.
setNaN() {
    local file="$1" field="$2" point="$3" offset tag start
    offset=$(grep -a -o "Name=\"$field\" NumberOfComponents=\"3\" format=\"appended\"[^>]*offset=\"[0-9]*" "$file" |
        head -1 | sed 's/.*offset="//')
    tag=$(grep -a -b -o '<AppendedData encoding="raw">' "$file" | head -1 | cut -d: -f1)
    start=$(dd if="$file" bs=1 skip="$tag" count=64 status=none | grep -a -b -o _ | head -1 | cut -d: -f1)
    [ -n "$offset" ] && [ -n "$tag" ] && [ -n "$start" ] || { echo "FAILED: setNaN found no $field in $file"; return 1; }
    printf '\000\000\000\000\000\000\370\177' |
        dd of="$file" bs=1 seek=$((tag + start + 1 + offset + 8 + 24 * point)) conv=notrunc status=none
}

# A NaN. Every solve checks its true residual, so a NaN in the systems stops the run as a solve that did not
# converge; the NaN check after the step catches what no solve saw (measured: a velocity NaN at one point of the
# drop, here at the restart from the collapse run's written time, is "not a number at point 5 (id 5)" at the end
# of the first step). In the run's first step the folder it started from is left as it was.
cp -r "$work/collapse" "$work/nan"
rm -rf "$work/nan/postProcessing"
sed -i 's/^startFrom .*/startFrom latestTime; endTime 0.2; deltaT 1e-3; adjustTimeStep yes; maxCo 0.2;/' "$work/nan/system/controlDict"
check "setNaN wrote a NaN" setNaN "$work/nan/$written/cloud.vtp" velocity 5
cp "$work/nan/$written/cloud.vtp" "$work/nan.cloud"
solverFails nan "not a number at point 5 (id 5)" "in the run's first step: .*$written is left as it was"
check "nan left $written/cloud.vtp as it was" cmp -s "$work/nan/$written/cloud.vtp" "$work/nan.cloud"
check "nan wrote no later time" test "$(cd "$work/nan" && ls -d [0-9]* | grep -vxc -e 0 -e "$written")" -eq 0

summary
