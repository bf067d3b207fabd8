#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# decomposeCloud, reconstructCloud, meshfreeFoam -parallel and the -parallel utilities as a user runs them: the
# round trip of a 2D run (every written time, its uniform/time) and of a 3D cloud bit for bit, by every method and
# with an empty subdomain; volumeCheck and massReport with -parallel on 2 and 4 ranks (4 oversubscribed) against
# their serial tables of the same case; the dam break in 2D (2 and 4 ranks) and 3D (2) against the serial run, a
# decomposed restart, what a decomposed run refuses; and bad input (exit 1, a "--> FATAL ERROR:" line naming what was expected), never
# a hang (every mpirun under a timeout).
# Usage: parallel.sh SOURCE_DIR BIN_DIR MPIEXEC
set -u
src="$1"; bin="$2"; mpiexec="$3"
. "$(dirname "$0")/TestFunctions"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Ranks that wait yield the core (more ranks than cores, and ctest -j2 running another test beside this one: an
# MPI rank spinning in a wait starved the others, and a 14 s run took more than 120 s).
export OMPI_MCA_mpi_yield_when_idle=1
mpi() { # mpi N NAME APP ARGS...: APP on N ranks, output in $work/NAME.out, exit code in $rc (124: it hung)
    local n="$1" name="$2" application="$3"; shift 3
    timeout 300 "$mpiexec" -np "$n" --oversubscribe "$bin/$application" "$@" > "$work/$name.out" 2>&1
    rc=$?
}
decompose() { # decompose CASE N METHOD [EXTRA KEYS]
    printf 'numberOfSubdomains %s;\nmethod %s;\n%s\n' "$2" "$3" "${4:-}" > "$work/$1/system/decomposeCloudDict"
    "$bin/decomposeCloud" -case "$work/$1" -force > "$work/decompose.out" 2>&1
}
# sameTables SERIAL PARALLEL: every column equal to 1e-10 relative (the *Error columns 1e-12 absolute: they are
# differences of nearly equal numbers), nan where the other is nan, the same rows.
sameTables() {
    awk 'FNR == 1 { file++ } /^# time/ { for (i = 2; i <= NF; ++i) name[i - 1] = $i } !/^#/ {
             if (file == 1) { for (i = 1; i <= NF; ++i) a[FNR, i] = $i; n1++ }
             else { n2++; for (i = 1; i <= NF; ++i) { x = a[FNR, i]; y = $i
                 if (x == "nan" || y == "nan") { if (x != y) bad++; continue }
                 d = x - y; if (d < 0) d = -d; m = x < 0 ? -x : x
                 if (name[i] ~ /Error$/ ? d > 1e-12 : d > 1e-10 * m) { bad++; print "differs: " name[i] " " x " " y } } } }
         END { exit !(n1 == n2 && n1 > 0 && bad == 0) }' "$1" "$2"
}

# The fixture: the coarse still-water tutorial with representative masses, written at 0, 0.01 and 0.02.
case=still
cp -r "$src/tutorials/hydrostatic" "$work/$case"
sed -i 's/h 0.02;/h 0.04;/' "$work/$case/system/pointCloudDict"
sed -i 's/^endTime .*/endTime 0.02;/; s/^writeInterval .*/writeInterval 0.01;/' "$work/$case/system/controlDict"
printf 'representativeMass { enabled yes; }\n' >> "$work/$case/system/gfdmSolution"
"$bin/pointCloudGenerate" -case "$work/$case" -noReport > "$work/generate.out" 2>&1 &&
    "$bin/meshfreeFoam" -case "$work/$case" > "$work/run.out" 2>&1
check "the fixture runs (pointCloudGenerate, meshfreeFoam with masses)" test $? -eq 0

# decomposeCloud: every time folder, the cloud and uniform/time, processor<N>/cloud.pvd, the log's balance.
decompose $case 3 rcb
check "decomposeCloud exits 0" test $? -eq 0
for p in 0 1 2; do
    for t in 0 0.01 0.02; do
        check "processor$p/$t/cloud.vtp written" test -s "$work/$case/processor$p/$t/cloud.vtp"
    done
    check "processor$p/0.02/uniform/time copied" cmp -s "$work/$case/0.02/uniform/time" "$work/$case/processor$p/0.02/uniform/time"
    check "processor$p/cloud.pvd written" grep -q 'file="0.02/cloud.vtp"' "$work/$case/processor$p/cloud.pvd"
done
check "the log gives each subdomain's points and the imbalance" grep -q "imbalance (largest / mean): 1$" "$work/decompose.out"
check "no temporary file is left" test -z "$(find "$work/$case" -name '*.tmp.*')"

