# SPDX-License-Identifier: GPL-3.0-or-later
# The standing wave: the surface near either wall against linear theory.   gnuplot plot.gp  ->  wave.png
set terminal pngcairo size 900,500 noenhanced
set grid
set output 'wave.png'
w = sqrt(9.81 * pi * tanh(pi * 0.5))
a = 0.01 * cos(pi * 0.04)
set xlabel 't [s]'
set ylabel 'surface - 0.5 [mm]'
set title 'Standing wave from its initial velocity (setCloudFields): a = 1 cm, T = 1.18 s'
plot 'postProcessing/left/0/left.dat' using 1:(1000*($2-0.5)) with lines lw 2 title 'left wall (x = 0.02-0.06)', \
     'postProcessing/right/0/right.dat' using 1:(1000*($2-0.5)) with lines lw 2 title 'right wall', \
     1000 * a * sin(w * x) with lines dt 2 lc rgb 'black' title 'linear theory, left'
