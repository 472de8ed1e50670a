# Tuning convergence: roll
# Rendered by dobtc: cd /tmp/bench-new && gnuplot tuning_convergence_roll.gp
set terminal pngcairo size 800,500 font 'Sans,9' noenhanced
set output 'tuning_convergence_roll.png.tmp'
set title 'Tuning convergence: roll (pipeline, seed 1, budget 3000)'
set logscale y
set grid
set xlabel 'evaluations'
set ylabel 'best feasible cost / baseline cost'
set key outside right font ',8'
set xrange [0:3000]
plot 'tuning_convergence_roll.dat' index 0 using 1:2 with steps lw 1.5 lc rgb '#4477aa' dt 1 title 'roll-constant-sgn', 'tuning_convergence_roll.dat' index 1 using 1:2 with steps lw 1.5 lc rgb '#4477aa' dt 2 title 'roll-constant-sat', 'tuning_convergence_roll.dat' index 2 using 1:2 with steps lw 1.5 lc rgb '#228833' dt 1 title 'roll-ramp-sgn', 'tuning_convergence_roll.dat' index 3 using 1:2 with steps lw 1.5 lc rgb '#228833' dt 2 title 'roll-ramp-sat', 'tuning_convergence_roll.dat' index 4 using 1:2 with steps lw 1.5 lc rgb '#ee6677' dt 1 title 'roll-parabolic-sgn', 'tuning_convergence_roll.dat' index 5 using 1:2 with steps lw 1.5 lc rgb '#ee6677' dt 2 title 'roll-parabolic-sat', 'tuning_convergence_roll.dat' index 6 using 1:2 with steps lw 1.5 lc rgb '#222222' dt 1 title 'roll-chirp-sgn', 'tuning_convergence_roll.dat' index 7 using 1:2 with steps lw 1.5 lc rgb '#222222' dt 2 title 'roll-chirp-sat'

unset output
