#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# STL surfaces as a user brings them: the hydrostatic and 3D dam-break tutorials with their tank as an STL file
# give the analytic tank's figures, and bad STL input stops pointCloudGenerate with one clear message.
# Usage: stl.sh SOURCE_DIR BIN_DIR
set -u
src="$1"; bin="$2"
. "$(dirname "$0")/TestFunctions"
. "$src/etc/StlFunctions"

# withStlTank CASE WALL_LINE STL_ARGS...: a copy of the tutorial whose tank is the STL box of STL_ARGS.
withStlTank() {
    local case="$1" from="$2"; shift 2
    cp -r "$src/tutorials/$case" "$work/$case-stl"
    mkdir -p "$work/$case-stl/constant/triSurface"
    stlBox tank "$@" > "$work/$case-stl/constant/triSurface/tank.stl"
    sed -i "s|$from|shape       { type stl; file \"tank.stl\"; }|" "$work/$case-stl/system/pointCloudDict"
    check "$case-stl uses the STL tank" grep -q 'type stl; file "tank.stl"' "$work/$case-stl/system/pointCloudDict"
}
runCase() { # runCase DIR: pointCloudGenerate and meshfreeFoam, logs in DIR
    (cd "$1" && "$bin/pointCloudGenerate" -case . > log.pointCloudGenerate 2>&1 && "$bin/meshfreeFoam" -case . > log.meshfreeFoam 2>&1)
}

# 1. Still water: the slab z in [-0.05, 0.05] of an STL box is the analytic rectangle, to the bit.
cp -r "$src/tutorials/hydrostatic" "$work/hydrostatic"
withStlTank hydrostatic 'shape       { type box; min (0 0); max (0.5 0.4); }' 0 0 -0.05 0.5 0.4 0.05
for c in hydrostatic hydrostatic-stl; do sed -i 's/^endTime .*/endTime 0.25;/' "$work/$c/system/controlDict"; done
runCase "$work/hydrostatic"; check "hydrostatic runs" test $? -eq 0
runCase "$work/hydrostatic-stl"; check "hydrostatic with the STL tank runs" test $? -eq 0
check "the STL tank's log reports the surface" grep -q "12 triangles, closed, oriented outwards" "$work/hydrostatic-stl/log.pointCloudGenerate"
check "the STL tank gives the same cloud" cmp -s "$work/hydrostatic/0/cloud.vtp" "$work/hydrostatic-stl/0/cloud.vtp"
check "the STL tank gives the same run" cmp -s "$work/hydrostatic/postProcessing/conservation/0/conservation.dat" \
    "$work/hydrostatic-stl/postProcessing/conservation/0/conservation.dat"

# The 2D dam break's tank as an STL slab, to 0.1 s with the volume correction: the same run to the bit.
cp -r "$src/tutorials/damBreak" "$work/damBreak"
withStlTank damBreak 'shape       { type box; min (0 0); max (0.28575 0.2286); }' 0 0 -0.05 0.28575 0.2286 0.05
for c in damBreak damBreak-stl; do sed -i 's/^endTime .*/endTime 0.1;/' "$work/$c/system/controlDict"; done
runCase "$work/damBreak"; check "damBreak runs" test $? -eq 0
runCase "$work/damBreak-stl"; check "damBreak with the STL tank runs" test $? -eq 0
# (Its cloud differs from the analytic tank's in the last bits of corner normals, summed in another order.)
check "the 2D dam break's STL tank gives the same front" cmp -s "$work/damBreak/postProcessing/front/0/front.dat" \
    "$work/damBreak-stl/postProcessing/front/0/front.dat"
# (All but the last column, the mass error at round-off: the masses are summed from other last bits.)
cut7() { awk '{ $NF = ""; print }' "$work/$1/postProcessing/conservation/0/conservation.dat"; }
check "the 2D dam break's STL tank gives the same volumes" test "$(cut7 damBreak)" = "$(cut7 damBreak-stl)"

# 2. The 3D dam break to 0.05 s: front, column and volume as with the analytic tank, within the spread of two
#    clouds (the dry walls' points differ). Measured at 0.05 s (the line this test prints; the same to 8-9 digits
#    with 1, 2 or 3 OpenMP threads and with the pressure tolerance at 1e-7 or 3e-6 instead of 1e-6): front
#    0.0812969 and 0.0813440 m (0.058 %), column 0.1038843 and 0.1038946 m (0.0099 %), volume 3.904408e-4 and
#    3.899812e-4 m^3 (0.118 %); each bound below is 8-9 times that. (To 0.1 s: front 0.13990 and 0.13999 m, column
#    0.0801 and 0.0800 m, volume +3.53 and +3.74 %.)
cp -r "$src/tutorials/damBreak3D" "$work/damBreak3D"
withStlTank damBreak3D 'shape       { type box; min (0 0 0); max (0.28575 0.2286 0.05715); }' 0 0 0 0.28575 0.2286 0.05715
for c in damBreak3D damBreak3D-stl; do sed -i 's/^endTime .*/endTime 0.05;/' "$work/$c/system/controlDict"; done
runCase "$work/damBreak3D"; check "damBreak3D runs" test $? -eq 0
runCase "$work/damBreak3D-stl"; check "damBreak3D with the STL tank runs" test $? -eq 0
last() { tail -n 1 "$work/$1/postProcessing/$2/0/$2.dat" | awk -v c="$3" '{ print $c }'; }
check "the same front (0.5 %)" close "$(last damBreak3D-stl front 2)" "$(last damBreak3D front 2)" 0.005
check "the same column (0.08 %)" close "$(last damBreak3D-stl column 2)" "$(last damBreak3D column 2)" 0.0008
check "the same volume (1 %)" close "$(last damBreak3D-stl conservation 3)" "$(last damBreak3D conservation 3)" 0.01
# The cloud's quality as pointCloudGenerate reports it, against the analytic tank's. Measured: largest empty ball
# / h 0.3881 and packing 1.0515 for both, equal to the four decimals the report prints, so their bound, 0.05 %, is
# 4-10 times that resolution (0.013 % and 0.005 %); wall points 4640 and 4654 (0.30 %), bound 2 %.
quality() { awk -v key="$2" 'index($0, key) { split(substr($0, index($0, key) + length(key)), a, " "); print a[1]; exit }' "$work/$1/log.pointCloudGenerate"; }
for key in "largest empty ball / h" "packing (sum spacing^d/volume)"; do
    check "3D quality '$key' within 0.05 %" close "$(quality damBreak3D-stl "$key")" "$(quality damBreak3D "$key")" 0.0005
