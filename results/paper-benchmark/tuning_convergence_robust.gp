# Tuning convergence: robust
# Rendered by dobtc: cd /tmp/bench-new && gnuplot tuning_convergence_robust.gp
set terminal pngcairo size 800,500 font 'Sans,9' noenhanced
set output 'tuning_convergence_robust.png.tmp'
set title 'Tuning convergence: robust (pipeline, seed 1, budget 3000)'
set logscale y
set grid
set xlabel 'evaluations'
set ylabel 'best feasible cost / baseline cost'
set key outside right font ',8'
set xrange [0:3000]
plot 'tuning_convergence_robust.dat' index 0 using 1:2 with steps lw 1.5 title 'robust-roll', 'tuning_convergence_robust.dat' index 1 using 1:2 with steps lw 1.5 title 'robust-pitch', 'tuning_convergence_robust.dat' index 2 using 1:2 with steps lw 1.5 title 'robust-yaw', 'tuning_convergence_robust.dat' index 3 using 1:2 with steps lw 1.5 title 'robust-altitude'

unset output
