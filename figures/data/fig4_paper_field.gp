# fig4_paper_field: addedmass figure all --preset paper --available --out figures
set terminal pngcairo size 900,650 font 'DejaVu Sans,11'
set output '../fig4_paper_field.png.tmp'
set datafile separator ','
set xlabel '(r - R) / D'
set ylabel 'amplitude'
set grid
set key top right font ',8'
set xrange [0:1.5]
set title 'u/U = A_r cos {/Symbol q} e_r + A_{/Symbol q} sin {/Symbol q} e_{/Symbol q} around the intruder; solid: fit of A_r; dashed: the paper''s {/Symbol l}/D = 1/4 + 2 d/D' font ',10'
plot 'fig4_paper_profiles.csv' index 0 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#1f77b4' title 'A_r, d/D = 0.2', '' index 0 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#7fb8e0' title 'A_{/Symbol q}, d/D = 0.2', 0.989981*exp(-x/0.902961) lc rgb '#1f77b4' notitle, exp(-x/0.65) dt 2 lc rgb '#1f77b4' notitle, \
  'fig4_paper_profiles.csv' index 1 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title 'A_r, d/D = 0.1', '' index 1 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#f08c8d' title 'A_{/Symbol q}, d/D = 0.1', 1.04235*exp(-x/0.594119) lc rgb '#d62728' notitle, exp(-x/0.45) dt 2 lc rgb '#d62728' notitle, \
  'fig4_paper_profiles.csv' index 2 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#2ca02c' title 'A_r, d/D = 0.067', '' index 2 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#98d98e' title 'A_{/Symbol q}, d/D = 0.067', 1.02384*exp(-x/0.528785) lc rgb '#2ca02c' notitle, exp(-x/0.383333) dt 2 lc rgb '#2ca02c' notitle, \
  'fig4_paper_profiles.csv' index 3 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#ff7f0e' title 'A_r, d/D = 0.033', '' index 3 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#ffbf80' title 'A_{/Symbol q}, d/D = 0.033', 0.987016*exp(-x/0.454161) lc rgb '#ff7f0e' notitle, exp(-x/0.316667) dt 2 lc rgb '#ff7f0e' notitle
unset multiplot
set terminal svg size 900,650 dynamic
set output '../fig4_paper_field.svg.tmp'
set datafile separator ','
set xlabel '(r - R) / D'
set ylabel 'amplitude'
set grid
set key top right font ',8'
set xrange [0:1.5]
set title 'u/U = A_r cos {/Symbol q} e_r + A_{/Symbol q} sin {/Symbol q} e_{/Symbol q} around the intruder; solid: fit of A_r; dashed: the paper''s {/Symbol l}/D = 1/4 + 2 d/D' font ',10'
plot 'fig4_paper_profiles.csv' index 0 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#1f77b4' title 'A_r, d/D = 0.2', '' index 0 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#7fb8e0' title 'A_{/Symbol q}, d/D = 0.2', 0.989981*exp(-x/0.902961) lc rgb '#1f77b4' notitle, exp(-x/0.65) dt 2 lc rgb '#1f77b4' notitle, \
  'fig4_paper_profiles.csv' index 1 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title 'A_r, d/D = 0.1', '' index 1 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#f08c8d' title 'A_{/Symbol q}, d/D = 0.1', 1.04235*exp(-x/0.594119) lc rgb '#d62728' notitle, exp(-x/0.45) dt 2 lc rgb '#d62728' notitle, \
  'fig4_paper_profiles.csv' index 2 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#2ca02c' title 'A_r, d/D = 0.067', '' index 2 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#98d98e' title 'A_{/Symbol q}, d/D = 0.067', 1.02384*exp(-x/0.528785) lc rgb '#2ca02c' notitle, exp(-x/0.383333) dt 2 lc rgb '#2ca02c' notitle, \
  'fig4_paper_profiles.csv' index 3 using 2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#ff7f0e' title 'A_r, d/D = 0.033', '' index 3 using 2:5:6 with yerrorbars pt 6 ps 0.6 lc rgb '#ffbf80' title 'A_{/Symbol q}, d/D = 0.033', 0.987016*exp(-x/0.454161) lc rgb '#ff7f0e' notitle, exp(-x/0.316667) dt 2 lc rgb '#ff7f0e' notitle
unset multiplot
