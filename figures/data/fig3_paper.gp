# fig3_paper: addedmass figure all --preset paper --available --out figures
set terminal pngcairo size 1100,800 font 'DejaVu Sans,11'
set output '../fig3_paper.png.tmp'
set datafile separator ','
set multiplot layout 3,3 title 'F/F_{Si}: DEM (points, averages over {/Symbol t}/10); F_S(U(t)) + C_{AM} {/Symbol r} V dU/dt with the fitted C_{AM} = 0.88 (solid) and with Eq. (1) (dotted)'
set grid
set key top left font ',9'
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-44.829881365716:365.44578313253]
plot 'fig3_paper.csv' index 0 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 8.3), 'fig3_paper_theory.csv' index 0 using 2:3 with lines lw 2 lc 'red' notitle, '' index 0 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.94899018079302 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-44.829881365716:196]
plot 'fig3_paper.csv' index 1 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 15.625), 'fig3_paper_theory.csv' index 1 using 2:3 with lines lw 2 lc 'red' notitle, '' index 1 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.84219411815102 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-44.829881365716:100]
plot 'fig3_paper.csv' index 2 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 31.25), 'fig3_paper_theory.csv' index 2 using 2:3 with lines lw 2 lc 'red' notitle, '' index 2 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.84692459708464 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-34:52]
plot 'fig3_paper.csv' index 3 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 62.5), 'fig3_paper_theory.csv' index 3 using 2:3 with lines lw 2 lc 'red' notitle, '' index 3 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.7599249298026 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-18:28]
plot 'fig3_paper.csv' index 4 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 125), 'fig3_paper_theory.csv' index 4 using 2:3 with lines lw 2 lc 'red' notitle, '' index 4 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.78604098527198 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-10:16]
plot 'fig3_paper.csv' index 5 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 250), 'fig3_paper_theory.csv' index 5 using 2:3 with lines lw 2 lc 'red' notitle, '' index 5 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.81949841580547 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-7.33333333333333:12]
plot 'fig3_paper.csv' index 6 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 375), 'fig3_paper_theory.csv' index 6 using 2:3 with lines lw 2 lc 'red' notitle, '' index 6 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.80549274753634 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-6:10]
plot 'fig3_paper.csv' index 7 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 500), 'fig3_paper_theory.csv' index 7 using 2:3 with lines lw 2 lc 'red' notitle, '' index 7 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.74266371125457 dt 2 lc 'gray50' notitle
unset multiplot
set terminal svg size 1100,800 dynamic
set output '../fig3_paper.svg.tmp'
set datafile separator ','
set multiplot layout 3,3 title 'F/F_{Si}: DEM (points, averages over {/Symbol t}/10); F_S(U(t)) + C_{AM} {/Symbol r} V dU/dt with the fitted C_{AM} = 0.88 (solid) and with Eq. (1) (dotted)'
set grid
set key top left font ',9'
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-44.829881365716:365.44578313253]
plot 'fig3_paper.csv' index 0 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 8.3), 'fig3_paper_theory.csv' index 0 using 2:3 with lines lw 2 lc 'red' notitle, '' index 0 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.94899018079302 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-44.829881365716:196]
plot 'fig3_paper.csv' index 1 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 15.625), 'fig3_paper_theory.csv' index 1 using 2:3 with lines lw 2 lc 'red' notitle, '' index 1 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.84219411815102 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-44.829881365716:100]
plot 'fig3_paper.csv' index 2 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 31.25), 'fig3_paper_theory.csv' index 2 using 2:3 with lines lw 2 lc 'red' notitle, '' index 2 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.84692459708464 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-34:52]
plot 'fig3_paper.csv' index 3 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 62.5), 'fig3_paper_theory.csv' index 3 using 2:3 with lines lw 2 lc 'red' notitle, '' index 3 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.7599249298026 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-18:28]
plot 'fig3_paper.csv' index 4 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 125), 'fig3_paper_theory.csv' index 4 using 2:3 with lines lw 2 lc 'red' notitle, '' index 4 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.78604098527198 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-10:16]
plot 'fig3_paper.csv' index 5 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 250), 'fig3_paper_theory.csv' index 5 using 2:3 with lines lw 2 lc 'red' notitle, '' index 5 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.81949841580547 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-7.33333333333333:12]
plot 'fig3_paper.csv' index 6 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 375), 'fig3_paper_theory.csv' index 6 using 2:3 with lines lw 2 lc 'red' notitle, '' index 6 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.80549274753634 dt 2 lc 'gray50' notitle
set xlabel 't - t_a [ms]'
set ylabel 'F / F_{Si}'
set xrange [-6:10]
plot 'fig3_paper.csv' index 7 using 2:3 with linespoints pt 7 ps 0.5 lc 'black' title sprintf('{/Symbol G} = %g m/s^2', 500), 'fig3_paper_theory.csv' index 7 using 2:3 with lines lw 2 lc 'red' notitle, '' index 7 using 2:4 with lines lw 1.5 dt 3 lc 'blue' notitle, 1 dt 2 lc 'gray50' notitle, 2.74266371125457 dt 2 lc 'gray50' notitle
unset multiplot
