# SPDX-License-Identifier: GPL-3.0-or-later
# Adaptive refinement: the number of points and the volume and mass errors over time (the paper's Fig. 4).
#     gnuplot plot.gp  ->  refinement.png
set terminal pngcairo size 1200,450 noenhanced
set grid
set output 'refinement.png'
set multiplot layout 1,2 title 'Adaptive refinement: N doubles and returns, volume and mass hold'
set xlabel 't [s]'
set ylabel 'N (points)'
plot 'postProcessing/conservation/0/conservation.dat' using 1:2 with lines lw 2 notitle
set ylabel 'relative error [%]'
set key top left
plot 'postProcessing/conservation/0/conservation.dat' using 1:(100*($3/0.7-1)) with lines lw 2 title '(V - 0.7)/0.7', \
     '' using 1:(100*($6/7-1)) with lines lw 2 dt 2 title '(M - 7)/7'
unset multiplot
