# SPDX-License-Identifier: GPL-3.0-or-later
# The accelerating tank: the surface slope in the tank's frame against a/g, and the volume.   gnuplot plot.gp -> slope.png
set terminal pngcairo size 900,500 noenhanced
set grid
set output 'slope.png'
set multiplot layout 1,2 title 'Tank accelerating at 1 m/s^2 after a 1.5 s ramp: the surface tilts to a/g'
set xlabel 't [s]'
set ylabel 'surface slope (rear - front) / 0.3 m'
set key bottom right
plot '< paste postProcessing/rear/0/rear.dat postProcessing/front/0/front.dat' using 1:(($2-$5)/0.3) with lines lw 2 title 'meshfreeFoam', \
     1/9.81 with lines dt 2 lw 2 title 'a/g (after the ramp)'
set ylabel 'V / V_0 - 1'
plot 'postProcessing/conservation/0/conservation.dat' using 1:($3/$4-1) with lines lw 2 notitle
unset multiplot
