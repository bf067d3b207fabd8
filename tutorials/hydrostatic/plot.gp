# SPDX-License-Identifier: GPL-3.0-or-later
# Still water: free-surface height and volume over time.   gnuplot plot.gp  ->  surface.png
set terminal pngcairo size 900,500 noenhanced
set grid
set output 'surface.png'
set multiplot layout 1,2 title 'Still water: nothing may move'
set xlabel 't [s]'
set ylabel 'surface height - 0.3 [mm]'
plot 'postProcessing/surface/0/surface.dat' using 1:(1000*($2-0.3)) with lines lw 2 notitle
set ylabel 'V / V_0 - 1'
plot 'postProcessing/conservation/0/conservation.dat' using 1:($3/$4-1) with lines lw 2 notitle
unset multiplot