# reconstructCloud: the clouds and uniform/time bit for bit, for every method, also with an empty subdomain.
mkdir -p "$work/original"
for t in 0 0.01 0.02; do cp -r "$work/$case/$t" "$work/original/$t"; done
for method in rcb rib hsfc; do
    for n in 1 2 5; do
        decompose $case $n $method
        rm -rf "$work/$case/0" "$work/$case/0.01" "$work/$case/0.02"
        "$bin/reconstructCloud" -case "$work/$case" > "$work/reconstruct.out" 2>&1
        check "reconstructCloud exits 0 ($method, $n subdomains)" test $? -eq 0
        for t in 0 0.01 0.02; do
            check "$t/cloud.vtp is the original bit for bit ($method, $n)" cmp -s "$work/original/$t/cloud.vtp" "$work/$case/$t/cloud.vtp"
        done
        check "uniform/time is the original ($method, $n)" cmp -s "$work/original/0.02/uniform/time" "$work/$case/0.02/uniform/time"
    done
done
check "reconstructCloud rewrites cloud.pvd" grep -q 'file="0.01/cloud.vtp"' "$work/$case/cloud.pvd"
rm -rf "$work/$case/0"
"$bin/reconstructCloud" -case "$work/$case" -latestTime > "$work/latest.out" 2>&1
check "-latestTime reconstructs one time" grep -q "1 times reconstructed" "$work/latest.out"
"$bin/reconstructCloud" -case "$work/$case" -newTimes > "$work/new.out" 2>&1
check "-newTimes reconstructs only the missing time 0" grep -q "1 times reconstructed" "$work/new.out"
check "... bit for bit" cmp -s "$work/original/0/cloud.vtp" "$work/$case/0/cloud.vtp"

# The dam break's cloud in 6 subdomains: the one on the dry right of the tank holds walls only. Its round trip,
# and volumeCheck -parallel on 6 ranks (oversubscribed) against the serial table.
dry=dry
cp -r "$src/tutorials/damBreak" "$work/$dry"
"$bin/pointCloudGenerate" -case "$work/$dry" -noReport > "$work/generateDry.out" 2>&1
check "the dam break fixture generates" test $? -eq 0
cp "$work/$dry/0/cloud.vtp" "$work/originalDry.vtp"
"$bin/volumeCheck" -case "$work/$dry" > /dev/null 2>&1
cp "$work/$dry/postProcessing/volumeCheck/volumes.dat" "$work/volumesDry.serial"
decompose $dry 6 rcb
check "a subdomain without fluid is written" grep -q "processor[0-9]: [0-9]* points, 0 of them fluid" "$work/decompose.out"
mpi 6 volumesDry volumeCheck -case "$work/$dry" -parallel
check "volumeCheck -parallel with a subdomain of dry walls exits 0 (got $rc)" test "$rc" -eq 0
check "... the serial table" sameTables "$work/volumesDry.serial" "$work/$dry/postProcessing/volumeCheck/volumes.dat"
rm "$work/$dry/0/cloud.vtp"
"$bin/reconstructCloud" -case "$work/$dry" > /dev/null 2>&1
check "... and its round trip bit for bit" cmp -s "$work/originalDry.vtp" "$work/$dry/0/cloud.vtp"

# The 3D dam break's generated cloud: the round trip, 4 subdomains by RIB.
case3=column
cp -r "$src/tutorials/damBreak3D" "$work/$case3"
sed -i 's/h               0.016;/h               0.032;/' "$work/$case3/system/pointCloudDict"
"$bin/pointCloudGenerate" -case "$work/$case3" -noReport > "$work/generate3.out" 2>&1
check "the 3D fixture generates" test $? -eq 0
cp "$work/$case3/0/cloud.vtp" "$work/original3.vtp"
decompose $case3 4 rib
rm "$work/$case3/0/cloud.vtp"
"$bin/reconstructCloud" -case "$work/$case3" > /dev/null 2>&1
check "3D: reconstructCloud(decomposeCloud) is the cloud bit for bit" cmp -s "$work/original3.vtp" "$work/$case3/0/cloud.vtp"

