# Vehicle kernel throughput: scalar vs batch, 1 and 2 threads
# Rendered by dobtc: cd /tmp/bench-new && gnuplot vehicle_throughput.gp
set terminal pngcairo size 800,450 font 'Sans,9' noenhanced
set output 'vehicle_throughput.png.tmp'
set title 'Vehicle kernel (hover-turn, T = 2 s); channel batch / 4 = four channel-steps per vehicle-step'
set ylabel 'million vehicle-steps / s'
set style fill solid 0.7 border -1
set boxwidth 0.6
set yrange [0:*]
set grid y
unset key
set xtics rotate by -15
plot 'vehicle_throughput.dat' using 0:2:xtic(1) with boxes lc rgb '#4477aa', '' using 0:2:(sprintf('%.2f', $2)) with labels offset 0,0.7

unset output
