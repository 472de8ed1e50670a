# pitch-ramp: objective against tv_per_s, sgn vs sat vs tanh
# Rendered by dobtc: cd /tmp/bench-new && gnuplot pareto_pitch-ramp.gp
set terminal pngcairo size 900,520 font 'Sans,9' noenhanced
set output 'pareto_pitch-ramp.png.tmp'
set title 'pitch-ramp: objective against tv_per_s, sgn vs sat vs tanh'
set xlabel 'tv_per_s (aggregated over the scenarios)'
set ylabel 'objective (tune''s cost)'
set grid
set key below
set logscale x
set logscale y
plot 'pareto_pitch-ramp.dat' index 0 using 1:2 with linespoints lc 1 dt 1 lw 2 pt 7 ps 1.2 title 'sgn front', \
     'pareto_pitch-ramp.dat' index 1 using 1:2 with points lc 1 pt 8 ps 2.5 lw 2 title 'sgn baseline (infeasible)', \
     'pareto_pitch-ramp.dat' index 2 using 1:2 with linespoints lc 2 dt 2 lw 2 pt 5 ps 1.2 title 'sat front', \
     'pareto_pitch-ramp.dat' index 3 using 1:2 with points lc 2 pt 8 ps 2.5 lw 2 title 'sat baseline (infeasible)', \
     'pareto_pitch-ramp.dat' index 4 using 1:2 with linespoints lc 3 dt 3 lw 2 pt 13 ps 1.2 title 'tanh front', \
     'pareto_pitch-ramp.dat' index 5 using 1:2 with points lc 3 pt 8 ps 2.5 lw 2 title 'tanh baseline (infeasible)'

unset output