# -parallel: volumeCheck (with -restHeight) and massReport on 2 and 4 ranks against the serial tables.
decompose $case 2 rcb
"$bin/volumeCheck" -case "$work/$case" -restHeight > "$work/volumes.out" 2>&1
cp "$work/$case/postProcessing/volumeCheck/volumes.dat" "$work/volumes.serial"
cat > "$work/$case/system/massRegions" <<'REGIONS'
regions
{
    left  { type box; min (-1 -1); max (0.2513 1); }
    right { type halfSpace; point (0.2513 0); normal (-1 0); }
}
REGIONS
"$bin/massReport" -case "$work/$case" > "$work/mass.out" 2>&1
cp "$work/$case/postProcessing/massReport/mass.dat" "$work/mass.serial"
for n in 2 4; do
    decompose $case $n rcb
    mpi $n volumes$n volumeCheck -case "$work/$case" -parallel -restHeight
    check "volumeCheck -parallel on $n ranks exits 0 (got $rc)" test "$rc" -eq 0
    check "volumeCheck -parallel on $n ranks: the serial table" sameTables "$work/volumes.serial" "$work/$case/postProcessing/volumeCheck/volumes.dat"
    check "volumeCheck -parallel logs from rank 0 only" test "$(grep -c '^Wrote ' "$work/volumes$n.out")" -eq 1
    mpi $n mass$n massReport -case "$work/$case" -parallel -tolerance 1e-12
    check "massReport -parallel on $n ranks exits 0 (got $rc)" test "$rc" -eq 0
    check "massReport -parallel on $n ranks: the serial table" sameTables "$work/mass.serial" "$work/$case/postProcessing/massReport/mass.dat"
done
# The 3D column on 4 ranks: every volume definition as the serial run.
"$bin/volumeCheck" -case "$work/$case3" > /dev/null 2>&1
cp "$work/$case3/postProcessing/volumeCheck/volumes.dat" "$work/volumes3.serial"
decompose $case3 4 rcb
mpi 4 volumes3 volumeCheck -case "$work/$case3" -parallel
check "3D volumeCheck -parallel on 4 ranks: the serial table" sameTables "$work/volumes3.serial" "$work/$case3/postProcessing/volumeCheck/volumes.dat"

# meshfreeFoam -parallel: the dam break (masses, correction, point management) with every solver tolerance at
# 1e-13, on 1 rank and decomposed on 2 (to t = 0.15 s) and 4 (oversubscribed, to 0.05 s). Measured against the
# serial run: the points and Σ m̂ of every step equal; the volume equal to its 9 printed digits to t = 0.108
# (2 ranks) and 0.148 (4), then 5.6e-5 and 1.0e-5 off at most, where a decision of the complex or the management
# falls the other way on round-off (FlowSolverParallel.cpp); the front within the same. Bounds: equal to t = 0.1,
# 2e-4 after.
dam=dam
cp -r "$src/tutorials/damBreak" "$work/$dam"
sed -i 's/^endTime .*/endTime 0.15;/; s/^writeInterval .*/writeInterval 0.05;/' "$work/$dam/system/controlDict"
# probes and interfaceHeight: stencils and surface points on both sides of a cut (the locations along the floor
# and the column, some outside the water: nan in both runs); the tutorial's volumeBudget: sums over each rank's
# simplices and points.
sed -i '/^functions/,/^{/ s/^{/{\n    probe { type probes; locations ((0.02 0.02) (0.03 0.08) (0.05 0.005) (0.1 0.004) (0.15 0.003) (0.2 0.1)); fields (pressure velocity); }\n    surface { type interfaceHeight; locations ((0.01 0) (0.03 0) (0.05 0) (0.08 0) (0.12 0)); }/' "$work/$dam/system/controlDict"
sed -i 's/^\( *tolerance *\)1e-6;/\1 1e-13;/; s/^\( *gamma *0.03;\)/    tolerance 1e-13;\n\1/' "$work/$dam/system/gfdmSolution"
printf 'velocity { solver bicgstab; tolerance 1e-13; }\n' >> "$work/$dam/system/gfdmSolution"
"$bin/pointCloudGenerate" -case "$work/$dam" -noReport > "$work/generateDam.out" 2>&1
for n in 2 4; do cp -r "$work/$dam" "$work/$dam$n"; done
"$bin/meshfreeFoam" -case "$work/$dam" > "$work/damSerial.out" 2>&1
check "the serial dam break runs" test $? -eq 0
monitor() { # monitor CASE [END]: time, points, volume and mass of every step to END
    grep -v '^#' "$work/$1/postProcessing/conservation/0/conservation.dat" | awk -v end="${2:-1e9}" '$1 <= end + 1e-12 { print $1, $2, $3, $6 }'
}
sed -i 's/^endTime .*/endTime 0.05;/' "$work/${dam}4/system/controlDict"
for n in 2 4; do
    end=$([ $n = 2 ] && echo 0.15 || echo 0.05)
    decompose $dam$n $n rcb
    mpi $n dam$n meshfreeFoam -case "$work/$dam$n" -parallel
    check "meshfreeFoam -parallel on $n ranks runs to the end (got $rc)" test "$rc" -eq 0
    check "... logs from rank 0 only" test "$(grep -c "^End at t = $end" "$work/dam$n.out")" -eq 1
    check "... writes every processor folder" test -s "$work/$dam$n/processor$((n - 1))/$end/cloud.vtp" -a -s "$work/$dam$n/processor0/$end/uniform/time"
    check "... the same steps, points and masses as the serial run" \
        cmp -s <(monitor $dam $end | awk '{ print $1, $2, $4 }') <(monitor $dam$n | awk '{ print $1, $2, $4 }')
    check "... the serial run's volume, to its printed digits until t = 0.1 and within 2e-4 after" \
        awk 'NR == FNR { v[FNR] = $3; t[FNR] = $1; next }
             { d = $3 - v[FNR]; if (d < 0) d = -d; if (($1 <= 0.1 && d != 0) || d > 2e-4 * v[FNR]) bad++ }
             END { exit bad > 0 || FNR < 20 }' <(monitor $dam $end) <(monitor $dam$n)
    for fo in probe/0/probe.dat surface/0/surface.dat budget/0/budget.dat; do
        check "... $fo: the serial run's values until t = 0.1 (1e-7 of the largest)" \
            awk 'NR == FNR && !/^#/ { for (c = 2; c <= NF; c++) { v[$1, c] = $c; a = $c < 0 ? -$c : $c; if ($c != "nan" && a > big) big = a } next }
                 !/^#/ && $1 <= 0.1 { n++; for (c = 2; c <= NF; c++) { if (($c == "nan") != (v[$1, c] == "nan")) bad++
                                                                     else if ($c != "nan") { d = $c - v[$1, c]; if (d < 0) d = -d; if (d > 1e-7 * big) bad++ } } }
                 END { exit bad > 0 || n < 20 }' "$work/$dam/postProcessing/$fo" "$work/$dam$n/postProcessing/$fo"
    done
    check "... the serial run's front, within 1e-4 m" \
        awk 'NR == FNR && !/^#/ { x[$1] = $2; next } !/^#/ { d = $2 - x[$1]; if (d < 0) d = -d; if (d > 1e-4) bad++ }
             END { exit bad > 0 }' "$work/$dam/postProcessing/front/0/front.dat" "$work/$dam$n/postProcessing/front/0/front.dat"
    "$bin/reconstructCloud" -case "$work/$dam$n" -latestTime > /dev/null 2>&1
    check "... reconstructCloud: the serial run's number of points at $end" \
        test "$(grep -ao 'NumberOfPoints="[0-9]*"' "$work/$dam$n/$end/cloud.vtp")" = "$(grep -ao 'NumberOfPoints="[0-9]*"' "$work/$dam/$end/cloud.vtp")"
