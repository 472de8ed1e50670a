# D3's low-pass boundary against nonlinear rollouts
# Rendered by dobtc: cd /tmp/bench-new && gnuplot flight_boundary.gp
set terminal pngcairo size 950,600 font 'Sans,9' noenhanced
set output 'flight_boundary.png.tmp'
set title 'Roll channel (hover-turn gains, sat phi = 0.01, h = 1e-4): rate low-pass cutoff x Gamma_0'
set logscale xy
set grid
set xlabel 'rate low-pass cutoff f_c [Hz]'
set ylabel 'Gamma_0'
set key below font ',9' maxrows 3
set xrange [40:1250]
set yrange [40:2500]
plot 'flight_boundary.dat' index 0 using 1:2 with points pt 5 ps 1.6 lc rgb '#228833' title 'rollout settles in the layer', '' index 1 using 1:2 with points pt 5 ps 1.6 lc rgb '#ccbb44' title 'rollout: limit cycle (bounded)', '' index 2 using 1:2 with points pt 5 ps 1.6 lc rgb '#ee6677' title 'rollout growing', '' index 3 using 1:2 with points pt 5 ps 1.6 lc rgb '#aa3377' title 'rollout diverged', '' index 4 using 1:2 with points pt 7 ps 0.5 lc rgb '#000000' title 'D3 boundary (linear zone)', '' index 5 using 1:2 with points pt 6 ps 0.6 lc rgb '#4477aa' title 'boundary of the saturated-slope map'

unset output
