#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Runs a tutorial's Allrun on a fresh copy of the case, as a user would, and checks what it leaves.
# Usage: tutorials.sh SOURCE_DIR BIN_DIR CASE
set -u
src="$1"; export CONFLUX_BIN="$2"; case="$3"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/tutorials" "$work/etc"
cp -r "$src/tutorials/$case" "$work/tutorials/"
cp "$src/etc/RunFunctions" "$src/etc/StlFunctions" "$work/etc/"
# The dam-break family shares the experiment's tables and validation/compare of tutorials/damBreak.
if [ "$case" != damBreak ] && [ -d "$src/tutorials/damBreak/validation" ]; then
    mkdir -p "$work/tutorials/damBreak" && cp -r "$src/tutorials/damBreak/validation" "$work/tutorials/damBreak/"
fi
cd "$work/tutorials/$case" || exit 1
if [ "$case" = wavemaker ]; then
    # The coarse version: h 0.03 and steps of at most 3 ms instead of 0.02 and 1-2 ms (the tutorial takes about
    # 15 minutes; this one about 8 on a shared machine). Its figures are checked below against its own measured
    # errors.
    sed -i 's/^spacing .*/spacing         { h 0.03; }/' system/pointCloudDict
    sed -i 's/^maxDeltaT .*/maxDeltaT       0.003;/' system/controlDict
fi
if [ "$case" = stirredTank ]; then
    # The coarse version: h 0.025 and steps of at most 4 ms to 1.5 s instead of 0.02, 2 ms and 2 s (the tutorial
    # takes about 2.5 minutes). Its figures are checked below against its own measured values.
    sed -i 's/^spacing .*/spacing         { h 0.025; }/' system/pointCloudDict
    sed -i 's/^maxDeltaT .*/maxDeltaT       0.004;/' system/controlDict
    sed -i 's/^endTime .*/endTime         1.5;/' system/controlDict
fi
if [ "$case" = standingWave ]; then
    # The coarse version: h 0.04, steps of at most 4 ms, two periods (the tutorial: h 0.025, 2 ms, three; about a
    # minute). Its figures are checked below against its own measured values.
    sed -i 's/^spacing .*/spacing         { h 0.04; }/' system/pointCloudDict
    sed -i 's/^maxDeltaT .*/maxDeltaT       0.004;/; s/^endTime .*/endTime         2.4;/' system/controlDict
fi
if [ "$case" = openChannel ]; then
    # The coarse version: h 0.03 instead of 0.02, to the same 6 s (the tutorial takes about 5 minutes for both
    # methods, this one under a minute). Its figures are checked below against its own measured values.
    sed -i 's/^spacing .*/spacing         { h 0.03; }/' system/pointCloudDict
fi
if [ "$case" = dropsFalling ]; then
    # The coarse version: to t = 0.6 s (7 drops: the first ones have slid off the plate into the container) instead
    # of 3 s (the tutorial takes about an hour for both methods). Its figures are checked below against its own
    # measured values.
    sed -i 's/^endTime .*/endTime         0.6;/' system/controlDict
fi
if [ "$case" = screwConveyor ]; then
    # The coarse version: a revolution and a half (to t = 0.1885 s) instead of three (the tutorial takes about 3
    # minutes for both methods side by side). Its figures are checked below against its own measured values.
    sed -i 's/^endTime .*/endTime         0.188495559;/' system/controlDict
fi
if [ "$case" = waterCrossing ]; then
    # The coarse version: h 0.2 instead of 0.135 (four points across the water's depth) and to t = 0.4 s, while the car
    # gathers speed and its bow wave forms (the tutorial takes about 10 minutes for both methods side by side). Its
    # figures are checked below against its own measured values.
    sed -i 's/^spacing .*/spacing         { h 0.2; }/' system/pointCloudDict
    sed -i 's/^endTime .*/endTime         0.4;/' system/controlDict
fi
if [ "$case" = rotatingTank ]; then
    # The coarse version: h 0.025 and to t = 3 s instead of 0.02 and 4 s (the tutorial takes about 5 minutes for both
    # methods; this one under 3). Its figures are checked below against its own measured values.
    sed -i 's/^\( *h  *\)0.02;/\10.025;/' system/pointCloudDict
    sed -i 's/^endTime .*/endTime         3;/' system/controlDict
fi
./Allrun > Allrun.out 2>&1 || { echo "FAILED: Allrun of $case"; cat Allrun.out; cat log.* 2>/dev/null | tail -20; exit 1; }
cat Allrun.out
failures=0
checks=3
for f in 0/cloud.vtp cloud.pvd log.pointCloudGenerate; do
    [ -s "$f" ] || { echo "FAILED: $case left no $f"; failures=$((failures + 1)); }