done
check "3D wall points within 2 %" close "$(awk '/^ *wall /{ print $2 }' "$work/damBreak3D-stl/log.pointCloudGenerate")" \
    "$(awk '/^ *wall /{ print $2 }' "$work/damBreak3D/log.pointCloudGenerate")" 0.02
echo "3D dam break at 0.05 s: front $(last damBreak3D front 2) / $(last damBreak3D-stl front 2) m, column $(last damBreak3D column 2) /" \
    "$(last damBreak3D-stl column 2) m, volume $(last damBreak3D conservation 3) / $(last damBreak3D-stl conservation 3) m^3 (analytic / STL tank)"
echo "3D clouds: largest empty ball / h $(quality damBreak3D "largest empty ball / h") / $(quality damBreak3D-stl "largest empty ball / h")," \
    "packing $(quality damBreak3D "packing (sum spacing^d/volume)") / $(quality damBreak3D-stl "packing (sum spacing^d/volume)")," \
    "wall points $(awk '/^ *wall /{ print $2 }' "$work/damBreak3D/log.pointCloudGenerate") / $(awk '/^ *wall /{ print $2 }' "$work/damBreak3D-stl/log.pointCloudGenerate")"

# 3. Bad STL input: one FATAL ERROR naming the file and what is wrong, exit 1, never a crash.
bad() { # bad NAME SHAPE_AND_SIDE PATTERN...: a 3D case whose wall is SHAPE_AND_SIDE
    local name="$1" wall="$2"; shift 2
    mkdir -p "$work/$name/system" "$work/$name/constant/triSurface"
    printf 'dimension 3;\nspacing { h 0.05; }\nfluid { type box; min (0 0 0); max (0.2 0.2 0.1); }\nwalls ( { name tank; %s } );\n' \
        "$wall" > "$work/$name/system/pointCloudDict"
    [ -n "${stl:-}" ] && cp "$stl" "$work/$name/constant/triSurface/"
    "$bin/pointCloudGenerate" -case "$work/$name" > "$work/$name.out" 2>&1
    local rc=$?
    check "$name exits 1 (got $rc)" test "$rc" -eq 1
    check "$name prints one FATAL ERROR" test "$(grep -c -- '--> FATAL ERROR' "$work/$name.out")" -eq 1
    local p
    for p in "$@"; do check "$name mentions '$p'" grep -q -- "$p" "$work/$name.out"; done
}
stlPlate plate 0 0 0 0.3 0 0 0 0.3 0 > "$work/plate.stl"
stl="$work/plate.stl" bad openContainer 'shape { type stl; file "plate.stl"; } fluidSide inside;' \
    "plate.stl' is open: 4 boundary edges" "a closed surface for a wall with fluid inside"
stl="" bad missingFile 'shape { type stl; file "tank.stl"; } fluidSide inside;' "constant/triSurface/tank.stl: cannot open"
stlBox tank 0 0 0 0.3 0.3 0.2 | head -n 40 > "$work/tank.stl"
stl="$work/tank.stl" bad truncatedAscii 'shape { type stl; file "tank.stl"; } fluidSide inside;' "tank.stl:41: expected" "truncated"
printf 'binary header%*s' 67 '' > "$work/short.stl"; printf '\x0c\x00\x00\x00' >> "$work/short.stl"; head -c 300 /dev/zero >> "$work/short.stl"
mv "$work/short.stl" "$work/tank.stl"
stl="$work/tank.stl" bad truncatedBinary 'shape { type stl; file "tank.stl"; } fluidSide inside;' "n = 12: 684 bytes), got 384 bytes"
{ stlBox a 0 0 0 0.3 0.3 0.2; stlBox b 0.1 0.1 0.1 0.4 0.4 0.3; } > "$work/tank.stl"
stl="$work/tank.stl" bad selfIntersecting 'shape { type stl; file "tank.stl"; } fluidSide inside;' "does not intersect itself"
stl="$work/tank.stl" bad unknownRegion 'shape { type stl; file "tank.stl"; regions (lid); } fluidSide inside;' "solid names of" "(a b), got 'lid'"
summary
