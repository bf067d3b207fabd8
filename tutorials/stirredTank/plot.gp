# SPDX-License-Identifier: GPL-3.0-or-later
# The stirred tank: the surface near the wall and near the axis, the rise between them against the solid-body
# rotation's, and the volume.   gnuplot plot.gp -> stirring.png
omega = 4
g = 9.81
set terminal pngcairo size 1400,450 noenhanced
set grid
set output 'stirring.png'
set multiplot layout 1,3 title 'Four-bladed paddle at 4 rad/s (from rest over 0.5 s) in a cylindrical tank, R = 0.1 m, water 0.07 m deep'
set xlabel 't [s]'
set ylabel 'surface height [m]'
set key bottom left Left reverse samplen 2
plot 'postProcessing/wall/0/wall.dat' using 1:2 with lines lw 2 title 'near the wall (r = 0.085 m)', \
     'postProcessing/centre/0/centre.dat' using 1:2 with lines lw 2 title 'near the axis (r = 0.03 m)', \
     0.07 with lines dt 2 lc rgb 'black' title 'at rest'
set ylabel 'rise: wall - axis [mm]'
set yrange [-3:14]
set key top left Left reverse samplen 2
plot '< paste postProcessing/wall/0/wall.dat postProcessing/centre/0/centre.dat' using 1:(1000*($2-$5)) with lines lw 2 title 'meshfreeFoam', \
     1000*omega**2*(0.085**2-0.03**2)/(2*g) with lines dt 2 lw 2 title 'solid-body rotation, r = 0.03 to 0.085 m', \
     1000*omega**2*0.1**2/(2*g) with lines dt 3 lw 2 title 'solid-body rotation, omega^2 R^2/(2g)'
set ylabel 'V / V_0 - 1  [%]'
set autoscale y
plot 'postProcessing/conservation/0/conservation.dat' using 1:(100*($3/$4-1)) with lines lw 2 notitle
unset multiplot
