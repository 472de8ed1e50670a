# Speedup against ranks: model and measured
# Rendered by dobtc: cd /tmp/bench-new && gnuplot scaling.gp
set terminal pngcairo size 800,500 font 'Sans,9' noenhanced
set output 'scaling.png.tmp'
set title 'Speedup over 1 rank x 1 thread (model: lines, measured: points)'
set logscale xy 2
set grid
set xlabel 'ranks (1 thread each)'
set ylabel 'speedup'
set key top left
set xrange [1:512]
set yrange [0.1:512]
plot x title 'ideal' lc rgb '#999999' dt 2, 'scaling.dat' index 0 using 1:2 with linespoints lw 1.5 pt 7 ps 0.5 lc rgb '#4477aa' title 'tune, model', 'scaling.dat' index 1 using 1:2 with points pt 5 ps 1.5 lc rgb '#4477aa' title 'tune, measured', 'scaling.dat' index 2 using 1:2 with linespoints lw 1.5 pt 7 ps 0.5 lc rgb '#cc6677' title 'campaign, model', 'scaling.dat' index 3 using 1:2 with points pt 5 ps 1.5 lc rgb '#cc6677' title 'campaign, measured'

unset output
