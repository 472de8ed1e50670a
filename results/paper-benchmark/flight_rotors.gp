# Rotor speeds: clip vs priority, command vs rpm
# Rendered by dobtc: cd /tmp/bench-new && gnuplot flight_rotors.gp
set terminal pngcairo size 1100,800 font 'Sans,9' noenhanced
set output 'flight_rotors.png.tmp'
set multiplot layout 2,2 title 'vehicle-robust-hover-turn, baseline gains, nominal plant (motor_tau = 30 ms), scenario 1: rotor speeds'
set grid
set xlabel 't [s]'
set ylabel 'Omega [rad/s]'
set yrange [0:1080]
set key bottom right font ',8'
set title 'clip + command'
plot 'flight_rotors.dat' using 1:7 with lines lw 0.6 lc rgb '#bbbbbb' title 'Omega_cmd,1 (commanded)', '' using 1:2 with lines lw 1.2 title 'Omega_1', '' using 1:3 with lines lw 1.2 title 'Omega_2', '' using 1:4 with lines lw 1.2 title 'Omega_3', '' using 1:5 with lines lw 1.2 title 'Omega_4', 1000 with lines dt 3 lc rgb 'black' title 'omega_max'
set title 'priority + command'
plot 'flight_rotors.dat' using 1:13 with lines lw 0.6 lc rgb '#bbbbbb' title 'Omega_cmd,1 (commanded)', '' using 1:8 with lines lw 1.2 title 'Omega_1', '' using 1:9 with lines lw 1.2 title 'Omega_2', '' using 1:10 with lines lw 1.2 title 'Omega_3', '' using 1:11 with lines lw 1.2 title 'Omega_4', 1000 with lines dt 3 lc rgb 'black' title 'omega_max'
set title 'clip + rpm'
plot 'flight_rotors.dat' using 1:19 with lines lw 0.6 lc rgb '#bbbbbb' title 'Omega_cmd,1 (commanded)', '' using 1:14 with lines lw 1.2 title 'Omega_1', '' using 1:15 with lines lw 1.2 title 'Omega_2', '' using 1:16 with lines lw 1.2 title 'Omega_3', '' using 1:17 with lines lw 1.2 title 'Omega_4', 1000 with lines dt 3 lc rgb 'black' title 'omega_max'
set title 'priority + rpm'
plot 'flight_rotors.dat' using 1:25 with lines lw 0.6 lc rgb '#bbbbbb' title 'Omega_cmd,1 (commanded)', '' using 1:20 with lines lw 1.2 title 'Omega_1', '' using 1:21 with lines lw 1.2 title 'Omega_2', '' using 1:22 with lines lw 1.2 title 'Omega_3', '' using 1:23 with lines lw 1.2 title 'Omega_4', 1000 with lines dt 3 lc rgb 'black' title 'omega_max'
unset multiplot

unset output