done
# Cases the solver runs: its log, the conservation monitor, and the case's own acceptance figures.
if [ -f system/controlDict ] && [ -f log.meshfreeFoam ]; then
    checks=$((checks + 2))
    grep -q "^End at t" log.meshfreeFoam || { echo "FAILED: meshfreeFoam did not reach the end"; failures=$((failures + 1)); }
    [ -s postProcessing/conservation/0/conservation.dat ] || { echo "FAILED: no conservation.dat"; failures=$((failures + 1)); }
fi
# below VALUE LIMIT: awk's numeric comparison (works for 1e-05 and the like).
below() { awk -v v="$1" -v l="$2" 'BEGIN { exit !(v + 0 <= l + 0) }'; }
if [ "$case" = hydrostatic ]; then
    # validation-data.md §E with moving points asks the volume within 0.1 %, the surface within 0.1 dx and max |v|
    # within 1e-3 sqrt(g H) = 1.7e-3 m/s; the tutorial's README claims far better, and these bounds hold it. Measured
    # (this test's run, 120 steps): |v|max 1.2e-9 m/s at most over every step (it grows slowly to the end); the
    # volume error of the conservation monitor 1.1e-11 at most (its full-precision column; the Allrun's ratio of
    # the 9-digit volumes prints 0); the surface height the same to the 9 digits of surface.dat (1e-9 m at 0.3 m).
    # Bounds: 1e-8 m/s, 1e-10 and 5e-9 m (the file's resolution: nothing moved at it).
    checks=$((checks + 3))
    dv=$(awk '!/^#/ { if ($5 > m) m = $5 } END { print m + 0 }' postProcessing/conservation/0/conservation.dat)
    dh=$(awk '/largest surface-height change/ { print $4 }' Allrun.out)
    vmax=$(awk '/^Time =/ { for (i = 1; i <= NF; i++) if ($i == "|v|max" && $(i + 1) + 0 > v) v = $(i + 1) + 0 } END { print v + 0 }' log.meshfreeFoam)
    below "${dv:-1}" 1e-10 || { echo "FAILED: volume error $dv > 1e-10"; failures=$((failures + 1)); }
    below "${dh:-1}" 5e-9 || { echo "FAILED: surface-height change $dh > 5e-9 m"; failures=$((failures + 1)); }
    below "${vmax:-1}" 1e-8 || { echo "FAILED: max |v| $vmax > 1e-8 m/s"; failures=$((failures + 1)); }
    echo "hydrostatic: largest volume error $dv, surface change $dh m, largest |v| $vmax m/s"
fi
if [ "$case" = adaptiveRefinement ]; then
    # Paper §7.1 (issue 5): the points about double and return; |V - 0.7|/0.7 and |M - 7|/7 within 0.5 % (the
    # paper's goal 0.1 %) at every written time. Measured 3.9e-4, 4.3e-4 over every step, and 3.2e-4 (the mass error
    # is the volume of the first step, 0.70022, times rho, carried exactly): bounds 2e-3 and 1e-3, within 10x of the
    # README's figures. Max |v| within 1e-3 sqrt(g H) = 2.62e-3 m/s (measured 2.1e-3). N measured 2890 -> 5834 -> 2843.
    checks=$((checks + 5))
    read -r nUp nEnd < <(awk '/^points N at start/ { gsub(/[(]/, ""); print $10, $16 }' Allrun.out)
    ev=$(awk '/largest volume error/ { print $10 }' Allrun.out)
    em=$(awk '/largest mass error/ { print $10 }' Allrun.out)
    vmax=$(awk '/^largest \|v\|/ { print $3 }' Allrun.out)
    below 1.8 "${nUp:-0}" || { echo "FAILED: N grew to only $nUp x the start (not doubled)"; failures=$((failures + 1)); }
    below "${nEnd:-9}" 1.1 && below 0.9 "${nEnd:-0}" ||
        { echo "FAILED: N at the end is $nEnd x the start (not returned)"; failures=$((failures + 1)); }
    below "${ev:-1}" 2e-3 || { echo "FAILED: volume error $ev > 2e-3"; failures=$((failures + 1)); }
    below "${em:-1}" 1e-3 || { echo "FAILED: mass error $em > 1e-3"; failures=$((failures + 1)); }
    below "${vmax:-1}" 2.62e-3 || { echo "FAILED: max |v| $vmax > 2.62e-3 m/s"; failures=$((failures + 1)); }
    echo "adaptiveRefinement: N peak $nUp x, end $nEnd x the start, volume error $ev, mass error $em, max |v| $vmax m/s"
