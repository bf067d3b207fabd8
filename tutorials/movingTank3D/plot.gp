# SPDX-License-Identifier: GPL-3.0-or-later
# The turning tank on the accelerating carriage: the surface slope in the carriage frame against a/g, and the volume.   gnuplot plot.gp -> slope.png
set terminal pngcairo size 900,500 noenhanced
set grid
set output 'slope.png'
set multiplot layout 1,2 title 'Cylinder turning at 12 rad/s on a carriage accelerating at 1 m/s^2: the surface tilts to a/g'
set xlabel 't [s]'
set ylabel 'surface slope (least squares through 4 strips)'
set key bottom right
plot '< paste postProcessing/x-06/0/x-06.dat postProcessing/x-03/0/x-03.dat postProcessing/x03/0/x03.dat postProcessing/x06/0/x06.dat' \
     using 1:(-(-0.06*$2 - 0.03*$5 + 0.03*$8 + 0.06*$11)/0.009) with lines lw 2 title 'meshfreeFoam', \
     1/9.81 with lines dt 2 lw 2 title 'a/g (after the ramp)'
set ylabel 'V / V_0 - 1'
plot 'postProcessing/conservation/0/conservation.dat' using 1:($3/$4-1) with lines lw 2 notitle
unset multiplot
