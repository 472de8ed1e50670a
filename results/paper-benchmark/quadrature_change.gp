# Relative change of est_rms against simpson
# Rendered by dobtc: cd /tmp/bench-new && gnuplot quadrature_change.gp
set terminal pngcairo size 800,500 font 'Sans,9' noenhanced
set output 'quadrature_change.png.tmp'
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.75 border -1
set logscale y
set grid y
set xtics rotate by -45 font ',8'
set key below horizontal font ',8'
set datafile missing 'NaN'
set title '|est_rms / est_rms(simpson) - 1| (paper gains, sgn; missing bar: no change)'
set ylabel 'relative change (log)'
set format y '%.0e'
plot 'quadrature.dat' using 10:xtic(1) title 'simpson-window n=1000' lc rgb '#66ccee', '' using 11 title 'trapezoid' lc rgb '#ee6677', '' using 12 title 'euler' lc rgb '#ccbb44'

unset output