done
# The 3D dam break, coarse, on 2 ranks: the right one holds dry walls only at the start (the water reaches it).
# Measured: the volume within 2.4e-9 of the serial run's at every step (default tolerances), the same points.
column3=column3
cp -r "$src/tutorials/damBreak3D" "$work/$column3"
sed -i 's/h               0.016;/h               0.024;/' "$work/$column3/system/pointCloudDict"
sed -i 's/^endTime .*/endTime 0.1;/; s/^writeInterval .*/writeInterval 0.05;/' "$work/$column3/system/controlDict"
"$bin/pointCloudGenerate" -case "$work/$column3" -noReport > /dev/null 2>&1
cp -r "$work/$column3" "$work/${column3}p"
"$bin/meshfreeFoam" -case "$work/$column3" > "$work/column3.out" 2>&1
decompose ${column3}p 2 rcb
check "3D: a subdomain of dry walls only" grep -q "processor1: [0-9]* points, 0 of them fluid" "$work/decompose.out"
mpi 2 column3p meshfreeFoam -case "$work/${column3}p" -parallel
check "3D: meshfreeFoam -parallel on 2 ranks runs to the end (got $rc)" test "$rc" -eq 0
check "3D: the serial run's points, and its volume within 1e-8, at every step" \
    awk 'NR == FNR { v[FNR] = $3; n[FNR] = $2; next }
         { d = $3 - v[FNR]; if (d < 0) d = -d; if (d > 1e-8 * v[FNR] || $2 != n[FNR]) bad++ } END { exit bad > 0 || FNR < 10 }' \
    <(monitor $column3) <(monitor ${column3}p)
check "3D: the serial run's volumeBudget, within 1e-6 of the volume at every step" \
    awk 'NR == FNR && !/^#/ { for (c = 2; c <= NF; c++) v[$1, c] = $c; if ($2 > big) big = $2; next }
         !/^#/ { n++; for (c = 2; c <= NF; c++) { d = $c - v[$1, c]; if (d < 0) d = -d; if (d > 1e-6 * big) bad++ } }
         END { exit bad > 0 || n < 10 }' "$work/$column3/postProcessing/budget/0/budget.dat" "$work/${column3}p/postProcessing/budget/0/budget.dat"
