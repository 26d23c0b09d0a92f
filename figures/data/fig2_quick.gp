# fig2_quick: addedmass figure all --preset quick --out figures
set terminal pngcairo size 900,650 font 'DejaVu Sans,11'
set output '../fig2_quick.png.tmp'
set datafile separator ','
set datafile columnheaders
set multiplot
set logscale xy
set xrange [0.2:20]
set yrange [0.3:200]
set xlabel 'Fr = U / (g h)^{1/2}'
set ylabel 'F_S / ({/Symbol r} g h D d)   ({/Symbol r} nominal)'
set key top left
set grid
plot 'fig2_quick.csv' using "froude":"norm_nominal":"norm_nominal_error" with yerrorbars pt 7 lc 'black' title 'DEM (this project)', \
  1 dt 2 lw 2 lc 'gray40' title 'paper: plateau 1', 0.4*x**2 dt 3 lw 2 lc 'gray20' title 'paper: 0.4 Fr^2', \
  (x <= 0.5 ? 1.78787 : 1/0) lc 'blue' title sprintf('fit: plateau %.2f (Fr <= 0.5)', 1.78787), 0.497752*x**2 lc 'red' title sprintf('fit: %.2f Fr^2', 0.497752)
set object 1 rectangle from screen 0.11,0.43 to screen 0.55,0.79 behind fillcolor rgb 'white' fillstyle solid noborder
set origin 0.12,0.43
set size 0.42,0.36
unset logscale
set xrange [1.5:6.5]
set yrange [0:17.3874]
set xlabel 'Fr' offset 0,0.3 font ',9'
set ylabel 'F_S / ({/Symbol r} g h D d)' offset 0.5,0 font ',9'
set key bottom right font ',8'
plot 'fig2_quick.csv' using "froude":"norm_nominal":"norm_nominal_error" with yerrorbars pt 7 lc 'black' notitle, 3.2*x-3.3 dt 2 lw 2 lc 'gray40' title 'paper: 3.2 Fr - 3.3', 3.58682*x+(-4.23606) lc 'dark-green' title sprintf('fit: %.2f Fr %+.2f (2 <= Fr <= 6)', 3.58682, -4.23606)
unset multiplot
set terminal svg size 900,650 dynamic
set output '../fig2_quick.svg.tmp'
set datafile separator ','
set datafile columnheaders
set multiplot
set logscale xy
set xrange [0.2:20]
set yrange [0.3:200]
set xlabel 'Fr = U / (g h)^{1/2}'
set ylabel 'F_S / ({/Symbol r} g h D d)   ({/Symbol r} nominal)'
set key top left
set grid
plot 'fig2_quick.csv' using "froude":"norm_nominal":"norm_nominal_error" with yerrorbars pt 7 lc 'black' title 'DEM (this project)', \
  1 dt 2 lw 2 lc 'gray40' title 'paper: plateau 1', 0.4*x**2 dt 3 lw 2 lc 'gray20' title 'paper: 0.4 Fr^2', \
  (x <= 0.5 ? 1.78787 : 1/0) lc 'blue' title sprintf('fit: plateau %.2f (Fr <= 0.5)', 1.78787), 0.497752*x**2 lc 'red' title sprintf('fit: %.2f Fr^2', 0.497752)
set object 1 rectangle from screen 0.11,0.43 to screen 0.55,0.79 behind fillcolor rgb 'white' fillstyle solid noborder
set origin 0.12,0.43
set size 0.42,0.36
unset logscale
set xrange [1.5:6.5]
set yrange [0:17.3874]
set xlabel 'Fr' offset 0,0.3 font ',9'
set ylabel 'F_S / ({/Symbol r} g h D d)' offset 0.5,0 font ',9'
set key bottom right font ',8'
plot 'fig2_quick.csv' using "froude":"norm_nominal":"norm_nominal_error" with yerrorbars pt 7 lc 'black' notitle, 3.2*x-3.3 dt 2 lw 2 lc 'gray40' title 'paper: 3.2 Fr - 3.3', 3.58682*x+(-4.23606) lc 'dark-green' title sprintf('fit: %.2f Fr %+.2f (2 <= Fr <= 6)', 3.58682, -4.23606)
unset multiplot
