# sphere_paper_field: addedmass figure all --preset paper --available --out figures
set terminal pngcairo size 900,650 font 'DejaVu Sans,11'
set output '../sphere_paper_field.png.tmp'
set datafile separator ','
set xlabel '(r - R) / D'
set ylabel 'amplitude'
set grid
set key top right font ',8'
set xrange [0:3]
set title 'u/U = A_r cos {/Symbol q} e_r + A_{/Symbol q} sin {/Symbol q} e_{/Symbol q} around the intruder; solid: fit of A_r; dashed: the paper''s {/Symbol l}/D = 1/4 + 2 d/D' font ',10'
plot 'sphere_paper_profiles.csv' index 0 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#1f77b4' title 'A_r, d/D = 0.5', '' index 0 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#7fb8e0' title 'A_{/Symbol q}, d/D = 0.5', 0.741285*exp(-x/0.606276) lc rgb '#1f77b4' notitle, exp(-x/1.25) dt 2 lc rgb '#1f77b4' notitle, \
  'sphere_paper_profiles.csv' index 1 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title 'A_r, d/D = 0.333', '' index 1 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#f08c8d' title 'A_{/Symbol q}, d/D = 0.333', 0.871258*exp(-x/0.447056) lc rgb '#d62728' notitle, exp(-x/0.916667) dt 2 lc rgb '#d62728' notitle, \
  'sphere_paper_profiles.csv' index 2 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#2ca02c' title 'A_r, d/D = 0.2', '' index 2 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#98d98e' title 'A_{/Symbol q}, d/D = 0.2', 1.04328*exp(-x/0.303363) lc rgb '#2ca02c' notitle, exp(-x/0.65) dt 2 lc rgb '#2ca02c' notitle, \
  'sphere_paper_profiles.csv' index 3 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#ff7f0e' title 'A_r, d/D = 0.133', '' index 3 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#ffbf80' title 'A_{/Symbol q}, d/D = 0.133', 1.19994*exp(-x/0.219968) lc rgb '#ff7f0e' notitle, exp(-x/0.516667) dt 2 lc rgb '#ff7f0e' notitle, \
  'sphere_paper_profiles.csv' index 4 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#9467bd' title 'A_r, d/D = 0.1', '' index 4 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#c9b3e0' title 'A_{/Symbol q}, d/D = 0.1', 1.10496*exp(-x/0.212711) lc rgb '#9467bd' notitle, exp(-x/0.45) dt 2 lc rgb '#9467bd' notitle
unset multiplot
set terminal svg size 900,650 dynamic
set output '../sphere_paper_field.svg.tmp'
set datafile separator ','
set xlabel '(r - R) / D'
set ylabel 'amplitude'
set grid
set key top right font ',8'
set xrange [0:3]
set title 'u/U = A_r cos {/Symbol q} e_r + A_{/Symbol q} sin {/Symbol q} e_{/Symbol q} around the intruder; solid: fit of A_r; dashed: the paper''s {/Symbol l}/D = 1/4 + 2 d/D' font ',10'
plot 'sphere_paper_profiles.csv' index 0 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#1f77b4' title 'A_r, d/D = 0.5', '' index 0 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#7fb8e0' title 'A_{/Symbol q}, d/D = 0.5', 0.741285*exp(-x/0.606276) lc rgb '#1f77b4' notitle, exp(-x/1.25) dt 2 lc rgb '#1f77b4' notitle, \
  'sphere_paper_profiles.csv' index 1 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title 'A_r, d/D = 0.333', '' index 1 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#f08c8d' title 'A_{/Symbol q}, d/D = 0.333', 0.871258*exp(-x/0.447056) lc rgb '#d62728' notitle, exp(-x/0.916667) dt 2 lc rgb '#d62728' notitle, \
  'sphere_paper_profiles.csv' index 2 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#2ca02c' title 'A_r, d/D = 0.2', '' index 2 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#98d98e' title 'A_{/Symbol q}, d/D = 0.2', 1.04328*exp(-x/0.303363) lc rgb '#2ca02c' notitle, exp(-x/0.65) dt 2 lc rgb '#2ca02c' notitle, \
  'sphere_paper_profiles.csv' index 3 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#ff7f0e' title 'A_r, d/D = 0.133', '' index 3 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#ffbf80' title 'A_{/Symbol q}, d/D = 0.133', 1.19994*exp(-x/0.219968) lc rgb '#ff7f0e' notitle, exp(-x/0.516667) dt 2 lc rgb '#ff7f0e' notitle, \
  'sphere_paper_profiles.csv' index 4 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#9467bd' title 'A_r, d/D = 0.1', '' index 4 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#c9b3e0' title 'A_{/Symbol q}, d/D = 0.1', 1.10496*exp(-x/0.212711) lc rgb '#9467bd' notitle, exp(-x/0.45) dt 2 lc rgb '#9467bd' notitle
unset multiplot