# The geometric correction (volumeCorrection { method geometric; boundaryAsks walls; }) on the coarse 3D dam break,
# on 1 rank and decomposed on 2: the rows of own points from each rank's complex, λ of the halo from the owners
# (GeometricCorrection). Every solve to 1e-12 or 1e-13. Measured: the same points, masses and volume to its 9 printed
# digits at every step to t = 0.1 (an earlier state of the code: 1.1e-5 off at 0.1, a decision of the complex falling the
# other way on round-off). Bounds: equal to t = 0.09, 1e-4 after.
geo3=geometric3
cp -r "$src/tutorials/damBreak3D" "$work/$geo3"
sed -i 's/h               0.016;/h               0.024;/' "$work/$geo3/system/pointCloudDict"
sed -i 's/^endTime .*/endTime 0.1;/; s/^writeInterval .*/writeInterval 0.05;/' "$work/$geo3/system/controlDict"
sed -i 's/^representativeMass .*/representativeMass { enabled yes; }/; s/^volumeCorrection .*/volumeCorrection { enabled yes; gamma 0.03; method geometric; boundaryAsks walls; tolerance 1e-12; }/; s/^\( *tolerance *\)1e-6;/\1 1e-13;/' "$work/$geo3/system/gfdmSolution"
printf 'velocity { solver bicgstab; tolerance 1e-13; }\n' >> "$work/$geo3/system/gfdmSolution"
"$bin/pointCloudGenerate" -case "$work/$geo3" -noReport > /dev/null 2>&1
cp -r "$work/$geo3" "$work/${geo3}p"
"$bin/meshfreeFoam" -case "$work/$geo3" > "$work/geometric3.out" 2>&1
check "3D, method geometric: the serial run runs" test $? -eq 0
decompose ${geo3}p 2 rcb
mpi 2 geometric3p meshfreeFoam -case "$work/${geo3}p" -parallel
check "3D, method geometric: meshfreeFoam -parallel on 2 ranks runs to the end (got $rc)" test "$rc" -eq 0
check "... the serial run's points and masses at every step, its volume to its printed digits until t = 0.09, within 1e-4 after" \
    awk 'NR == FNR { v[FNR] = $3; n[FNR] = $2; m[FNR] = $4; next }
         { d = $3 - v[FNR]; if (d < 0) d = -d; if (($1 <= 0.09 && d != 0) || d > 1e-4 * v[FNR] || $2 != n[FNR] || $4 != m[FNR]) bad++ }
         END { exit bad > 0 || FNR < 10 }' <(monitor $geo3) <(monitor ${geo3}p)
# The geometric correction on a drop that two ranks share (tutorials/dropsFalling, to t = 0.02 s, split by
# wallPointWeight 0.05): its PCG needs a symmetric preconditioner, and the case's hybridGaussSeidel smoother is not one
# across ranks (before GeometricCorrection took the symmetric sweeps: every step's solve stopped at a relative
# residual of 0.13, and every correction was skipped). Measured after: 11 iterations a step, none skipped.
fall=dropsSplit
cp -r "$src/tutorials/dropsFalling" "$work/$fall"
rm -rf "$work/$fall"/standard "$work/$fall"/processor*
(cd "$work/$fall" && ./makePlate > /dev/null)
sed -i 's/^endTime .*/endTime 0.02;/' "$work/$fall/system/controlDict"
"$bin/pointCloudGenerate" -case "$work/$fall" -noReport > /dev/null 2>&1
decompose $fall 2 rcb "wallPointWeight 0.05;"
mpi 2 dropsSplit meshfreeFoam -case "$work/$fall" -parallel
check "a drop two ranks share, method geometric: meshfreeFoam -parallel on 2 ranks runs to the end (got $rc)" test "$rc" -eq 0
check "... the drop is shared" awk '/own point-steps per rank/ { exit !($5 > 0) }' "$work/dropsSplit.out"
check "... no step's correction skipped" test "$(grep '^Time' "$work/dropsSplit.out" | grep -c 'skipped so far')" -eq 0
# Injectors: the dam break with drops (discs) released above the water, on 1 rank and decomposed on 2: every rank
# releases the whole drop and keeps the points in its region; the drops' masses (rho V_drop shared by their points'
# volumes) over all ranks. The points, masses and expected volume of every step equal, the volume within 1e-5, to
# t = 0.06 s (two releases). Measured: the volume to its printed digits on 2 ranks; on 4 (by hand, to 0.1 s, three
# releases) equal but for t = 0.05-0.063, up to 1.5e-6 there and decaying, which the dam break without drops does
# not show.
drops=drops
cp -r "$work/$dam" "$work/$drops"
rm -rf "$work/$drops"/processor* "$work/$drops/postProcessing" "$work/$drops"/0.[0-9]* "$work/$drops/cloud.pvd"
sed -i 's/^endTime .*/endTime 0.06;/' "$work/$drops/system/controlDict"
printf 'FoamFile { version 2.0; format ascii; class dictionary; object injectionProperties; }\ninjectors\n{\n    rain { type drops; diameter 0.03; positions ((0.2 0.15) (0.12 0.17) (0.24 0.19)); period 0.04; }\n}\n' \
    > "$work/$drops/constant/injectionProperties"
