# SPDX-License-Identifier: GPL-3.0-or-later
# Drops case: the fluid volume against V_drop times the drops released (the paper's Fig. 7), for the
# volume-corrected run (.) and the standard one (standard/). Run by Allrun:  gnuplot plot.gp  ->  volume.png
set terminal pngcairo size 1000,600 noenhanced
set grid
set key top left
set output 'volume.png'
set title 'Drops falling onto an inclined plate into a container (h = 0.04)'
set xlabel 't [s]'
set ylabel 'fluid volume [m^3]'
plot 'postProcessing/conservation/0/conservation.dat' using 1:4 with lines lw 2 dt 2 lc rgb '#008000' title 'analytical (V_drop x drops released)', \
     'postProcessing/conservation/0/conservation.dat' using 1:3 with lines lw 2 lc rgb '#0000c0' title 'volume-corrected', \
     'standard/postProcessing/conservation/0/conservation.dat' using 1:3 with lines lw 2 lc rgb '#c00000' title 'standard'
