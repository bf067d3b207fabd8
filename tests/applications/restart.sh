#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Crash safety and restarts (issue 28): a run stopped at a written time and restarted writes, at the later
# times, the very bytes the uninterrupted run writes; a run killed by SIGKILL at many moments (every step
# writes, so many kills land in a write) leaves only complete, readable time folders, and its restarts reach
# endTime with the uninterrupted run's result; a write that fails (a file-size limit) stops the run with the
# system's reason and leaves the last complete time folder as it was.
# Usage: restart.sh SOURCE_DIR BIN_DIR
set -u
src="$1"; bin="$2"
. "$(dirname "$0")/TestFunctions"

# damBreak NAME END WRITECONTROL INTERVAL: the 2D dam break tutorial (masses, correction, reuseSetup 2) with
# its cloud, to END.
damBreak() {
    cp -r "$src/tutorials/damBreak" "$work/$1"
    rm -rf "$work/$1"/[0-9]* "$work/$1"/postProcessing "$work/$1"/log.* "$work/$1"/standard
    sed -i "s/^endTime .*/endTime $2;/; s/^writeControl .*/writeControl $3;/; s/^writeInterval .*/writeInterval $4;/" \
        "$work/$1/system/controlDict"
    "$bin/pointCloudGenerate" -case "$work/$1" -noReport > "$work/$1.generate" 2>&1
}
solve() { # solve NAME [END]: run (to END, if given) and record the exit code in $rc
    [ $# -gt 1 ] && sed -i "s/^endTime .*/endTime $2;/" "$work/$1/system/controlDict"
    "$bin/meshfreeFoam" -case "$work/$1" > "$work/$1.out" 2>&1
    rc=$?
}
same() { cmp -s "$work/$1" "$work/$2"; }
times() { ls "$work/$1" | grep -c '^[0-9][0-9.e+-]*$'; } # times NAME: the complete time folders of a case

# Restart continuity: stopped at 0.1 (or 0.2) and restarted, the run continues bit for bit. Before the fix, a
# restart smoothed the masses once more and the AMG hierarchy of the uninterrupted run was an earlier step's:
# the dam break differed from its first step on (801 against 802 points at 0.15 s).
damBreak whole 0.3 adjustableRunTime 0.1
solve whole
check "the uninterrupted dam break runs (exit $rc)" test "$rc" -eq 0
cp -r "$work/whole" "$work/from01"
rm -rf "$work/from01/0.2" "$work/from01/0.3"
solve from01
check "the restart from 0.1 runs (exit $rc)" test "$rc" -eq 0
check "restarted at 0.1: 0.2/cloud.vtp is the uninterrupted run's, bit for bit" same whole/0.2/cloud.vtp from01/0.2/cloud.vtp
check "restarted at 0.1: 0.3/cloud.vtp is the uninterrupted run's, bit for bit" same whole/0.3/cloud.vtp from01/0.3/cloud.vtp
check "restarted at 0.1: 0.3/uniform/time (time-step history, next id) is the same" same whole/0.3/uniform/time from01/0.3/uniform/time
cp -r "$work/whole" "$work/from02"
rm -rf "$work/from02/0.3"
solve from02
check "restarted at 0.2: 0.3/cloud.vtp is the uninterrupted run's, bit for bit" same whole/0.3/cloud.vtp from02/0.3/cloud.vtp

# Killed at many moments: every other step is written, so kills often land in a write. Each run is killed when one
# or two new time folders have appeared (then it is stepping; its log is buffered, so folders are the signal), after
# a delay of up to 15 ms: 26 runs advance about 150 of the run's 280 steps whatever the machine's speed.
damBreak killed 0.3 timeStep 2
cp -r "$work/killed" "$work/reference"
solve reference
kills=0; broken=0; finished=no
for delay in 0.004 0.012 0 0.015 0.006 0.002 0.01 0.008 0.003 0.014 0.005 0.011 0.001 0.013 0.004 0.009 0.007 0.002 0.012 0 0.01 0.006 0.015 0.003 0.008 0.001; do
    before=$(times killed)
    "$bin/meshfreeFoam" -case "$work/killed" > "$work/killed.kill$kills" 2>&1 &
    pid=$!
    for ((wait = 0; wait < 6000; ++wait)); do
        [ "$(times killed)" -gt $((before + kills % 2)) ] && break
        kill -0 "$pid" 2> /dev/null || break
        sleep 0.005
    done
    sleep "$delay"
    if ! kill -0 "$pid" 2> /dev/null; then
        wait "$pid"
        echo "run $kills ended by itself (exit $?) before its kill: $(tail -1 "$work/killed.kill$kills")"
        finished=yes
        break
    fi
    kill -KILL "$pid"
    wait "$pid" 2> /dev/null
    kills=$((kills + 1))
    # Every time folder the kill left is whole: a cloud and its uniform/time (half-written ones are *.tmp.<pid>).
    for dir in "$work/killed"/[0-9]*; do
        case "$dir" in *.tmp.* | */0) continue ;; esac # 0: the generated start, which has no uniform/time
        if [ ! -s "$dir/cloud.vtp" ] || [ ! -s "$dir/uniform/time" ]; then
            broken=$((broken + 1)); echo "incomplete after kill $kills: $dir"
        fi
    done