fi
# budgetCloses RUN METHOD: the volumeBudget of RUN closes, volume(end) = volume(0) + movement + management +
# correction (to the file's 9 digits), and a standard-method run has no correction.
budgetCloses() {
    checks=$((checks + 1))
    local closure correction
    read -r closure correction < <(awk 'NR == 2 { split($0, a, "volume = "); split(a[2], b, " "); v0 = b[1] }
        !/^#/ { r = $2 - v0 - $3 - $4 - $5; c = $5 } END { print (r < 0 ? -r : r) / v0, c }' \
        "$1"/postProcessing/budget/0/budget.dat)
    below "${closure:-1}" 1e-7 || { echo "FAILED: the volume budget of $1 does not close ($closure)"; failures=$((failures + 1)); }
    if [ "$2" = standard ] && ! { below "${correction:-1}" 0 && below 0 "${correction:--1}"; }; then
        echo "FAILED: the standard run's budget in $1 has a correction ($correction)"; failures=$((failures + 1))
    fi
}
if [ "$case" = damBreak ]; then
    # The volume-corrected run (issues 4 and 5): Martin & Moyce within the bounds, nearly at rest at 3 s,
    # the volume restored and the representative mass exact. Bounds: the worst of the five seeds with this
    # movement rule (secondOrder) in tests/benchmark/damBreakStudy at this resolution, with a margin, since
    # the run is chaotic and another CPU (libm, BLAS kernels) may give another trajectory: front 0.042,
    # column 0.040, kinetic energy 0.011, volume error at 3 s 0.0021 (with FluidComplex::update after point
    # management, whose other summation order of the point volumes gives other trajectories; before it
    # 0.042, 0.039, 0.0095 and 0.0024; before closingAlpha 0.45 and surface-keeping merges 0.037, 0.046,
    # 0.0087 and 0.0034, and with the pressure tolerance 1e-8 0.045, 0.047, 0.030 and 0.0067). The volume at 3 s
    # is held to 1.5 times the README's 0.67 % (the worst of its 20 runs, seed 1 second order, after the viscous
    # predictor's free-surface rows took dv/dn = 0: 0.4 % before, 2 % before issue 28) and the mass to 5 times its
    # 1e-15 (1e-10 before). Measured (seed 1, this test): 6.7e-3 and 9.5e-16 (8.6e-4 and 5.4e-16 before).
    checks=$((checks + 5))
    front=$(awk '/frontMaxDeviation/ { print $2; exit }' Allrun.out)
    column=$(awk '/columnMaxDeviation/ { print $2; exit }' Allrun.out)
    ke=$(awk '!/^#/ { if (!n++) p0 = $3; k = $2; p = $3 } END { print k / (p0 - p) }' postProcessing/energy/0/energy.dat)
    read -r dv dm < <(awk '!/^#/ { v = $5; m = $8 } END { print v, m }' postProcessing/conservation/0/conservation.dat)
    below "${front:-1}" 0.065 || { echo "FAILED: front deviation $front > 0.065"; failures=$((failures + 1)); }
    below "${column:-1}" 0.06 || { echo "FAILED: column deviation $column > 0.06"; failures=$((failures + 1)); }
    below "${ke:-1}" 0.05 || { echo "FAILED: kinetic energy at 3 s $ke > 5 % of the potential energy released"; failures=$((failures + 1)); }
    below "${dv:-1}" 0.01 || { echo "FAILED: volume error at 3 s $dv > 0.01"; failures=$((failures + 1)); }
    below "${dm:-1}" 5e-15 || { echo "FAILED: mass error at 3 s $dm > 5e-15"; failures=$((failures + 1)); }
    echo "damBreak: front $front, column $column, kinetic energy $ke, volume error $dv, mass error $dm"
    budgetCloses . corrected
    budgetCloses standard standard
