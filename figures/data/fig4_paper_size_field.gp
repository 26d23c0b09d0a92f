# fig4_paper_size_field: addedmass figure all --preset paper --available --out figures
set terminal pngcairo size 900,650 font 'DejaVu Sans,11'
set output '../fig4_paper_size_field.png.tmp'
set datafile separator ','
set xlabel '(r - R) / D'
set ylabel 'amplitude'
set grid
set key top right font ',8'
set xrange [0:3]
set title 'u/U = A_r cos {/Symbol q} e_r + A_{/Symbol q} sin {/Symbol q} e_{/Symbol q} around the intruder; solid: fit of A_r; dashed: the paper''s {/Symbol l}/D = 1/4 + 2 d/D' font ',10'
plot 'fig4_paper_size_profiles.csv' index 0 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#1f77b4' title 'A_r, d/D = 1', '' index 0 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#7fb8e0' title 'A_{/Symbol q}, d/D = 1', 0.600542*exp(-x/2.33075) lc rgb '#1f77b4' notitle, exp(-x/2.25) dt 2 lc rgb '#1f77b4' notitle, \
  'fig4_paper_size_profiles.csv' index 1 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title 'A_r, d/D = 0.5', '' index 1 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#f08c8d' title 'A_{/Symbol q}, d/D = 0.5', 0.644574*exp(-x/1.56755) lc rgb '#d62728' notitle, exp(-x/1.25) dt 2 lc rgb '#d62728' notitle, \
  'fig4_paper_size_profiles.csv' index 2 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#2ca02c' title 'A_r, d/D = 0.333', '' index 2 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#98d98e' title 'A_{/Symbol q}, d/D = 0.333', 0.895583*exp(-x/0.993119) lc rgb '#2ca02c' notitle, exp(-x/0.916667) dt 2 lc rgb '#2ca02c' notitle, \
  'fig4_paper_size_profiles.csv' index 3 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#ff7f0e' title 'A_r, d/D = 0.2', '' index 3 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#ffbf80' title 'A_{/Symbol q}, d/D = 0.2', 0.84949*exp(-x/0.77783) lc rgb '#ff7f0e' notitle, exp(-x/0.65) dt 2 lc rgb '#ff7f0e' notitle, \
  'fig4_paper_size_profiles.csv' index 4 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#9467bd' title 'A_r, d/D = 0.133', '' index 4 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#c9b3e0' title 'A_{/Symbol q}, d/D = 0.133', 1.00096*exp(-x/0.523768) lc rgb '#9467bd' notitle, exp(-x/0.516667) dt 2 lc rgb '#9467bd' notitle, \
  'fig4_paper_size_profiles.csv' index 5 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#8c564b' title 'A_r, d/D = 0.1', '' index 5 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#c9a39b' title 'A_{/Symbol q}, d/D = 0.1', 1.03328*exp(-x/0.471893) lc rgb '#8c564b' notitle, exp(-x/0.45) dt 2 lc rgb '#8c564b' notitle, \
  'fig4_paper_size_profiles.csv' index 6 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#1f77b4' title 'A_r, d/D = 0.067', '' index 6 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#7fb8e0' title 'A_{/Symbol q}, d/D = 0.067', 1.01062*exp(-x/0.408764) lc rgb '#1f77b4' notitle, exp(-x/0.383333) dt 2 lc rgb '#1f77b4' notitle, \
  'fig4_paper_size_profiles.csv' index 7 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title 'A_r, d/D = 0.05', '' index 7 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#f08c8d' title 'A_{/Symbol q}, d/D = 0.05', 1.04669*exp(-x/0.34873) lc rgb '#d62728' notitle, exp(-x/0.35) dt 2 lc rgb '#d62728' notitle, \
  'fig4_paper_size_profiles.csv' index 8 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#2ca02c' title 'A_r, d/D = 0.033', '' index 8 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#98d98e' title 'A_{/Symbol q}, d/D = 0.033', 1.0074*exp(-x/0.326872) lc rgb '#2ca02c' notitle, exp(-x/0.316667) dt 2 lc rgb '#2ca02c' notitle, \
  'fig4_paper_size_profiles.csv' index 9 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#ff7f0e' title 'A_r, d/D = 0.02', '' index 9 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#ffbf80' title 'A_{/Symbol q}, d/D = 0.02', 1.00069*exp(-x/0.368806) lc rgb '#ff7f0e' notitle, exp(-x/0.29) dt 2 lc rgb '#ff7f0e' notitle
