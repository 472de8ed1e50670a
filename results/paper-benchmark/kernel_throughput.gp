# Kernel throughput: scalar vs batch, 1 and 2 threads
# Rendered by dobtc: cd /tmp/bench-new && gnuplot kernel_throughput.gp
set terminal pngcairo size 800,500 font 'Sans,9' noenhanced
set output 'kernel_throughput.png.tmp'
set title 'Kernel throughput (roll, parabolic, sgn, q = 2, simpson, T = 10 s)'
set ylabel 'million channel-steps / s'
set style fill solid 0.7 border -1
set boxwidth 0.6
set yrange [0:*]
set grid y
unset key
plot 'kernel_throughput.dat' using 0:2:xtic(1) with boxes lc rgb '#4477aa', '' using 0:2:(sprintf('%.0f', $2)) with labels offset 0,0.7

unset output