fi
if [ "$case" = damBreak3D ]; then
    # Issue 4: the 3D dam break runs past the far-wall impact (t = 0.21 s; the generic check above: it reached
    # endTime without NaN or a failed solve). Front bound: 0.030 measured (seed 1; seeds 2-4: 0.020-0.022;
    # up to 0.073 before the water-line rows of the hydrostatic system were pinned and the interior points
    # took the linear fit's pressure gradient), with a margin for other trajectories. Column: 0.030 measured
    # (seeds 2-4: 0.028-0.033; 0.15-0.27 before the surface-gap fix below and c_W 6.25), judged against the
    # 2D bound 0.05 with a margin.
    checks=$((checks + 3))
    front=$(awk '/frontMaxDeviation/ { print $2; exit }' Allrun.out)
    column=$(awk '/columnMaxDeviation/ { print $2; exit }' Allrun.out)
    below "${column:-1}" 0.08 || { echo "FAILED: column deviation $column > 0.08"; failures=$((failures + 1)); }
    far=$(awk '!/^#/ { if ($2 > m) m = $2 } END { print m }' postProcessing/front/0/front.dat)
    below "${front:-1}" 0.1 || { echo "FAILED: front deviation $front > 0.1"; failures=$((failures + 1)); }
    below 0.27 "${far:-0}" || { echo "FAILED: the front reached x = $far m, not the far wall (0.286 m)"; failures=$((failures + 1)); }
    # The standard method loses volume (the README: 15-17 % by 0.25 s, seeds 1-4; bound 25 %), but the fluid must
    # not grow: new surface points at the circumcentres of obtuse open faces, outside the fluid, grew it by 19-122 %
    # by 0.2 s. Now it exceeds its start by 2.3-3.6 % at most (seeds 1-4; bound 6 %, 10 % before issue 28).
    checks=$((checks + 2))
    read -r growth loss < <(awk '!/^#/ { g = $3 / $4 - 1; if (g > m) m = g } END { print m + 0, -g }' \
        postProcessing/conservation/0/conservation.dat)
    below "$growth" 0.06 || { echo "FAILED: the 3D fluid grew by $growth of its volume"; failures=$((failures + 1)); }
    below "${loss:-1}" 0.25 || { echo "FAILED: the 3D fluid lost $loss of its volume by its end"; failures=$((failures + 1)); }
    echo "damBreak3D: front $front, column $column, furthest front $far m, largest volume growth $growth, lost by the end $loss"
    budgetCloses . standard
fi
if [ "$case" = movingTank ]; then
    # validation-data §K (issue 23): the tank accelerating at a = 1 m/s^2 tilts the surface to a/g within 2 % (after
    # the ramp, averaged over the sloshing it leaves), volume within 0.5 % without correction. Measured: -1.2 %,
    # 4.6e-3 (the slope and the volume of this chaotic little slosh move by about 1 % and 2e-3 with the table's
    # length or h).
    checks=$((checks + 2))
    slope=$(awk '/^mean surface slope/ { for (i = 2; i <= NF; i++) if ($i == "%)") { v = $(i - 1) + 0; print (v < 0 ? -v : v) } }' Allrun.out)
    dv=$(awk '/largest volume change/ { print $4 }' Allrun.out)
    below "${slope:-100}" 2 || { echo "FAILED: surface slope $slope % off a/g (> 2 %)"; failures=$((failures + 1)); }
    below "${dv:-1}" 5e-3 || { echo "FAILED: volume change $dv > 5e-3"; failures=$((failures + 1)); }
    echo "movingTank: slope off a/g by $slope %, largest volume change $dv"
fi
if [ "$case" = movingTank3D ]; then
    # The turning cylinder on the accelerating carriage: the surface tilts to a/g within 2 % (measured -1.13 %; -0.8 %
    # before the projection took the turning walls' acceleration), the water does not turn (slip: the swirl 0.05 m off
    # the axis measured 3.2e-3 m/s, 0.3 % of the wall's speed; bound 2 %, within 10x of it; 5 % before issue 28) and
    # follows the carriage (1.75e-3 m/s; bound 0.02). The standard method's 3D volume grows here (1.44 % by 2.5 s,
    # 1.15 % before; bound 3 %).
    checks=$((checks + 4))
    slope=$(awk '/^mean surface slope/ { for (i = 2; i <= NF; i++) if ($i == "%)") { v = $(i - 1) + 0; print (v < 0 ? -v : v) } }' Allrun.out)
    read -r carriage swirl < <(awk '/^water on the axis/ { for (i = 1; i <= NF; i++) if ($i == "m/s;") c = $(i - 1); else if ($i == "m/s") s = $(i - 1); print c, s }' Allrun.out)
    dv=$(awk '/largest volume change/ { print $4 }' Allrun.out)
    below "${slope:-100}" 2 || { echo "FAILED: surface slope $slope % off a/g (> 2 %)"; failures=$((failures + 1)); }
    below "${swirl:-1}" 0.024 || { echo "FAILED: the water turns at $swirl m/s (> 2 % of the wall's 1.2 m/s)"; failures=$((failures + 1)); }
    below "${carriage:-1}" 0.02 || { echo "FAILED: the water leaves the carriage at $carriage m/s"; failures=$((failures + 1)); }
    below "${dv:-1}" 0.03 || { echo "FAILED: volume change $dv > 0.03"; failures=$((failures + 1)); }
    echo "movingTank3D: slope off a/g by $slope %, swirl $swirl m/s, against the carriage $carriage m/s, volume change $dv"
