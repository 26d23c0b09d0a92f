# sphere_paper_steady: addedmass figure all --preset paper --available --out figures
set terminal pngcairo size 900,650 font 'DejaVu Sans,11'
set output '../sphere_paper_steady.png.tmp'
set datafile separator ','
set datafile columnheaders
set logscale xy
set xrange [0.2:30]
set xlabel 'Fr = U / (g h)^{1/2}'
set ylabel 'F_S / ({/Symbol r} g h D w)'
set key top left font ',9'
set grid
set title 'Steady drag: the sphere (w = D, 3D) and the disk (w = d, 2D)' font ',10'
plot 'sphere_paper_steady.csv' using "froude":"norm_nominal":"norm_nominal_error" with yerrorbars pt 7 ps 1.3 lc 'blue' title 'sphere, D = 5 d', \
  (x < 2 ? 3.09587 : 1/0) dt 2 lc 'blue' title 'sphere: quasi-static C_{Dqs}', \
  (x > 4 ? 0.702705 * x**2 : 1/0) dt 3 lc 'blue' title 'sphere: (C_{Di}/2) Fr^2', \
  'fig2_paper.csv' using "froude":"norm_nominal":"norm_nominal_error" with yerrorbars pt 6 ps 1.1 lc 'dark-orange' title 'disk, D = 15 d (Fig. 2b)'
unset multiplot
set terminal svg size 900,650 dynamic
set output '../sphere_paper_steady.svg.tmp'
set datafile separator ','
set datafile columnheaders
set logscale xy
set xrange [0.2:30]
set xlabel 'Fr = U / (g h)^{1/2}'
set ylabel 'F_S / ({/Symbol r} g h D w)'
set key top left font ',9'
set grid
set title 'Steady drag: the sphere (w = D, 3D) and the disk (w = d, 2D)' font ',10'
plot 'sphere_paper_steady.csv' using "froude":"norm_nominal":"norm_nominal_error" with yerrorbars pt 7 ps 1.3 lc 'blue' title 'sphere, D = 5 d', \
  (x < 2 ? 3.09587 : 1/0) dt 2 lc 'blue' title 'sphere: quasi-static C_{Dqs}', \
  (x > 4 ? 0.702705 * x**2 : 1/0) dt 3 lc 'blue' title 'sphere: (C_{Di}/2) Fr^2', \
  'fig2_paper.csv' using "froude":"norm_nominal":"norm_nominal_error" with yerrorbars pt 6 ps 1.1 lc 'dark-orange' title 'disk, D = 15 d (Fig. 2b)'
unset multiplot