cp -r "$work/$drops" "$work/${drops}2"
"$bin/meshfreeFoam" -case "$work/$drops" > "$work/dropsSerial.out" 2>&1
check "the serial dam break with drops runs" test $? -eq 0
for n in 2; do
    decompose $drops$n $n rcb
    mpi $n drops$n meshfreeFoam -case "$work/$drops$n" -parallel
    check "drops: meshfreeFoam -parallel on $n ranks runs to the end (got $rc)" test "$rc" -eq 0
    check "... releases in the log" test "$(grep -c 'injected' "$work/drops$n.out")" -ge 1
    check "... the serial run's points, masses and expected volume of every step, its volume within 1e-5" \
        awk 'NR == FNR && !/^#/ { for (c = 2; c <= NF; c++) v[$1, c] = $c; rows++; next }
             !/^#/ { n++; if ($2 != v[$1, 2] || $4 != v[$1, 4] || $6 != v[$1, 6]) bad++
                     d = $3 - v[$1, 3]; if (d < 0) d = -d; if (d > 1e-5 * $3) bad++ }
             END { exit bad > 0 || n != rows || n < 20 }' \
        "$work/$drops/postProcessing/conservation/0/conservation.dat" "$work/$drops$n/postProcessing/conservation/0/conservation.dat"
done
check "... the expected volume grew by the drops" \
    awk '!/^#/ { if (!first) first = $4; last = $4 } END { exit !(last > first * 1.05) }' "$work/$drops/postProcessing/conservation/0/conservation.dat"

# Inflow and outflow: tutorials/openChannel on 2 ranks. With every solver tolerance 1e-13, to t = 0.1 s: the serial
# run's steps and points, the ledger's volume in, the volume to 1e-9 (measured: to the printed digits until
# t = 0.128 s (and 0.189 s with writeInterval 0.1), with inflow layers every step, where a decision of the complex or
# the management falls the other way and the volumes part by 6e-4). At the tutorial's tolerances to
# t = 1 s, when the water has reached the outlet: Σ m̂ = M(0) + in - out to 1e-12 at every step, something left.
open=open
cp -r "$src/tutorials/openChannel" "$work/$open"
sed -i 's/^endTime .*/endTime 0.1;/; s/^writeInterval .*/writeInterval 0.1;/' "$work/$open/system/controlDict"
"$bin/pointCloudGenerate" -case "$work/$open" -noReport > /dev/null 2>&1
"$bin/setCloudFields" -case "$work/$open" > /dev/null 2>&1
cp -r "$work/$open" "$work/${open}Long"
sed -i 's/^endTime .*/endTime 1;/; s/^writeInterval .*/writeInterval 0.5;/' "$work/${open}Long/system/controlDict"
sed -i 's/^\( *tolerance *\)1e-8;/\1 1e-13;/; s/^\( *gamma *0.03;\)/    tolerance 1e-13;\n\1/' "$work/$open/system/gfdmSolution"
printf 'velocity { solver bicgstab; tolerance 1e-13; }\n' >> "$work/$open/system/gfdmSolution"
cp -r "$work/$open" "$work/${open}2"
"$bin/meshfreeFoam" -case "$work/$open" > "$work/openSerial.out" 2>&1
check "the serial open channel runs" test $? -eq 0
decompose ${open}2 2 rcb
mpi 2 open2 meshfreeFoam -case "$work/${open}2" -parallel
check "open channel: meshfreeFoam -parallel on 2 ranks runs to the end (got $rc)" test "$rc" -eq 0
check "... inflow layers in the log" grep -q "  in [1-9]" "$work/open2.out"
check "... the serial run's steps, points and volume in, its volume within 1e-9, at every step" \
    awk 'NR == FNR && !/^#/ { for (c = 2; c <= NF; c++) v[$1, c] = $c; rows++; next }
         !/^#/ { n++; if ($2 != v[$1, 2] || $4 != v[$1, 4]) bad++
                 d = $3 - v[$1, 3]; if (d < 0) d = -d; if (d > 1e-9 * $3) bad++ }
         END { exit bad > 0 || n != rows || n < 50 }' \
    "$work/$open/postProcessing/conservation/0/conservation.dat" "$work/${open}2/postProcessing/conservation/0/conservation.dat"
decompose ${open}Long 2 rcb
mpi 2 openLong meshfreeFoam -case "$work/${open}Long" -parallel
check "open channel to 1 s on 2 ranks runs (got $rc)" test "$rc" -eq 0
check "... Σ m̂ = M(0) + in - out to 1e-12 at every step" \
    awk '!/^#/ { e = $8 < 0 ? -$8 : $8; if (e > 1e-12) bad++; n++ } END { exit bad > 0 || n < 100 }' \
    "$work/${open}Long/postProcessing/conservation/0/conservation.dat"
