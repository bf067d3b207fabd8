# SPDX-License-Identifier: GPL-3.0-or-later
# 3D dam break: the surge front and the column height against Martin & Moyce (1952), and the fluid
# volume over time. Run by Allrun:  gnuplot -e "validation='DIR'" plot.gp  ->  front.png, volume.png
# (DIR: tutorials/damBreak/validation, the experiment's tables)
a = 0.05715
g = 9.81
set terminal pngcairo size 1000,600 noenhanced
set grid
set key top left

set output 'front.png'
set multiplot layout 1,2 title '3D dam break, n^2 = 2: meshfreeFoam against Martin & Moyce (1952)'
set xlabel 'T = t sqrt(2g/a)'
set ylabel 'Z = x_front / a'
set xrange [0:4.8]
plot 'postProcessing/front/0/front.dat' using ($1*sqrt(2*g/a)):($2/a) with lines lw 2 title 'meshfreeFoam (3D)', \
     validation.'/martinMoyceFront.dat' using 1:2 with points pt 7 ps 1.2 title 'experiment'
set xlabel 'tau = t sqrt(g/a)'
set ylabel 'H = eta / (2a)'
set xrange [0:3.5]
set key top right
plot 'postProcessing/column/0/column.dat' using ($1*sqrt(g/a)):($2/(2*a)) with lines lw 2 title 'meshfreeFoam (3D)', \
     validation.'/martinMoyceColumn.dat' using 1:2 with points pt 7 ps 1.2 title 'experiment'
unset multiplot

set output 'volume.png'
set autoscale x
set autoscale y
set xlabel 't [s]'
set ylabel 'V / V_0 - 1  [%]'
set title 'Fluid volume (sum of the Delaunay-dual point volumes), standard method'
plot 'postProcessing/conservation/0/conservation.dat' using 1:(100*($3/$4-1)) with lines lw 2 notitle
