# Tuning convergence: pitch
# Rendered by dobtc: cd /tmp/bench-new && gnuplot tuning_convergence_pitch.gp
set terminal pngcairo size 800,500 font 'Sans,9' noenhanced
set output 'tuning_convergence_pitch.png.tmp'
set title 'Tuning convergence: pitch (pipeline, seed 1, budget 3000)'
set logscale y
set grid
set xlabel 'evaluations'
set ylabel 'best feasible cost / baseline cost'
set key outside right font ',8'
set xrange [0:3000]
plot 'tuning_convergence_pitch.dat' index 0 using 1:2 with steps lw 1.5 lc rgb '#4477aa' dt 1 title 'pitch-constant-sgn', 'tuning_convergence_pitch.dat' index 1 using 1:2 with steps lw 1.5 lc rgb '#4477aa' dt 2 title 'pitch-constant-sat', 'tuning_convergence_pitch.dat' index 2 using 1:2 with steps lw 1.5 lc rgb '#228833' dt 1 title 'pitch-ramp-sgn', 'tuning_convergence_pitch.dat' index 3 using 1:2 with steps lw 1.5 lc rgb '#228833' dt 2 title 'pitch-ramp-sat', 'tuning_convergence_pitch.dat' index 4 using 1:2 with steps lw 1.5 lc rgb '#ee6677' dt 1 title 'pitch-parabolic-sgn', 'tuning_convergence_pitch.dat' index 5 using 1:2 with steps lw 1.5 lc rgb '#ee6677' dt 2 title 'pitch-parabolic-sat', 'tuning_convergence_pitch.dat' index 6 using 1:2 with steps lw 1.5 lc rgb '#222222' dt 1 title 'pitch-chirp-sgn', 'tuning_convergence_pitch.dat' index 7 using 1:2 with steps lw 1.5 lc rgb '#222222' dt 2 title 'pitch-chirp-sat'

unset output