fi
if [ "$case" = standingWave ]; then
    # The wave is in the initial velocity (setCloudFields), the paper's method on: linear theory's period within 3 %
    # (measured +0.31 %), the first period's amplitude within 5 % (measured +0.6 %), the volume within 0.5 %
    # (measured 1.6e-3); the start's projection leaves the analytic field within 10 % (measured 2.7e-3 of 0.058 m/s,
    # at a surface point beside a wall).
    checks=$((checks + 4))
    period=$(awk '/^standing wave:/ { for (i = 1; i <= NF; i++) if ($i == "%)") { v = substr($(i - 1), 2) + 0; print (v < 0 ? -v : v) } }' Allrun.out)
    amplitude=$(awk '/^amplitude:/ { for (i = 1; i <= NF; i++) if ($i == "and") { v = substr($(i - 2), 2) + 0; print (v < 0 ? -v : v) } }' Allrun.out)
    dv=$(awk '/largest volume change/ { print $4 }' Allrun.out)
    change=$(awk '/^Initial velocity/ { for (i = 1; i <= NF; i++) if ($i == "up" && $(i + 1) == "to") last = $(i + 2); print last }' Allrun.out)
    below "${period:-100}" 3 || { echo "FAILED: period $period % off linear theory (> 3 %)"; failures=$((failures + 1)); }
    below "${amplitude:-100}" 5 || { echo "FAILED: first amplitude $amplitude % off (> 5 %)"; failures=$((failures + 1)); }
    below "${dv:-1}" 5e-3 || { echo "FAILED: volume change $dv > 5e-3"; failures=$((failures + 1)); }
    below "${change:-1}" 6e-3 || { echo "FAILED: the start's projection changed the wave's velocity by $change m/s (> 6e-3)"; failures=$((failures + 1)); }
    echo "standingWave: period off by $period %, first amplitude off by $amplitude %, volume change $dv, projection change $change m/s"
fi
if [ "$case" = wavemaker ]; then
    # The coarse version (above) of Biesel's wave heights at the two periods; the tutorial's own figures (h 0.02,
    # within 5 %) are in its README. Measured -9.2 % (T = 0.8 s) and -10.0 % (T = 1.2 s) while the AMG hierarchy was
    # re-used across written times, -15.3 % and -7.9 % since it is set up afresh after each (for restarts that continue
    # bit for bit; nothing else differs): at this coarse h the wave height moves by 6 % with perturbations at the
    # solver's tolerance (merges and fills then fall otherwise), on top of the second-order movement's damping of about
    # πωΔt/2 a period. Bounds 20 %: the two samples' spread with a margin. The standard method's volume grows under
    # the waves (measured 1.0 % and 0.8 %; bound 2 %).
    checks=$((checks + 2))
    read -r short long < <(awk '/^wave height/ { gsub(/%/, ""); v = $NF; printf "%s ", (v < 0 ? -v : v) }' Allrun.out)
    below "${short:-100}" 20 || { echo "FAILED: T = 0.8 s wave height $short % off Biesel"; failures=$((failures + 1)); }
    below "${long:-100}" 20 || { echo "FAILED: T = 1.2 s wave height $long % off Biesel"; failures=$((failures + 1)); }
    checks=$((checks + 1))
    dv=$(awk '!/^#/ { v = $5; if (v > m) m = v } END { print m + 0 }' postProcessing/conservation/0/conservation.dat long/postProcessing/conservation/0/conservation.dat)
    below "$dv" 2e-2 || { echo "FAILED: volume error $dv > 2e-2"; failures=$((failures + 1)); }
    echo "wavemaker (coarse): wave heights off Biesel by $short % (T = 0.8 s) and $long % (T = 1.2 s), largest volume error $dv"
fi
if [ "$case" = stirredTank ]; then
    # The four-bladed paddle (an STL surface written by makePaddle, a solid body turning at 4 rad/s) sets the water
    # turning and raises the surface at the wall above that at the axis. The coarse version (above), seeds 1-3:
    # swirl at r = 0.085 m 0.037, 0.040 and 0.013 m/s (the paddle's tip 0.28 m/s; bound: it turns the paddle's
    # way), rise wall - axis 1.4, 4.1 and 3.5 mm (solid-body rotation 5.2 mm; bound: the wall stands higher), largest
    # volume change 4.4, 4.0 and 4.2 % (the moving blades lose or gain volume with the movement, more with longer
    # steps: the tutorial itself loses 10.9 % by 2 s; bound 8 %). Since the projection takes the paddle's acceleration
    # (seed 1): swirl 0.030 m/s, rise 4.6 mm, volume change 4.6 % (the tutorial gains 10.2 % by 2 s).
    checks=$((checks + 3))
    dv=$(awk '/^points in the solver/ { for (i = 1; i <= NF; i++) if ($i == "largest") { v = $(i + 1) + 0; print (v < 0 ? -v : v) } }' Allrun.out)
    rise=$(awk '/^rise wall - axis/ { print $10 }' Allrun.out)
    swirl=$(awk '/^swirl at r/ { print $12 }' Allrun.out)
    below 0.005 "${swirl:--1}" || { echo "FAILED: swirl at r = 0.085 m $swirl m/s (< 0.005: the paddle does not turn the water)"; failures=$((failures + 1)); }
    below 0 "${rise:--1}" || { echo "FAILED: rise wall - axis $rise mm (not above the axis)"; failures=$((failures + 1)); }
    below "${dv:-1}" 0.08 || { echo "FAILED: volume change $dv > 0.08"; failures=$((failures + 1)); }
    echo "stirredTank (coarse): swirl $swirl m/s, rise $rise mm, largest volume change $dv"
    budgetCloses . standard
