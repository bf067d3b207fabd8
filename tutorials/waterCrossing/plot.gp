# SPDX-License-Identifier: GPL-3.0-or-later
# Vehicle crossing a pool: the water's volume against the start's for both methods (the paper's Fig. 12), and the
# mass of water in the regions that ride with the car (massReport, the corrected run). Run by Allrun:
#   gnuplot plot.gp  ->  volume.png
set terminal pngcairo size 1000,900 noenhanced
set output 'volume.png'
set multiplot layout 2,1 title 'Vehicle crossing a pool (half car, h = 0.135 m, 3 m/s)'
set grid
set key bottom left
set xlabel 't [s]'
set ylabel 'volume change [%]'
plot 'postProcessing/conservation/0/conservation.dat' using 1:(100 * ($3 / $4 - 1)) with lines lw 2 lc rgb '#0000c0' title 'volume-corrected', \
     'standard/postProcessing/conservation/0/conservation.dat' using 1:(100 * ($3 / $4 - 1)) with lines lw 2 lc rgb '#c00000' title 'standard'
set key right center
set yrange [0:*]
set ylabel 'water mass [kg]'
# columns of massReport's mass.dat: time nPoints mass inflow outflow massLedger closureError, then NAMEMass NAMEPoints
plot 'postProcessing/massReport/mass.dat' using 1:8 with linespoints lw 2 title 'intake (rides with the car)', \
     'postProcessing/massReport/mass.dat' using 1:10 with linespoints lw 2 title 'front wheel arch', \
     'postProcessing/massReport/mass.dat' using 1:($12 / 10) with linespoints lw 2 title 'under the car / 10'
unset multiplot
