# Cost per step against the observer order and the quadrature
# Rendered by dobtc: cd /tmp/bench-new && gnuplot kernel_variants.gp
set terminal pngcairo size 800,500 font 'Sans,9' noenhanced
set output 'kernel_variants.png.tmp'
set title 'ns per channel-step: observer order q (simpson) and quadrature (q = 2)'
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.7 border -1
set yrange [0:*]
set grid y
set ylabel 'ns per channel-step'
set key top right
set xtics rotate by -20
plot 'kernel_variants.dat' using 2:xtic(1) title 'scalar path' lc rgb '#4477aa', '' using 3 title 'batch path' lc rgb '#ee6677'

unset output
