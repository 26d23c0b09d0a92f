# fig4_quick: addedmass figure all --preset quick --out figures
set terminal pngcairo size 900,650 font 'DejaVu Sans,11'
set output '../fig4_quick.png.tmp'
set datafile separator ','
set datafile columnheaders
set multiplot
set logscale xy
set xrange [0.0416667:0.106667]
set yrange [0.595:5.40108]
set xtics ('0.05' 0.05,'0.1' 0.1)
set ytics ('0.7' 0.7,'1' 1,'1.5' 1.5,'2' 2,'3' 3,'5' 5)
set xlabel 'd/D'
set ylabel 'C_{AM}'
set key top right font ',9'
set grid
set title 'C_{AM} against d/D: DEM fits over each size''s ramps, {/Symbol r} nominal (with the bed''s measured {/Symbol r}: about 10% higher, in the data)' font ',10'
plot 'fig4_quick_theory.csv' using "d_over_D":"eq1" with lines lw 2 lc 'black' title 'Eq. (1), {/Symbol l} = D/4 + 2d', \
  'fig4_quick.csv' using "d_over_D":"cam_impulse":"cam_impulse_total_error" with yerrorbars pt 7 ps 1.3 lc 'blue' title 'DEM, impulse estimator (window: the ramp + 5 T)', \
  '' using "d_over_D":"cam_nominal":"cam_nominal_total_error" with yerrorbars pt 6 ps 1.3 lc 'red' title 'DEM, the paper''s estimator', \
  '' using "d_over_D":"cam_paper_common_tau":"cam_paper_common_tau_error" with yerrorbars pt 4 ps 1.1 lc 'dark-red' title 'DEM, the paper''s estimator at tau = 2 ms', \
  '' using "d_over_D":"cam_lag_corrected":"cam_lag_corrected_error" with yerrorbars pt 5 ps 1.1 lc 'purple' title 'the same, corrected for the lag T', \
  'fig4_quick_field.csv' using "d_over_D":(column("resolved") > 0 ? column("cam_field") : NaN):"cam_field_error" with yerrorbars pt 9 ps 1.3 lc 'dark-green' title 'measured field, quadrature', \
  '' using "d_over_D":(column("resolved") > 0 ? column("cam_eq1_fitted") : NaN):"cam_eq1_fitted_error" with yerrorbars pt 8 ps 1.3 lc 'dark-orange' title 'measured field, Eq. (1) at its {/Symbol l}', \
  '-' using 1:2:3 with yerrorbars pt 4 ps 1.3 lc 'gray40' title 'paper: 0.8 +- 0.1 at D = 15 d (drawn at 1.1 d/D)'
d_over_D,cam,cam_error
0.0733333,0.8,0.1
e
unset title
set object 1 rectangle from screen 0.08,0.48 to screen 0.53,0.92 behind fillcolor rgb 'white' fillstyle solid noborder
set origin 0.1,0.5
set size 0.42,0.42
unset logscale
set xrange [0:8.09]
set yrange [-0.544648:11.9823]
set xtics auto
set ytics auto
set xlabel '{/Symbol r} V {/Symbol G} / F_{Si}' offset 0,0.8
set ylabel 'F_{AM} / F_{Si}' offset 1.5,0
set key top left font ',8'
plot 'fig4_quick_runs.csv' using (column("D_over_d")==15 && column("density_nominal")==1000 ? column("x_inset") : NaN):"y_inset_impulse":"y_inset_impulse_error" with yerrorbars pt 7 lc 'blue' title 'impulse, {/Symbol r} = 10^3 kg/m^3', \
  '' using (column("D_over_d")==15 && column("density_nominal")==1000 ? column("x_inset") : NaN):"y_inset":"y_inset_error" with yerrorbars pt 6 lc 'red' title 'paper''s, {/Symbol r} = 10^3 kg/m^3', \
  0.8*x dt 2 lc 'gray40' title '0.8 (paper)', 0.844038*x lc 'red' title 'fit, paper''s', 1.24202*x lc 'blue' title 'fit, impulse'
