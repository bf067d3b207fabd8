# SPDX-License-Identifier: GPL-3.0-or-later
# Dam break: the surge front and the column height against Martin & Moyce (1952), and the fluid
# volume over time, for the volume-corrected run (.) and the standard one (standard/).
# Run by Allrun:  gnuplot plot.gp   ->  front.png, volume.png, budget.png
a = 0.05715
g = 9.81
set terminal pngcairo size 1000,600 noenhanced
set grid
set key top left

set output 'front.png'
set multiplot layout 1,2 title 'Dam break, n^2 = 2: meshfreeFoam against Martin & Moyce (1952)'
set xlabel 'T = t sqrt(2g/a)'
set ylabel 'Z = x_front / a'
set xrange [0:4.6]
plot 'postProcessing/front/0/front.dat' using ($1*sqrt(2*g/a)):($2/a) with lines lw 2 title 'volume-corrected', \
     'standard/postProcessing/front/0/front.dat' using ($1*sqrt(2*g/a)):($2/a) with lines lw 2 dt 2 title 'standard', \
     'validation/martinMoyceFront.dat' using 1:2 with points pt 7 ps 1.2 title 'experiment'
set xlabel 'tau = t sqrt(g/a)'
set ylabel 'H = eta / (2a)'
set xrange [0:4.6]
set key top right
plot 'postProcessing/column/0/column.dat' using ($1*sqrt(g/a)):($2/(2*a)) with lines lw 2 title 'volume-corrected', \
     'standard/postProcessing/column/0/column.dat' using ($1*sqrt(g/a)):($2/(2*a)) with lines lw 2 dt 2 title 'standard', \
     'validation/martinMoyceColumn.dat' using 1:2 with points pt 7 ps 1.2 title 'experiment'
unset multiplot

set output 'volume.png'
set autoscale x
set autoscale y
set xlabel 't [s]'
set ylabel 'V / V_0 - 1  [%]'
set key top left
set title 'Fluid volume (sum of the Delaunay-dual point volumes), as the paper''s Fig. 5'
plot 'postProcessing/conservation/0/conservation.dat' using 1:(100*($3/$4-1)) with lines lw 2 title 'volume-corrected', \
     'standard/postProcessing/conservation/0/conservation.dat' using 1:(100*($3/$4-1)) with lines lw 2 dt 2 title 'standard'

# Where the volume goes (the volumeBudget function object): the sums of its changes by the movement, the point
# management and the correction, in per cent of the volume at the start (the first row's volume less its changes).
set output 'budget.png'
set title 'Volume budget: sums of the changes of the fluid complex volume by phase'
set ylabel 'per cent of the start volume'
set key bottom left
stats 'postProcessing/budget/0/budget.dat' using ($2-$3-$4-$5) every ::0::0 nooutput
v0 = STATS_min
stats 'standard/postProcessing/budget/0/budget.dat' using ($2-$3-$4-$5) every ::0::0 nooutput
s0 = STATS_min
plot 'postProcessing/budget/0/budget.dat' using 1:(100*$3/v0) with lines lw 2 lc 1 title 'movement (corrected)', \
     '' using 1:(100*$4/v0) with lines lw 2 lc 2 title 'point management (corrected)', \
     '' using 1:(100*$5/v0) with lines lw 2 lc 3 title 'correction (corrected)', \
     'standard/postProcessing/budget/0/budget.dat' using 1:(100*$3/s0) with lines lw 2 dt 2 lc 1 title 'movement (standard)', \
     '' using 1:(100*$4/s0) with lines lw 2 dt 2 lc 2 title 'point management (standard)'