check "... water left through the outlet" \
    awk '!/^#/ { out = $3 } END { exit !(out > 0) }' "$work/${open}Long/postProcessing/ledger/0/ledger.dat"

# Thin walls (fluidSide both): the dam break against a baffle of zero thickness (an STL plate at x = 0.1 with a
# gap of 2.5 h under it; the cut at the column's edge, x = 0.057, the plate within rank 0's halo), on 1 rank and
# decomposed on 2, every solver tolerance 1e-13, to t = 0.15 s. A point the move took through the plate is put back
# where it started (keepBehindThinWalls, before the halo is renewed: by index); the complex, the stencils, the
# masses' exchange and the merges do not reach through it; a dried point's mass goes to the nearest point on its
# side, found by its owner (FlowSolver::giveToNearest). Measured: the serial run's points, masses and volume to the
# printed digits until t = 0.12 and within 1.5e-9 to 0.134; the water reaches the plate at t = 0.072 and passes under it. This
# case is sensitive to round-off: the serial run itself, with its AMG hierarchies renewed at other steps (written
# every step), parts from the run written every 0.05 s at t = 0.077 (to 0.1 s: 5e-5 of the volume, 0.16 % of the points
# apart), 3 ranks at 0.082, 2 ranks at 0.136 (to 0.15 s: 3.1e-3 and 0.4 %). Bounds: equal to
# 1e-9 until t = 0.075 (the water at the plate), within 1e-2 and 2 % of the points after.
baffle=baffle
cp -r "$work/$dam" "$work/$baffle"
rm -rf "$work/$baffle"/processor* "$work/$baffle/postProcessing" "$work/$baffle"/0.[0-9]* "$work/$baffle/cloud.pvd"
mkdir -p "$work/$baffle/constant/triSurface"
printf 'solid baffle\n  facet normal 1 0 0\n    outer loop\n      vertex 0.1 0.02 -0.05\n      vertex 0.1 0.2 -0.05\n      vertex 0.1 0.2 0.05\n    endloop\n  endfacet\n  facet normal 1 0 0\n    outer loop\n      vertex 0.1 0.02 -0.05\n      vertex 0.1 0.2 0.05\n      vertex 0.1 0.02 0.05\n    endloop\n  endfacet\nendsolid baffle\n' \
    > "$work/$baffle/constant/triSurface/baffle.stl"
sed -i '/^walls$/ { n; s/^($/(\n    { name baffle; shape { type stl; file "baffle.stl"; } fluidSide both; }/ }' "$work/$baffle/system/pointCloudDict"
sed -i 's/^\( *tank *{ type slip; }\)/\1\n    baffle      { type slip; }/' "$work/$baffle/system/gfdmSolution"
"$bin/pointCloudGenerate" -case "$work/$baffle" -noReport > "$work/generateBaffle.out" 2>&1
check "the dam break against a baffle generates" test $? -eq 0
cp -r "$work/$baffle" "$work/${baffle}2"
"$bin/meshfreeFoam" -case "$work/$baffle" > "$work/baffleSerial.out" 2>&1
check "the serial dam break against a baffle runs" test $? -eq 0
check "... points pushed back from the baffle" grep -q "pushed back from walls [1-9]" "$work/baffleSerial.out"
check "... the water passed under it" awk '!/^#/ { x = $2 } END { exit !(x > 0.12) }' "$work/$baffle/postProcessing/front/0/front.dat"
decompose ${baffle}2 2 rcb
mpi 2 baffle2 meshfreeFoam -case "$work/${baffle}2" -parallel
check "baffle: meshfreeFoam -parallel on 2 ranks runs to the end (got $rc)" test "$rc" -eq 0
check "... the serial run's points, masses and volume to 1e-9 until t = 0.075, then within 1e-2 and 2 % of the points" \
    awk 'NR == FNR { v[FNR] = $3; n[FNR] = $2; m[FNR] = $4; next }
         { d = $3 - v[FNR]; if (d < 0) d = -d; dn = $2 - n[FNR]; if (dn < 0) dn = -dn
           if ($1 <= 0.075 && (d > 1e-9 * v[FNR] || dn != 0 || $4 != m[FNR])) bad++
           if (d > 1e-2 * v[FNR] || dn > 0.02 * n[FNR]) bad++ }
         END { exit bad > 0 || FNR < 20 }' <(monitor $baffle) <(monitor ${baffle}2)
