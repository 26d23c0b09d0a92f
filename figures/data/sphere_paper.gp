# sphere_paper: addedmass figure all --preset paper --available --out figures
set terminal pngcairo size 900,650 font 'DejaVu Sans,11'
set output '../sphere_paper.png.tmp'
set datafile separator ','
set datafile columnheaders
set logscale xy
set xrange [0.008:1.3]
set yrange [0.2:30]
set xtics ('0.01' 0.01,'0.02' 0.02,'0.05' 0.05,'0.1' 0.1,'0.2' 0.2,'0.5' 0.5,'1' 1)
set ytics ('0.2' 0.2,'0.5' 0.5,'1' 1,'2' 2,'5' 5,'10' 10,'20' 20)
set xlabel 'd/D'
set ylabel 'C_{AM}'
set key top left font ',9'
set grid
set title 'A sphere in 3D: C_{AM} against d/D (ramps 1 -> 2 m/s, tau = 1-8 ms)' font ',10'
plot 'sphere_paper_theory.csv' using "d_over_D":"eq1_sphere" with lines lw 2 lc 'black' title 'sphere, Eq. (1) in 3D, {/Symbol l} = D/4 + 2d', \
  0.5 with lines dt 2 lc 'gray40' title 'sphere, potential flow (1/2)', \
  'sphere_paper.csv' using "d_over_D":"cam_impulse":"cam_impulse_error" with yerrorbars pt 7 ps 1.3 lc 'blue' title 'sphere, impulse estimator (ramp + 5 T)', \
  'sphere_paper.csv' using "d_over_D":"cam_lag_corrected":"cam_lag_corrected_error" with yerrorbars pt 5 ps 1.1 lc 'purple' title 'sphere, the paper''s estimator at tau = 2 ms, lag-corrected', \
  'sphere_paper.csv' using "d_over_D":"cam_nominal":"cam_nominal_total_error" with yerrorbars pt 6 ps 1.3 lc 'red' title 'sphere, the paper''s estimator', \
  'sphere_paper_field.csv' using "d_over_D":(column("resolved") > 0 ? column("cam_eq1_fitted") : NaN):"cam_eq1_fitted_error" with yerrorbars pt 8 ps 1.3 lc 'dark-green' title 'sphere, Eq. (1) in 3D at the measured {/Symbol l}'
unset multiplot
set terminal svg size 900,650 dynamic
set output '../sphere_paper.svg.tmp'
set datafile separator ','
set datafile columnheaders
set logscale xy
set xrange [0.008:1.3]
set yrange [0.2:30]
set xtics ('0.01' 0.01,'0.02' 0.02,'0.05' 0.05,'0.1' 0.1,'0.2' 0.2,'0.5' 0.5,'1' 1)
set ytics ('0.2' 0.2,'0.5' 0.5,'1' 1,'2' 2,'5' 5,'10' 10,'20' 20)
set xlabel 'd/D'
set ylabel 'C_{AM}'
set key top left font ',9'
set grid
set title 'A sphere in 3D: C_{AM} against d/D (ramps 1 -> 2 m/s, tau = 1-8 ms)' font ',10'
plot 'sphere_paper_theory.csv' using "d_over_D":"eq1_sphere" with lines lw 2 lc 'black' title 'sphere, Eq. (1) in 3D, {/Symbol l} = D/4 + 2d', \
  0.5 with lines dt 2 lc 'gray40' title 'sphere, potential flow (1/2)', \
  'sphere_paper.csv' using "d_over_D":"cam_impulse":"cam_impulse_error" with yerrorbars pt 7 ps 1.3 lc 'blue' title 'sphere, impulse estimator (ramp + 5 T)', \
  'sphere_paper.csv' using "d_over_D":"cam_lag_corrected":"cam_lag_corrected_error" with yerrorbars pt 5 ps 1.1 lc 'purple' title 'sphere, the paper''s estimator at tau = 2 ms, lag-corrected', \
  'sphere_paper.csv' using "d_over_D":"cam_nominal":"cam_nominal_total_error" with yerrorbars pt 6 ps 1.3 lc 'red' title 'sphere, the paper''s estimator', \
  'sphere_paper_field.csv' using "d_over_D":(column("resolved") > 0 ? column("cam_eq1_fitted") : NaN):"cam_eq1_fitted_error" with yerrorbars pt 8 ps 1.3 lc 'dark-green' title 'sphere, Eq. (1) in 3D at the measured {/Symbol l}'
unset multiplot
