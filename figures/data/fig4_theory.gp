# fig4_theory: addedmass theory curve --out figures
set terminal pngcairo size 900,650 font 'DejaVu Sans,11'
set output '../fig4_theory.png.tmp'
set datafile separator ','
set logscale xy
set xrange [1e-3:1]
set yrange [0.3:20]
set xlabel 'd/D'
set ylabel 'C_{AM}'
set key top left
set grid
set label 1 sprintf('minimum %.4f at d/D = %.4f', 1.16484, 0.0344929) at 0.0344929, 0.908576 center
set arrow 1 from 0.1, graph 0 to 0.1, graph 1 nohead dt 3 lc 'gray'
plot 'fig4_theory.csv' using 1:($1<=0.1?$3:NaN) with lines lw 2 lc 'black' title 'Eq. (1), 2D cylinder (law measured for d/D <= 0.1)', \
     '' using 1:($1>=0.1?$3:NaN) with lines lw 2 dt 2 lc 'black' title 'Eq. (1), extrapolated', \
     '' using 1:4 with lines lw 1.5 lc 'blue' title '3D sphere, same field', \
     1 with lines dt 2 lw 1.5 lc 'dark-red' title 'potential flow, cylinder (1)', \
     0.5 with lines dt 2 lw 1.5 lc 'dark-blue' title 'potential flow, sphere (1/2)'
unset multiplot
set terminal svg size 900,650 dynamic
set output '../fig4_theory.svg.tmp'
set datafile separator ','
set logscale xy
set xrange [1e-3:1]
set yrange [0.3:20]
set xlabel 'd/D'
set ylabel 'C_{AM}'
set key top left
set grid
set label 1 sprintf('minimum %.4f at d/D = %.4f', 1.16484, 0.0344929) at 0.0344929, 0.908576 center
set arrow 1 from 0.1, graph 0 to 0.1, graph 1 nohead dt 3 lc 'gray'
plot 'fig4_theory.csv' using 1:($1<=0.1?$3:NaN) with lines lw 2 lc 'black' title 'Eq. (1), 2D cylinder (law measured for d/D <= 0.1)', \
     '' using 1:($1>=0.1?$3:NaN) with lines lw 2 dt 2 lc 'black' title 'Eq. (1), extrapolated', \
     '' using 1:4 with lines lw 1.5 lc 'blue' title '3D sphere, same field', \
     1 with lines dt 2 lw 1.5 lc 'dark-red' title 'potential flow, cylinder (1)', \
     0.5 with lines dt 2 lw 1.5 lc 'dark-blue' title 'potential flow, sphere (1/2)'
unset multiplot