unset multiplot
set terminal svg size 900,650 dynamic
set output '../fig4_quick.svg.tmp'
set datafile separator ','
set datafile columnheaders
set multiplot
set logscale xy
set xrange [0.0416667:0.106667]
set yrange [0.595:5.40108]
set xtics ('0.05' 0.05,'0.1' 0.1)
set ytics ('0.7' 0.7,'1' 1,'1.5' 1.5,'2' 2,'3' 3,'5' 5)
set xlabel 'd/D'
set ylabel 'C_{AM}'
set key top right font ',9'
set grid
set title 'C_{AM} against d/D: DEM fits over each size''s ramps, {/Symbol r} nominal (with the bed''s measured {/Symbol r}: about 10% higher, in the data)' font ',10'
plot 'fig4_quick_theory.csv' using "d_over_D":"eq1" with lines lw 2 lc 'black' title 'Eq. (1), {/Symbol l} = D/4 + 2d', \
  'fig4_quick.csv' using "d_over_D":"cam_impulse":"cam_impulse_total_error" with yerrorbars pt 7 ps 1.3 lc 'blue' title 'DEM, impulse estimator (window: the ramp + 5 T)', \
  '' using "d_over_D":"cam_nominal":"cam_nominal_total_error" with yerrorbars pt 6 ps 1.3 lc 'red' title 'DEM, the paper''s estimator', \
  '' using "d_over_D":"cam_paper_common_tau":"cam_paper_common_tau_error" with yerrorbars pt 4 ps 1.1 lc 'dark-red' title 'DEM, the paper''s estimator at tau = 2 ms', \
  '' using "d_over_D":"cam_lag_corrected":"cam_lag_corrected_error" with yerrorbars pt 5 ps 1.1 lc 'purple' title 'the same, corrected for the lag T', \
  'fig4_quick_field.csv' using "d_over_D":(column("resolved") > 0 ? column("cam_field") : NaN):"cam_field_error" with yerrorbars pt 9 ps 1.3 lc 'dark-green' title 'measured field, quadrature', \
  '' using "d_over_D":(column("resolved") > 0 ? column("cam_eq1_fitted") : NaN):"cam_eq1_fitted_error" with yerrorbars pt 8 ps 1.3 lc 'dark-orange' title 'measured field, Eq. (1) at its {/Symbol l}', \
  '-' using 1:2:3 with yerrorbars pt 4 ps 1.3 lc 'gray40' title 'paper: 0.8 +- 0.1 at D = 15 d (drawn at 1.1 d/D)'
d_over_D,cam,cam_error
0.0733333,0.8,0.1
e
unset title
set object 1 rectangle from screen 0.08,0.48 to screen 0.53,0.92 behind fillcolor rgb 'white' fillstyle solid noborder
set origin 0.1,0.5
set size 0.42,0.42
unset logscale
set xrange [0:8.09]
set yrange [-0.544648:11.9823]
set xtics auto
set ytics auto
set xlabel '{/Symbol r} V {/Symbol G} / F_{Si}' offset 0,0.8
set ylabel 'F_{AM} / F_{Si}' offset 1.5,0
set key top left font ',8'
plot 'fig4_quick_runs.csv' using (column("D_over_d")==15 && column("density_nominal")==1000 ? column("x_inset") : NaN):"y_inset_impulse":"y_inset_impulse_error" with yerrorbars pt 7 lc 'blue' title 'impulse, {/Symbol r} = 10^3 kg/m^3', \
  '' using (column("D_over_d")==15 && column("density_nominal")==1000 ? column("x_inset") : NaN):"y_inset":"y_inset_error" with yerrorbars pt 6 lc 'red' title 'paper''s, {/Symbol r} = 10^3 kg/m^3', \
  0.8*x dt 2 lc 'gray40' title '0.8 (paper)', 0.844038*x lc 'red' title 'fit, paper''s', 1.24202*x lc 'blue' title 'fit, impulse'
unset multiplot