done
check "the run was killed at least 20 times before its end (got $kills)" test "$kills" -ge 20
check "the kills' restarts made progress ($(times killed) time folders)" test "$(times killed)" -gt 10
check "no kill left an incomplete time folder ($broken)" test "$broken" -eq 0
solve killed
check "the last restart reaches endTime (exit $rc)" test "$rc" -eq 0
check "the killed run's restarts end at the uninterrupted run's state, bit for bit" \
    same reference/0.3/cloud.vtp killed/0.3/cloud.vtp
check "no temporary file is left after the last restart" test -z "$(find "$work/killed" -name '*.tmp.*')"
"$bin/volumeCheck" -case "$work/killed" -definition delaunayDual > "$work/killed.volumeCheck" 2>&1
check "every time folder of the killed run reads back (volumeCheck over all times)" test $? -eq 0
check "volumeCheck read as many times as the uninterrupted run wrote" test \
    "$(ls -d "$work/killed"/[0-9]* | wc -l)" -eq "$(ls -d "$work/reference"/[0-9]* | wc -l)"

# A file-size limit (as a full disk would): SIGXFSZ is not fatal, the failed write stops the run with the
# system's reason, exit 1, no temporary left, and the last complete time folder unchanged. Open MPI's own
# shared-memory files would pass the limit first: they are moved to memory (PMIx's hash store, no vader).
damBreak limited 0.02 adjustableRunTime 0.01
solve limited 0.01
check "the size-limited case first runs to 0.01 (exit $rc)" test "$rc" -eq 0
cp "$work/limited/0.01/cloud.vtp" "$work/limited.before"
sed -i "s/^endTime .*/endTime 0.02;/" "$work/limited/system/controlDict"
size=$(( $(stat -c %s "$work/limited/0.01/cloud.vtp") / 1024 / 2 ))
(ulimit -f "$size"; PMIX_MCA_gds=hash OMPI_MCA_btl=self "$bin/meshfreeFoam" -case "$work/limited" > "$work/limited.out" 2>&1)
rc=$?
check "a write past the file-size limit exits 1 (got $rc; 153 would be SIGXFSZ)" test "$rc" -eq 1
check "it says the time folder was not written" grep -q "the time folder '.*0.02' was not written" "$work/limited.out"
check "it names the system's reason" grep -q "(File too large)" "$work/limited.out"
check "no half-written 0.02 is left" test ! -e "$work/limited/0.02"
check "no temporary is left" test -z "$(find "$work/limited" -name '*.tmp.*')"
check "the last complete time folder is unchanged" cmp -s "$work/limited.before" "$work/limited/0.01/cloud.vtp"

summary
