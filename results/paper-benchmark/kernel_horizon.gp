# Time per step against the horizon N: O(1) vs naive Simpson
# Rendered by dobtc: cd /tmp/bench-new && gnuplot kernel_horizon.gp
set terminal pngcairo size 800,500 font 'Sans,9' noenhanced
set output 'kernel_horizon.png.tmp'
set title 'Time per channel-step against the horizon N'
set logscale xy
set xlabel 'N (steps, h = 1e-4 s)'
set ylabel 'ns per channel-step'
set grid
set key top right
plot 'kernel_horizon.dat' index 3 using 1:2 with linespoints lw 2 pt 7 lc rgb '#cc3311' title 'naive Simpson (re-sums the history every step)', '' index 2 using 1:2 with linespoints lw 2 pt 5 lc rgb '#0077bb' title 'same loop, O(1) Simpson accumulator', '' index 0 using 1:2 with linespoints lw 1 pt 4 lc rgb '#009988' title 'SimulateRollout (scalar path)', '' index 1 using 1:2 with linespoints lw 1 pt 6 lc rgb '#ee7733' title 'batch path, 1 thread (per rollout-step)'

unset output
