# SPDX-License-Identifier: GPL-3.0-or-later
# Piston wavemaker: the surface elevation 1.3 m from the piston against Biesel's wave height.   gnuplot plot.gp -> waves.png
set terminal pngcairo size 1000,600 noenhanced
set grid
set output 'waves.png'
set multiplot layout 2,1 title 'Piston wavemaker, depth 0.2 m: surface elevation 1.3 m from the piston'
set xlabel 't [s]'
set ylabel 'elevation [mm]'
set key outside right
H = 26.62
plot 'postProcessing/x13/0/x13.dat' using 1:(1000*($2-0.2)) with lines lw 2 title 'T = 0.8 s, S = 20 mm', \
     H/2 with lines dt 2 lc rgb 'black' title 'Biesel +-H/2', -H/2 with lines dt 2 lc rgb 'black' notitle
H = 24.52
plot 'long/postProcessing/x13/0/x13.dat' using 1:(1000*($2-0.2)) with lines lw 2 lc rgb 'dark-green' title 'T = 1.2 s, S = 30 mm', \
     H/2 with lines dt 2 lc rgb 'black' title 'Biesel +-H/2', -H/2 with lines dt 2 lc rgb 'black' notitle
unset multiplot
