# Dam break: the surge front and the column height against Martin & Moyce (1952), and the fluid
# volume over time, for the volume-corrected run (.) and the standard one (standard/).
# Run by Allrun:  gnuplot plot.gp   ->  front.png, volume.png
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