fi
if [ "$case" = dropsFalling ]; then
    # Issue 25 (coarse, to 0.6 s): 7 drops released (t = 0, 0.1, ..., 0.6), each the generator's 588-point drop,
    # the expected volume 7 V_drop exactly, the ledger closed (Allrun's massReport -tolerance 1e-12 and the
    # conservation monitor's mass error), no spurious speeds (the drops hit the plate at about 2.5 m/s; before the
    # viscous rows that are far from diagonally dominant were held, single surface points reached 28 m/s, 700 with
    # the correction). Measured (this test's run): |v|max 2.6 and 3.0 m/s; eps_V at 0.6 s 1.35e-3 (largest 2.5e-2)
    # corrected (the geometric correction with gamma 0.1; with the GFDM displacement at gamma 0.03 it was 3.6e-2,
    # largest 7.3e-2), 2.4e-2 (largest 0.16) standard; mass error 3.9e-15 at most. Bounds: twice those, the drops'
    # impact being chaotic, but for the corrected eps_V at 0.6 s, a single step's value, twice the worst step of
    # 0.5-0.7 s in four full runs (seeds 1-3 and the tutorial's: 1.1e-2; 0.6e-3 to 4.0e-3 at 0.6 s itself), and
    # 0.06 for its largest (2.8e-2 in those runs); 8 m/s; 1e-13. Both stay below the GFDM displacement's figures.
    checks=$((checks + 7))
    vDrop7=$(awk 'BEGIN { printf "%.15g", 7 * atan2(0, -1) / 6 * 0.15^3 }')
    read -r expected eps epsMax dm < <(awk '!/^#/ { v = $4; e = $5; if ($5 > m) m = $5; if ($8 > d) d = $8 } END { print v, e, m, d }'         postProcessing/conservation/0/conservation.dat)
    read -r epsS epsMaxS < <(awk '!/^#/ { e = $5; if ($5 > m) m = $5 } END { print e, m }' standard/postProcessing/conservation/0/conservation.dat)
    perDrop=$(awk '!/^#/ { print $2; exit }' postProcessing/conservation/0/conservation.dat)
    vmax() { grep '^Time' "$1" | awk '{ for (i = 1; i < NF; i++) if ($i == "|v|max" && $(i + 1) > m) m = $(i + 1) } END { print m + 0 }'; }
    v1=$(vmax log.meshfreeFoam); v2=$(vmax standard/log.meshfreeFoam)
    close=$(awk -v a="$expected" -v b="$vDrop7" 'BEGIN { d = (a - b) / b; print (d < 0 ? -d : d) }')
    below "$close" 1e-8 || { echo "FAILED: volumeExpected $expected, not 7 V_drop = $vDrop7 (to the 9 digits of the file)"; failures=$((failures + 1)); }
    [ "$perDrop" = 588 ] || { echo "FAILED: $perDrop points in the first drop, not the generator's 588"; failures=$((failures + 1)); }
    below "${dm:-1}" 1e-13 || { echo "FAILED: mass error $dm > 1e-13"; failures=$((failures + 1)); }
    below "${v1:-99}" 8 || { echo "FAILED: |v|max $v1 m/s (corrected) > 8"; failures=$((failures + 1)); }
    below "${v2:-99}" 8 || { echo "FAILED: |v|max $v2 m/s (standard) > 8"; failures=$((failures + 1)); }
    below "${eps:-1}" 0.022 && below "${epsMax:-1}" 0.06 ||
        { echo "FAILED: corrected eps_V $eps (largest $epsMax) > 0.022 (0.06)"; failures=$((failures + 1)); }
    below "${epsS:-1}" 0.048 && below "${epsMaxS:-1}" 0.33 ||
        { echo "FAILED: standard eps_V $epsS (largest $epsMaxS) > 0.048 (0.33)"; failures=$((failures + 1)); }
    echo "dropsFalling (coarse): volumeExpected $expected, eps_V $eps (largest $epsMax) corrected, $epsS ($epsMaxS) standard, |v|max $v1 and $v2 m/s, mass error $dm"
