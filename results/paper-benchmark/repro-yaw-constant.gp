# Yaw, constant disturbance (cf. paper Figs. 20, 23, 21-22)
# Rendered by dobtc: cd /tmp/bench-new && gnuplot repro-yaw-constant.gp
set terminal pngcairo size 800,760 font 'Sans,9' noenhanced
set output 'repro-yaw-constant.png.tmp'
set datafile separator ','
set multiplot layout 3,1 title 'Yaw, constant disturbance (cf. paper Figs. 20, 23, 21-22)'
set grid
set key outside right top font ',8'
set lmargin 10
set rmargin 21
set ylabel 'xa [rad]'
plot 'repro-yaw-constant.csv' every ::1 using 1:2 with lines lw 2 dt 2 lc rgb 'black' title 'r', '' every ::1 using 1:3 with lines lw 1.5 lc rgb '#cc3311' title 'xa (sgn)', '' every ::1 using 1:4 with lines lw 1.5 lc rgb '#0077bb' title 'xa (sat)'
set ylabel 'd, dhat'
plot 'repro-yaw-constant.csv' every ::1 using 1:5 with lines lw 2 lc rgb 'black' title 'd', '' every ::1 using 1:6 with lines lw 1.2 dt 2 lc rgb '#cc3311' title 'dhat (sgn)', '' every ::1 using 1:7 with lines lw 1.2 dt 4 lc rgb '#0077bb' title 'dhat (sat)'
set ylabel 'U'
set xlabel 't [s]'
set yrange [-23.6648:23.571]
set label 1 'initial transient clipped: peak |U| = 48.9' at graph 0.02, graph 0.92 font ',8'
plot 'repro-yaw-constant.csv' every ::1 using 1:10:11 with filledcurves fs transparent solid 0.35 noborder lc rgb '#cc3311' title 'U sgn (range)', '' every ::1 using 1:12:13 with filledcurves fs transparent solid 0.35 noborder lc rgb '#0077bb' title 'U sat (range)', '' every ::1 using 1:9 with lines lw 1 lc rgb '#0077bb' title 'U (sat)'
unset multiplot

unset output
