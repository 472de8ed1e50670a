# The paper's gains on the vehicle vs decoupled
# Rendered by dobtc: cd /tmp/bench-new && gnuplot vehicle_trajectory.gp
set terminal pngcairo size 900,900 font 'Sans,9' noenhanced
set output 'vehicle_trajectory.png.tmp'
set multiplot layout 3,1 title 'paper-parabolic-sat: the paper''s gains on the vehicle (solid) vs decoupled (dashed)'
set grid
set key outside right
set xlabel 't [s]'
set ylabel 'angle [rad]'
plot 'vehicle_trajectory.dat' using 1:2 with lines lw 2 title 'roll', '' using 1:3 with lines lw 2 title 'pitch', '' using 1:10 with lines dt 2 lw 2 title 'roll, decoupled', '' using 1:11 with lines dt 2 lw 2 title 'pitch, decoupled'
set ylabel 'U [N m]'
plot 'vehicle_trajectory.dat' using 1:4 with lines lw 2 title 'U_phi', '' using 1:5 with lines lw 2 title 'U_theta', '' using 1:12 with lines dt 2 lw 2 title 'U_phi, decoupled', '' using 1:13 with lines dt 2 lw 2 title 'U_theta, decoupled'
set ylabel 'rotor speed [rad/s]'
set yrange [0:1100]
plot 'vehicle_trajectory.dat' using 1:6 with lines title 'Omega_1', '' using 1:7 with lines title 'Omega_2', '' using 1:8 with lines title 'Omega_3', '' using 1:9 with lines title 'Omega_4', 1000 with lines dt 3 lc rgb 'black' title 'omega_max'
unset multiplot

unset output