check "... points pushed back from the baffle in the decomposed run too" grep -q "pushed back from walls [1-9]" "$work/baffle2.out"
check "... and the water passed under it" awk '!/^#/ { x = $2 } END { exit !(x > 0.12) }' "$work/${baffle}2/postProcessing/front/0/front.dat"

# Restart: the 2-rank run continued from its latest time to 0.25 s.
sed -i 's/^endTime .*/endTime 0.25;/; s/^startFrom .*/startFrom latestTime;/' "$work/${dam}2/system/controlDict"
mpi 2 restart meshfreeFoam -case "$work/${dam}2" -parallel
check "a decomposed run restarts from its latest time (got $rc)" test "$rc" -eq 0
check "... from the processor folders' 0.15" grep -q "Restart from .*processor0/0.15/cloud.vtp" "$work/restart.out"
check "... to the new end" grep -q "^End at t = 0.25" "$work/restart.out"
check "... Σ m̂ unchanged to the printed digits" \
    test "$(monitor ${dam}2 | awk 'NR == 1 { print $4 }')" = "$(monitor ${dam}2 | tail -1 | awk '{ print $4 }')"
# A decomposition for another number of ranks.
printf 'numberOfSubdomains 3;\nmethod rcb;\n' > "$work/${dam}2/system/decomposeCloudDict"
mpi 2 ranks3 meshfreeFoam -case "$work/${dam}2" -parallel
check "a decomposeCloudDict for 3 ranks on 2 exits 1 (got $rc)" test "$rc" -eq 1
check "... naming the key" grep -q "decomposeCloudDict:1: keyword 'numberOfSubdomains'" "$work/ranks3.out"

# Bad input.
app=decomposeCloud
decompose $case 2 rcb
run already
expectFailure already "-force" "processor folders in"
rm "$work/$case/system/decomposeCloudDict"
run noDict
expectFailure noDict "decomposeCloudDict" "decomposeCloud -printDict decomposeCloudDict"
printf 'numberOfSubdomains 2;\nmethod scotch;\n' > "$work/$case/system/decomposeCloudDict"
run badMethod -force
expectFailure badMethod "decomposeCloudDict:2" "rcb rib hsfc"
printf 'numberOfSubdomains 0;\nmethod rcb;\n' > "$work/$case/system/decomposeCloudDict"
run zero -force
expectFailure zero "decomposeCloudDict:1" "numberOfSubdomains"
"$bin/decomposeCloud" -printDict decomposeCloudDict > "$work/print.out" 2>&1
check "-printDict decomposeCloudDict documents the keys" grep -q "wallPointWeight" "$work/print.out"
decompose $case 2 rcb
mpi 2 twoRanks decomposeCloud -case "$work/$case" -force
check "decomposeCloud under mpirun -np 2 fails (got $rc)" test "$rc" -eq 1
check "... saying it runs on one process" grep -q "decomposeCloud on one process" "$work/twoRanks.out"

app=reconstructCloud
rm -rf "$work/$case/processor1/0.01"
run missingTime
expectFailure missingTime "processor1/0.01/cloud.vtp" "a time that every processor folder holds"
mv "$work/$case/processor1" "$work/$case/processor7"
run gap
expectFailure gap "processor1 is missing"
rm -rf "$work/$case"/processor*
run none
expectFailure none "run decomposeCloud first"

app=volumeCheck
decompose $case 2 rcb
mpi 4 ranks volumeCheck -case "$work/$case" -parallel
check "-parallel on 4 ranks for 2 subdomains exits 1 (got $rc)" test "$rc" -eq 1
check "... saying how many ranks" grep -q "as many ranks as processor folders (2 in" "$work/ranks.out"
mpi 2 noFlag volumeCheck -case "$work/$case"
check "mpirun -np 2 without -parallel exits 1 (got $rc)" test "$rc" -eq 1
check "... asking for -parallel" grep -q "keyword '-parallel'" "$work/noFlag.out"
run serialFlag -parallel
expectFailure serialFlag "as many ranks as processor folders"
# One rank's cloud is broken: both ranks stop (no hang), the broken file is named.
printf 'not a cloud' > "$work/$case/processor1/0.01/cloud.vtp"
mpi 2 broken volumeCheck -case "$work/$case" -parallel
check "a broken cloud on one rank stops both (got $rc, 124 is a hang)" test "$rc" -eq 1
check "... naming the file" grep -q "processor1/0.01/cloud.vtp" "$work/broken.out"
mpi 2 brokenMass massReport -case "$work/$case" -parallel
check "massReport: a broken cloud on one rank stops both (got $rc)" test "$rc" -eq 1
rm -rf "$work/$case/processor1/0.02"
mpi 2 times massReport -case "$work/$case" -parallel -time 0.01
check "processor folders of different times stop both (got $rc)" test "$rc" -eq 1
check "... saying so" grep -q "processor folders hold different times" "$work/times.out"
summary
