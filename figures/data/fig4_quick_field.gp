# fig4_quick_field: addedmass figure all --preset quick --out figures
set terminal pngcairo size 900,650 font 'DejaVu Sans,11'
set output '../fig4_quick_field.png.tmp'
set datafile separator ','
set xlabel '(r - R) / D'
set ylabel 'amplitude'
set grid
set key top right font ',8'
set xrange [0:1.5]
set title 'u/U = A_r cos {/Symbol q} e_r + A_{/Symbol q} sin {/Symbol q} e_{/Symbol q} around the intruder; solid: fit of A_r; dashed: the paper''s {/Symbol l}/D = 1/4 + 2 d/D' font ',10'
plot 'fig4_quick_profiles.csv' index 0 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#1f77b4' title 'A_r, d/D = 0.067', '' index 0 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#7fb8e0' title 'A_{/Symbol q}, d/D = 0.067', 1.02207*exp(-x/0.55553) lc rgb '#1f77b4' notitle, exp(-x/0.383333) dt 2 lc rgb '#1f77b4' notitle
unset multiplot
set terminal svg size 900,650 dynamic
set output '../fig4_quick_field.svg.tmp'
set datafile separator ','
set xlabel '(r - R) / D'
set ylabel 'amplitude'
set grid
set key top right font ',8'
set xrange [0:1.5]
set title 'u/U = A_r cos {/Symbol q} e_r + A_{/Symbol q} sin {/Symbol q} e_{/Symbol q} around the intruder; solid: fit of A_r; dashed: the paper''s {/Symbol l}/D = 1/4 + 2 d/D' font ',10'
plot 'fig4_quick_profiles.csv' index 0 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#1f77b4' title 'A_r, d/D = 0.067', '' index 0 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#7fb8e0' title 'A_{/Symbol q}, d/D = 0.067', 1.02207*exp(-x/0.55553) lc rgb '#1f77b4' notitle, exp(-x/0.383333) dt 2 lc rgb '#1f77b4' notitle
unset multiplot
