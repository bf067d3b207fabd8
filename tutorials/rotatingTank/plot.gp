# SPDX-License-Identifier: GPL-3.0-or-later
# The spin-up: the rise of the surface from the axis to r = 0.08 m against the forced vortex's, the volume, and
# the surface over the last second against the paraboloid; both methods.   gnuplot plot.gp -> surface.png
set terminal pngcairo size 1400,450 noenhanced
set grid
set output 'surface.png'
set multiplot layout 1,3 title 'Tank spinning up to 6 rad/s: the surface becomes the paraboloid z_c + omega^2 r^2 / (2 g)'
g = 9.81; w = 6
# the mean of the four lines at r = 0.08 m less the axis's height, each zeroed at the first step (validation/paraboloid)
rise(f) = sprintf("< awk '!/^#/ { d = ($15 + $16 + $17 + $18) / 4 - $2; if (!n++) d0 = d; print $1, d - d0 }' %s", f)
set xlabel 't [s]'
set ylabel 'z(0.08 m) - z(0) [m]'
set key bottom right
plot rise('postProcessing/surface/0/surface.dat') using 1:2 with lines lw 2 title 'corrected', \
     rise('standard/postProcessing/surface/0/surface.dat') using 1:2 with lines lw 1 title 'standard', \
     w*w*0.08**2/(2*g) with lines dt 2 lw 2 title 'omega^2 r^2 / (2 g), 6 rad/s'
set ylabel 'V / V_0 - 1'
set key top left
plot 'postProcessing/conservation/0/conservation.dat' using 1:($3/$4-1) with lines lw 2 title 'corrected', \
     'standard/postProcessing/conservation/0/conservation.dat' using 1:($3/$4-1) with lines lw 1 title 'standard'
# the heights at r = 0 ... 0.08 m averaged over the last second, and the still level H of the first step
from = system("awk '/^endTime/ { sub(\";\", \"\", $2); print $2 - 1 }' system/controlDict") + 0
profile = "< awk -v from=".sprintf("%g", from)." '!/^#/ { z[0] = $2; for (k = 1; k < 5; ++k) z[k] = ($(3+4*(k-1)) + $(4+4*(k-1)) + $(5+4*(k-1)) + $(6+4*(k-1))) / 4; if (!n++) for (k = 0; k < 5; ++k) z0[k] = z[k] - $2; if ($1 < from) next; m++; for (k = 0; k < 5; ++k) s[k] += z[k] - z0[k] } END { for (k = 0; k < 5; ++k) print 0.02 * k, s[k] / m }' postProcessing/surface/0/surface.dat"
H = system("awk '!/^#/ { print $2; exit }' postProcessing/surface/0/surface.dat") + 0
set xlabel 'r [m]'
set ylabel sprintf('z [m] (mean over t >= %g s)', from)
set xrange [0:0.1]
set key left top Left reverse
plot profile using 1:2 with points pt 7 ps 1.5 title 'corrected', \
     H + w*w*(x*x - 0.005)/(2*g) with lines lw 2 title 'paraboloid (the still volume)'
unset multiplot
