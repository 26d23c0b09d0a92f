# fig3_quick: addedmass figure all --preset quick --out figures
set terminal pngcairo size 1100,800 font 'DejaVu Sans,11'
set output '../fig3_quick.png.tmp'
set datafile separator ','
set multiplot layout 2,2 title 'F/F_{Si}: DEM (points, averages over {/Symbol t}/10); F_S(U(t)) + C_{AM} {/Symbol r} V dU/dt with the fitted C_{AM} = 0.84 (solid) and with Eq. (1) (dotted)'
set grid
set key top left font ',9'
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-29.9026991002443:52]
plot 'fig3_quick.csv' index 0 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 62.5), 'fig3_quick_theory.csv' index 0 using 2:3 with lines lw 2 lc 'red' notitle, '' index 0 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.92302589501894 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-18:28]
plot 'fig3_quick.csv' index 1 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 125), 'fig3_quick_theory.csv' index 1 using 2:3 with lines lw 2 lc 'red' notitle, '' index 1 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.98856135646498 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-10:16]
plot 'fig3_quick.csv' index 2 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 250), 'fig3_quick_theory.csv' index 2 using 2:3 with lines lw 2 lc 'red' notitle, '' index 2 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 3.01512502697227 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-6:10]
plot 'fig3_quick.csv' index 3 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 500), 'fig3_quick_theory.csv' index 3 using 2:3 with lines lw 2 lc 'red' notitle, '' index 3 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 3.02177532013951 dt 2 lc 'gray50' notitle
unset multiplot
set terminal svg size 1100,800 dynamic
set output '../fig3_quick.svg.tmp'
set datafile separator ','
set multiplot layout 2,2 title 'F/F_{Si}: DEM (points, averages over {/Symbol t}/10); F_S(U(t)) + C_{AM} {/Symbol r} V dU/dt with the fitted C_{AM} = 0.84 (solid) and with Eq. (1) (dotted)'
set grid
set key top left font ',9'
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-29.9026991002443:52]
plot 'fig3_quick.csv' index 0 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 62.5), 'fig3_quick_theory.csv' index 0 using 2:3 with lines lw 2 lc 'red' notitle, '' index 0 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.92302589501894 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-18:28]
plot 'fig3_quick.csv' index 1 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 125), 'fig3_quick_theory.csv' index 1 using 2:3 with lines lw 2 lc 'red' notitle, '' index 1 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.98856135646498 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-10:16]
plot 'fig3_quick.csv' index 2 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 250), 'fig3_quick_theory.csv' index 2 using 2:3 with lines lw 2 lc 'red' notitle, '' index 2 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 3.01512502697227 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-6:10]
plot 'fig3_quick.csv' index 3 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 500), 'fig3_quick_theory.csv' index 3 using 2:3 with lines lw 2 lc 'red' notitle, '' index 3 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 3.02177532013951 dt 2 lc 'gray50' notitle
unset multiplot
