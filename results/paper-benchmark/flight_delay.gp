# D3 along the delay axis, with and without match_delay
# Rendered by dobtc: cd /tmp/bench-new && gnuplot flight_delay.gp
set terminal pngcairo size 850,450 font 'Sans,9' noenhanced
set output 'flight_delay.png.tmp'
set title 'Delay at f_c = 200 Hz, Gamma_0 = 300: spectral radius per step (filled: the rollout settles; open: it does not)'
set grid
set xlabel 'delay d [samples of 1e-4 s]'
set ylabel 'radius per step'
set key top left font ',9'
set xrange [-0.5:20.5]
plot 1 with lines dt 2 lc rgb 'black' notitle, 'flight_delay.dat' index 0 using 1:2 with lines lc rgb '#ee6677' title 'unmatched, D3 (linear zone)', '' index 0 using 1:($4 > 0 ? $2 : 1/0) with points pt 7 lc rgb '#ee6677' notitle, '' index 0 using 1:($4 > 0 ? 1/0 : $2) with points pt 6 lc rgb '#ee6677' notitle, '' index 1 using 1:2 with lines lc rgb '#4477aa' title 'match_delay, D3 (linear zone)', '' index 1 using 1:($4 > 0 ? $2 : 1/0) with points pt 7 lc rgb '#4477aa' notitle, '' index 1 using 1:($4 > 0 ? 1/0 : $2) with points pt 6 lc rgb '#4477aa' notitle

unset output