fi
if [ "$case" = openChannel ]; then
    # Issue 25 (coarse): the ledger closes (Allrun's massReport -tolerance 1e-12 stops it otherwise); over the last
    # second what leaves matches what enters and the volume in the channel is steady; the volume follows the ledger.
    # Measured (this test's run, h 0.03, 5-6 s): outflow against inflow +0.15 % and -12.8 %, the volume within
    # 0.25 % and 0.50 % of its mean, the volume error at most 1.35e-2 and 0.48 over the run (corrected, standard: the
    # standard method's volume falls short of what the ledger says stayed, as it loses volume while the stream
    # flows). Bounds: about three times the corrected figures, and the standard method's with a margin.
    checks=$((checks + 6))
    for run in corrected standard; do
        if [ "$run" = corrected ]; then RATE=0.5; DEV=0.8; ERR=0.04; else RATE=20; DEV=1.5; ERR=0.8; fi
        read -r rate deviation error < <(awk -v m="$run" '$0 == "== volume-corrected method" { on = m == "corrected" }
            $0 == "== standard method" { on = m == "standard" }
            on && /^over t/ { r = $(NF - 1); gsub(/[(+]/, "", r) } on && /^volume over/ { d = $10; e = $NF }
            END { r = r < 0 ? -r : r; print r, d, e }' Allrun.out)
        echo "openChannel (coarse, $run): outflow against inflow ${rate} %, volume deviation ${deviation} %, volume error ${error}"
        below "${rate:-99}" "$RATE" || { echo "FAILED: $run outflow differs from the inflow by $rate % > $RATE %"; failures=$((failures + 1)); }
        below "${deviation:-99}" "$DEV" || { echo "FAILED: $run volume deviates by $deviation % > $DEV %"; failures=$((failures + 1)); }
        below "${error:-1}" "$ERR" || { echo "FAILED: $run volume error $error > $ERR"; failures=$((failures + 1)); }
    done
fi
if [ "$case" = screwConveyor ]; then
    # Issue 30 (coarse, 1.5 revolutions): the ledger closes (Allrun's massReport -tolerance 1e-12 stops it otherwise),
    # the corrected run keeps the volume that entered while the standard one loses it where the flight passes the
    # casing, and the corrected material gets further to the right. Measured (the tutorial's run to 1.5 revolutions,
    # and a second run of the same settings): the corrected volume 0.84 % and 0.71 % below what entered at the end,
    # at most 2.7 % and 2.8 % in any step; the standard one 27.5 % below (the paper: all of it lost in two or three
    # revolutions); fronts 0.061 m against 0.046 m. Since the projection takes the turning screw's acceleration
    # (tutorials/rotatingTank): 0.88 % and 2.23 % corrected, 36.3 % standard, fronts 0.060 and 0.046 m. Bounds: about three times the corrected figures (the flow is
    # chaotic at the flight's edge), and half the standard loss.
    checks=$((checks + 4))
    read -r last largest < <(awk '$0 == "== volume-corrected method" { on = 1 } $0 == "== standard method" { on = 0 }
        on && /^volume against/ { l = $10; m = $13; gsub(/[(%+-]/, "", l); gsub(/[(%+-]/, "", m); print l, m }' Allrun.out)
    read -r lastS largestS < <(awk '$0 == "== standard method" { on = 1 }
        on && /^volume against/ { l = $10; m = $13; gsub(/[(%+-]/, "", l); gsub(/[(%+-]/, "", m); print l, m }' Allrun.out)
    front=$(awk '!/^#/ { x = $2 } END { print x }' postProcessing/front/0/front.dat)
    frontS=$(awk '!/^#/ { x = $2 } END { print x }' standard/postProcessing/front/0/front.dat)
    echo "screwConveyor (coarse): volume against the ledger ${last} % at the end, largest ${largest} % (corrected); ${lastS} %, ${largestS} % (standard); fronts $front and $frontS m"
    below "${last:-99}" 2.5 || { echo "FAILED: corrected volume ${last} % off the ledger at the end > 2.5 %"; failures=$((failures + 1)); }
    below "${largest:-99}" 8 || { echo "FAILED: corrected volume ${largest} % off the ledger at most > 8 %"; failures=$((failures + 1)); }
    below 12 "${lastS:-0}" || { echo "FAILED: the standard run lost ${lastS} % (< 12 %: it kept what the paper says it loses)"; failures=$((failures + 1)); }
    below "${frontS:-1}" "${front:-0}" || { echo "FAILED: the corrected front $front m is behind the standard one ($frontS m)"; failures=$((failures + 1)); }
fi
if [ "$case" = waterCrossing ]; then
    # Issue 30 (coarse, to 0.4 s): the ledger closes (Allrun's massReport -tolerance 1e-12 stops it otherwise), the water
    # under the car and everywhere else (regions that ride with the car) add up to the total at every written time, the
    # corrected volume stays near the start's, the water rises under the car, and no point runs away (the wheels' rims
    # move at twice the car's speed). Measured (this test's run): the regions add up to 1.7e-9 (the 9 digits of
    # mass.dat), the volume change at 0.4 s -0.86 % corrected and -5.56 % standard, the water in the car's footprint
    # up to z = 0.345 m (the underbody at 0.25 m), |v|max 6.0 m/s (the rims); since the projection takes the turning
    # wheels' acceleration, 2.0e-9, -0.73 %, -5.28 %, 0.337 m and 6.0 m/s; with the geometric correction (the case's
    # `method geometric; boundaryAsks walls;`) 1.7e-9, -0.17 %, -5.28 %, 0.343 m and 6.0 m/s. Bounds: about three times
    # the corrected change and below the standard one's; above the underbody; twice the rims' speed.
    checks=$((checks + 6))
    sum=$(awk '/^regions: under the car/ { print $(NF - 3) }' Allrun.out)
    read -r change changeS < <(awk '/^volume change at/ { v = $8; gsub(/[%+-]/, "", v); printf "%s ", v } END { print "" }' Allrun.out)
    rise=$(awk '/^the water rose under the car/ { print $10; exit }' Allrun.out)
    vmax() { grep '^Time' "$1" | awk '{ for (i = 1; i < NF; i++) if ($i == "|v|max" && $(i + 1) > m) m = $(i + 1) } END { print m + 0 }'; }
    v1=$(vmax log.meshfreeFoam)
    echo "waterCrossing (coarse): regions add up to ${sum}, volume change ${change} % (corrected) ${changeS} % (standard), water under the car up to z = ${rise} m, |v|max ${v1} m/s"
    below "${sum:-1}" 1e-8 || { echo "FAILED: the regions' masses miss the total by ${sum}"; failures=$((failures + 1)); }
    below "${change:-99}" 0.6 || { echo "FAILED: corrected volume change ${change} % > 0.6 %"; failures=$((failures + 1)); }
    below 0.28 "${rise:-0}" || { echo "FAILED: the water under the car rose only to ${rise} m (< 0.28)"; failures=$((failures + 1)); }
    below "${v1:-99}" 12 || { echo "FAILED: |v|max ${v1} m/s > 12"; failures=$((failures + 1)); }
    below "${change:-99}" "${changeS:-0}" || { echo "FAILED: the corrected run changed its volume more than the standard one (${change} % against ${changeS} %)"; failures=$((failures + 1)); }
    [ -s volume.png ] || { echo "FAILED: no volume.png"; failures=$((failures + 1)); }
fi
if [ "$case" = rotatingTank ]; then
    # Issue 23 (validation-data §K): the water spun up to the forced vortex, its surface heights (each radius zeroed at
    # rest) over the last second against the paraboloid, with the paper's method. Measured (this coarse run): largest
    # error of the mean heights 2.5 % of the rise (the tutorial, h 0.02 to 4 s: 2.3 %), corrected volume change at
    # most 0.21 %, the standard's +29 % (before the projection took the turning wall's acceleration the standard run
    # filled the tank and stopped at 1.8 s). Bounds: 4 % (the acceptance is 3 % for the tutorial), 1 %, and the
    # standard above the corrected.
    checks=$((checks + 4))
    heights=$(awk '/^largest error of the mean heights/ { print $7; exit }' Allrun.out)
    read -r dv dvS < <(awk '/^volume change: largest/ { v = $4; sub(",", "", v); v += 0; printf "%s ", (v < 0 ? -v : v) } END { print "" }' Allrun.out)
    echo "rotatingTank (coarse): largest height error ${heights} % of the rise, volume change ${dv} (corrected) ${dvS} (standard)"
    below "${heights:-99}" 4 || { echo "FAILED: surface heights ${heights} % of the rise off the paraboloid (> 4 %)"; failures=$((failures + 1)); }
    below "${dv:-1}" 0.01 || { echo "FAILED: corrected volume change ${dv} > 0.01"; failures=$((failures + 1)); }
    below "${dv:-1}" "${dvS:-0}" || { echo "FAILED: the corrected volume changed more than the standard one (${dv} against ${dvS})"; failures=$((failures + 1)); }
    [ -s surface.png ] || { echo "FAILED: no surface.png"; failures=$((failures + 1)); }
fi
./Allclean
[ -e 0 ] && { echo "FAILED: Allclean left 0/"; failures=$((failures + 1)); }
[ -e standard ] && { echo "FAILED: Allclean left standard/"; failures=$((failures + 1)); }
[ -e long ] && { echo "FAILED: Allclean left long/"; failures=$((failures + 1)); }
echo "$((checks + 1 - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
