# fig2a_quick: addedmass figure all --preset quick --out figures
set terminal pngcairo size 900,650 font 'DejaVu Sans,11'
set output '../fig2a_quick.png.tmp'
set datafile separator ','
set datafile columnheaders
set yrange [0:16.9539]
set xlabel 'x / D'
set ylabel 'F / ({/Symbol r} g h D d)'
set key top left
set grid
set title 'the force on the intruder at U = 0.5 m/s (Fr = 1.28), D = 15 d' font ',10'
plot 'fig2a_quick.csv' using "x_over_D":"block" with lines lc 'gray70' title 'blocks of 200 steps', '' using "x_over_D":"average_0.2D" with linespoints pt 7 ps 0.5 lc 'black' title '{/Symbol D}x/D = 0.2', 2.82565 dt 2 lw 2 lc 'red' title sprintf('F_S = %.2f (steady window)', 2.82565)
unset multiplot
set terminal svg size 900,650 dynamic
set output '../fig2a_quick.svg.tmp'
set datafile separator ','
set datafile columnheaders
set yrange [0:16.9539]
set xlabel 'x / D'
set ylabel 'F / ({/Symbol r} g h D d)'
set key top left
set grid
set title 'the force on the intruder at U = 0.5 m/s (Fr = 1.28), D = 15 d' font ',10'
plot 'fig2a_quick.csv' using "x_over_D":"block" with lines lc 'gray70' title 'blocks of 200 steps', '' using "x_over_D":"average_0.2D" with linespoints pt 7 ps 0.5 lc 'black' title '{/Symbol D}x/D = 0.2', 2.82565 dt 2 lw 2 lc 'red' title sprintf('F_S = %.2f (steady window)', 2.82565)
unset multiplot