unset multiplot
set terminal svg size 900,650 dynamic
set output '../fig4_paper_size_field.svg.tmp'
set datafile separator ','
set xlabel '(r - R) / D'
set ylabel 'amplitude'
set grid
set key top right font ',8'
set xrange [0:3]
set title 'u/U = A_r cos {/Symbol q} e_r + A_{/Symbol q} sin {/Symbol q} e_{/Symbol q} around the intruder; solid: fit of A_r; dashed: the paper''s {/Symbol l}/D = 1/4 + 2 d/D' font ',10'
plot 'fig4_paper_size_profiles.csv' index 0 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#1f77b4' title 'A_r, d/D = 1', '' index 0 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#7fb8e0' title 'A_{/Symbol q}, d/D = 1', 0.600542*exp(-x/2.33075) lc rgb '#1f77b4' notitle, exp(-x/2.25) dt 2 lc rgb '#1f77b4' notitle, \
  'fig4_paper_size_profiles.csv' index 1 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title 'A_r, d/D = 0.5', '' index 1 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#f08c8d' title 'A_{/Symbol q}, d/D = 0.5', 0.644574*exp(-x/1.56755) lc rgb '#d62728' notitle, exp(-x/1.25) dt 2 lc rgb '#d62728' notitle, \
  'fig4_paper_size_profiles.csv' index 2 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#2ca02c' title 'A_r, d/D = 0.333', '' index 2 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#98d98e' title 'A_{/Symbol q}, d/D = 0.333', 0.895583*exp(-x/0.993119) lc rgb '#2ca02c' notitle, exp(-x/0.916667) dt 2 lc rgb '#2ca02c' notitle, \
  'fig4_paper_size_profiles.csv' index 3 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#ff7f0e' title 'A_r, d/D = 0.2', '' index 3 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#ffbf80' title 'A_{/Symbol q}, d/D = 0.2', 0.84949*exp(-x/0.77783) lc rgb '#ff7f0e' notitle, exp(-x/0.65) dt 2 lc rgb '#ff7f0e' notitle, \
  'fig4_paper_size_profiles.csv' index 4 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#9467bd' title 'A_r, d/D = 0.133', '' index 4 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#c9b3e0' title 'A_{/Symbol q}, d/D = 0.133', 1.00096*exp(-x/0.523768) lc rgb '#9467bd' notitle, exp(-x/0.516667) dt 2 lc rgb '#9467bd' notitle, \
  'fig4_paper_size_profiles.csv' index 5 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#8c564b' title 'A_r, d/D = 0.1', '' index 5 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#c9a39b' title 'A_{/Symbol q}, d/D = 0.1', 1.03328*exp(-x/0.471893) lc rgb '#8c564b' notitle, exp(-x/0.45) dt 2 lc rgb '#8c564b' notitle, \
  'fig4_paper_size_profiles.csv' index 6 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#1f77b4' title 'A_r, d/D = 0.067', '' index 6 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#7fb8e0' title 'A_{/Symbol q}, d/D = 0.067', 1.01062*exp(-x/0.408764) lc rgb '#1f77b4' notitle, exp(-x/0.383333) dt 2 lc rgb '#1f77b4' notitle, \
  'fig4_paper_size_profiles.csv' index 7 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title 'A_r, d/D = 0.05', '' index 7 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#f08c8d' title 'A_{/Symbol q}, d/D = 0.05', 1.04669*exp(-x/0.34873) lc rgb '#d62728' notitle, exp(-x/0.35) dt 2 lc rgb '#d62728' notitle, \
  'fig4_paper_size_profiles.csv' index 8 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#2ca02c' title 'A_r, d/D = 0.033', '' index 8 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#98d98e' title 'A_{/Symbol q}, d/D = 0.033', 1.0074*exp(-x/0.326872) lc rgb '#2ca02c' notitle, exp(-x/0.316667) dt 2 lc rgb '#2ca02c' notitle, \
  'fig4_paper_size_profiles.csv' index 9 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#ff7f0e' title 'A_r, d/D = 0.02', '' index 9 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#ffbf80' title 'A_{/Symbol q}, d/D = 0.02', 1.00069*exp(-x/0.368806) lc rgb '#ff7f0e' notitle, exp(-x/0.29) dt 2 lc rgb '#ff7f0e' notitle
unset multiplot
