# SPDX-License-Identifier: GPL-3.0-or-later
# Screw conveyor: the material's volume against what entered (the ledger) and how far to the right it has come,
# for the volume-corrected run (.) and the standard one (standard/), as the paper's Figs. 9-10 show in pictures.
# Run by Allrun:  gnuplot plot.gp  ->  volume.png
set terminal pngcairo size 1000,900 noenhanced
set output 'volume.png'
set multiplot layout 2,1 title 'Partially filled screw conveyor (h = 0.006 m, 50 rad/s; revolutions = t / 0.1257 s)'
set grid
set key bottom left
set xlabel 't [s]'
set ylabel 'material volume [cm^3]'
plot 'postProcessing/conservation/0/conservation.dat' using 1:($4 * 1e6) with lines lw 2 dt 2 lc rgb '#008000' title 'entered (start + inlet)', \
     'postProcessing/conservation/0/conservation.dat' using 1:($3 * 1e6) with lines lw 2 lc rgb '#0000c0' title 'volume-corrected', \
     'standard/postProcessing/conservation/0/conservation.dat' using 1:($3 * 1e6) with lines lw 2 lc rgb '#c00000' title 'standard'
set key top left
set ylabel 'front: rightmost material [m]'
set yrange [0:0.1]
plot 'postProcessing/front/0/front.dat' using 1:2 with lines lw 2 lc rgb '#0000c0' title 'volume-corrected', \
     'standard/postProcessing/front/0/front.dat' using 1:2 with lines lw 2 lc rgb '#c00000' title 'standard'
unset multiplot
