# fig4_quick: addedmass figure all --preset quick --out figures
set terminal pngcairo size 900,650 font 'DejaVu Sans,11'
set output '../fig4_quick.png.tmp'
set datafile separator ','
set multiplot
set logscale xy
set xrange [1e-3:1]
set yrange [0.3:20]
set xlabel 'd/D'
set ylabel 'C_{AM}'
set key bottom right
set grid
plot 'fig4_quick_theory.csv' using 1:2 with lines lw 2 lc 'black' title 'Eq. (1), {/Symbol a} = 1/4 + 2 d/D', \
  'fig4_quick.csv' using 1:2:3 with yerrorbars pt 13 ps 1.5 lc 'red' title 'DEM, {/Symbol r} nominal', \
  '' using 1:5:6 with yerrorbars pt 12 ps 1.2 lc 'blue' title 'DEM, {/Symbol r} measured', \
  'fig4_quick_field.csv' using 1:7:8 with yerrorbars pt 9 ps 1.3 lc 'dark-green' title 'measured field, quadrature', \
  '' using 1:5:6 with yerrorbars pt 8 ps 1.3 lc 'dark-green' title 'measured field, Eq. (1) at its {/Symbol l}', \
  '-' using 1:2:3 with yerrorbars pt 6 lc 'gray40' title 'paper: 0.8 +- 0.1 at D = 15 d (drawn at 1.1 d/D)'
0.0733333,0.8,0.1
e
set origin 0.1,0.5
set size 0.45,0.45
unset logscale
set autoscale
set xlabel '{/Symbol r} V {/Symbol G} / F_{Si}' offset 0,0.8
set ylabel 'F_{AM} / F_{Si}' offset 1.5,0
set key top left font ',8'
plot 'fig4_quick_runs.csv' using ($3==15 && $4==1000 ? $12 : NaN):13:14 with yerrorbars pt 4 lc 'black' title '{/Symbol r} = 10^3', \
  '' using ($3==15 && $4!=1000 ? $12 : NaN):13:14 with yerrorbars pt 2 lc 'dark-green' title '{/Symbol r} = 10^2, 10^4', \
  0.8*x dt 2 lc 'gray40' title '0.8 (paper)', 0.844038*x lc 'red' title 'fit'
unset multiplot
set terminal svg size 900,650 dynamic
set output '../fig4_quick.svg.tmp'
set datafile separator ','
set multiplot
set logscale xy
set xrange [1e-3:1]
set yrange [0.3:20]
set xlabel 'd/D'
set ylabel 'C_{AM}'
set key bottom right
set grid
plot 'fig4_quick_theory.csv' using 1:2 with lines lw 2 lc 'black' title 'Eq. (1), {/Symbol a} = 1/4 + 2 d/D', \
  'fig4_quick.csv' using 1:2:3 with yerrorbars pt 13 ps 1.5 lc 'red' title 'DEM, {/Symbol r} nominal', \
  '' using 1:5:6 with yerrorbars pt 12 ps 1.2 lc 'blue' title 'DEM, {/Symbol r} measured', \
  'fig4_quick_field.csv' using 1:7:8 with yerrorbars pt 9 ps 1.3 lc 'dark-green' title 'measured field, quadrature', \
  '' using 1:5:6 with yerrorbars pt 8 ps 1.3 lc 'dark-green' title 'measured field, Eq. (1) at its {/Symbol l}', \
  '-' using 1:2:3 with yerrorbars pt 6 lc 'gray40' title 'paper: 0.8 +- 0.1 at D = 15 d (drawn at 1.1 d/D)'
0.0733333,0.8,0.1
e
set origin 0.1,0.5
set size 0.45,0.45
unset logscale
set autoscale
set xlabel '{/Symbol r} V {/Symbol G} / F_{Si}' offset 0,0.8
set ylabel 'F_{AM} / F_{Si}' offset 1.5,0
set key top left font ',8'
plot 'fig4_quick_runs.csv' using ($3==15 && $4==1000 ? $12 : NaN):13:14 with yerrorbars pt 4 lc 'black' title '{/Symbol r} = 10^3', \
  '' using ($3==15 && $4!=1000 ? $12 : NaN):13:14 with yerrorbars pt 2 lc 'dark-green' title '{/Symbol r} = 10^2, 10^4', \
  0.8*x dt 2 lc 'gray40' title '0.8 (paper)', 0.844038*x lc 'red' title 'fit'
unset multiplot
