# Vehicle tuning convergence
# Rendered by dobtc: cd /tmp/bench-new && gnuplot vehicle_convergence.gp
set terminal pngcairo size 800,400 font 'Sans,9' noenhanced
set output 'vehicle_convergence.png.tmp'
set title 'Vehicle tuning: vehicle-robust-hover-turn (pipeline, seed 1, budget 600)'
set grid
set xlabel 'evaluations'
set ylabel 'best feasible cost / baseline cost'
unset key
set xrange [0:600]
plot 'vehicle_convergence.dat' using 1:2 with steps lw 2 lc rgb '#4477aa'

unset output
