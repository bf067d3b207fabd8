# SPDX-License-Identifier: GPL-3.0-or-later
# Open channel: what entered and left (the ledger, cumulative: the rates are the slopes) and the volume in the
# channel, for the volume-corrected run (.) and the standard one (standard/). Run by Allrun: gnuplot plot.gp -> flow.png
set terminal pngcairo size 1000,600 noenhanced
set grid
set output 'flow.png'
set multiplot layout 1,2 title 'Open channel: a stream 0.1 m deep entering at 1.5 m/s'
set key top left
set xlabel 't [s]'
set ylabel 'volume [m^2 per metre]'
plot 'postProcessing/ledger/0/ledger.dat' using 1:2 with lines lw 2 lc rgb '#008000' title 'entered', \
     'postProcessing/ledger/0/ledger.dat' using 1:3 with lines lw 2 lc rgb '#0000c0' title 'left (volume-corrected)', \
     'standard/postProcessing/ledger/0/ledger.dat' using 1:3 with lines lw 2 dt 2 lc rgb '#c00000' title 'left (standard)'
set key bottom right
set ylabel 'volume in the channel [m^2 per metre]'
plot 'postProcessing/conservation/0/conservation.dat' using 1:4 with lines lw 2 dt 2 lc rgb '#008000' title 'expected (start + in - out)', \
     'postProcessing/conservation/0/conservation.dat' using 1:3 with lines lw 2 lc rgb '#0000c0' title 'volume-corrected', \
     'standard/postProcessing/conservation/0/conservation.dat' using 1:3 with lines lw 2 lc rgb '#c00000' title 'standard'
unset multiplot
