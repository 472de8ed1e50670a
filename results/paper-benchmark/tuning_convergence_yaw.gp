# Tuning convergence: yaw
# Rendered by dobtc: cd /tmp/bench-new && gnuplot tuning_convergence_yaw.gp
set terminal pngcairo size 800,500 font 'Sans,9' noenhanced
set output 'tuning_convergence_yaw.png.tmp'
set title 'Tuning convergence: yaw (pipeline, seed 1, budget 3000)'
set logscale y
set grid
set xlabel 'evaluations'
set ylabel 'best feasible cost / baseline cost'
set key outside right font ',8'
set xrange [0:3000]
plot 'tuning_convergence_yaw.dat' index 0 using 1:2 with steps lw 1.5 lc rgb '#4477aa' dt 1 title 'yaw-constant-sgn', 'tuning_convergence_yaw.dat' index 1 using 1:2 with steps lw 1.5 lc rgb '#4477aa' dt 2 title 'yaw-constant-sat', 'tuning_convergence_yaw.dat' index 2 using 1:2 with steps lw 1.5 lc rgb '#228833' dt 1 title 'yaw-ramp-sgn', 'tuning_convergence_yaw.dat' index 3 using 1:2 with steps lw 1.5 lc rgb '#228833' dt 2 title 'yaw-ramp-sat', 'tuning_convergence_yaw.dat' index 4 using 1:2 with steps lw 1.5 lc rgb '#ee6677' dt 1 title 'yaw-parabolic-sgn', 'tuning_convergence_yaw.dat' index 5 using 1:2 with steps lw 1.5 lc rgb '#ee6677' dt 2 title 'yaw-parabolic-sat', 'tuning_convergence_yaw.dat' index 6 using 1:2 with steps lw 1.5 lc rgb '#222222' dt 1 title 'yaw-chirp-sgn', 'tuning_convergence_yaw.dat' index 7 using 1:2 with steps lw 1.5 lc rgb '#222222' dt 2 title 'yaw-chirp-sat'

unset output
