# ITAE per quadrature, family and channel
# Rendered by dobtc: cd /tmp/bench-new && gnuplot quadrature_itae.gp
set terminal pngcairo size 800,500 font 'Sans,9' noenhanced
set output 'quadrature_itae.png.tmp'
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.75 border -1
set logscale y
set grid y
set xtics rotate by -45 font ',8'
set key below horizontal font ',8'
set datafile missing 'NaN'
set title 'Tracking ITAE (paper gains, sgn)'
set ylabel 'ITAE (log)'
plot 'quadrature.dat' using 6:xtic(1) title 'simpson' lc rgb '#4477aa', '' using 7 title 'simpson-window n=1000' lc rgb '#66ccee', '' using 8 title 'trapezoid' lc rgb '#ee6677', '' using 9 title 'euler' lc rgb '#ccbb44'

unset output
