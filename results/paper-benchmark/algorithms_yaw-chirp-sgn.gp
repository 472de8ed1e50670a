# Algorithms on yaw-chirp-sgn
# Rendered by dobtc: cd /tmp/bench-new && gnuplot algorithms_yaw-chirp-sgn.gp
set terminal pngcairo size 800,500 font 'Sans,9' noenhanced
set output 'algorithms_yaw-chirp-sgn.png.tmp'
set title 'Best feasible cost vs evaluations: yaw-chirp-sgn'
set logscale y
set grid
set xlabel 'evaluations'
set ylabel 'best feasible cost / baseline cost'
set key outside right font ',8'
set xrange [0:1000]
plot 'algorithms_yaw-chirp-sgn.dat' index 0 using 1:2 with steps lw 1.5 dt 1 lc rgb '#000000' title 'pipeline (seed 1)', 'algorithms_yaw-chirp-sgn.dat' index 1 using 1:2 with steps lw 1.5 dt 2 lc rgb '#000000' title 'pipeline (seed 2)', 'algorithms_yaw-chirp-sgn.dat' index 2 using 1:2 with steps lw 1.5 dt 3 lc rgb '#000000' title 'pipeline (seed 3)', 'algorithms_yaw-chirp-sgn.dat' index 3 using 1:2 with steps lw 1.5 dt 1 lc rgb '#4477aa' title 'isres (seed 1)', 'algorithms_yaw-chirp-sgn.dat' index 4 using 1:2 with steps lw 1.5 dt 2 lc rgb '#4477aa' title 'isres (seed 2)', 'algorithms_yaw-chirp-sgn.dat' index 5 using 1:2 with steps lw 1.5 dt 3 lc rgb '#4477aa' title 'isres (seed 3)', 'algorithms_yaw-chirp-sgn.dat' index 6 using 1:2 with steps lw 1.5 dt 1 lc rgb '#66ccee' title 'auglag-isres (seed 1)', 'algorithms_yaw-chirp-sgn.dat' index 7 using 1:2 with steps lw 1.5 dt 2 lc rgb '#66ccee' title 'auglag-isres (seed 2)', 'algorithms_yaw-chirp-sgn.dat' index 8 using 1:2 with steps lw 1.5 dt 3 lc rgb '#66ccee' title 'auglag-isres (seed 3)', 'algorithms_yaw-chirp-sgn.dat' index 9 using 1:2 with steps lw 1.5 dt 1 lc rgb '#228833' title 'cobyla', 'algorithms_yaw-chirp-sgn.dat' index 10 using 1:2 with steps lw 1.5 dt 1 lc rgb '#ccbb44' title 'auglag-bobyqa', 'algorithms_yaw-chirp-sgn.dat' index 11 using 1:2 with steps lw 1.5 dt 1 lc rgb '#aa3377' title 'random (seed 1)', 'algorithms_yaw-chirp-sgn.dat' index 12 using 1:2 with steps lw 1.5 dt 2 lc rgb '#aa3377' title 'random (seed 2)', 'algorithms_yaw-chirp-sgn.dat' index 13 using 1:2 with steps lw 1.5 dt 3 lc rgb '#aa3377' title 'random (seed 3)'

unset output
