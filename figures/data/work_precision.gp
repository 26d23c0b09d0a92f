# work_precision: addedmass theory report --out figures
set terminal pngcairo size 1400,1000 font 'DejaVu Sans,10'
set output '../work_precision.png.tmp'
set datafile separator ','
set logscale xy
set format y '10^{%L}'
set format x '10^{%L}'
set xlabel 'time per C_{AM} [s]'
set ylabel 'worst accepted relative error, {/Symbol a} = 10^{-12} ... 10^{12}'
set key bottom right font ',8'
set grid
set yrange [1e-17:10]
set autoscale xfix
set offsets graph 0.04, graph 0.04, 0, 0
methods = 'gauss-laguerre gsl-qag gsl-qagiu boost-gauss-kronrod boost-exp-sinh auto'
set multiplot layout 2,2
set title '2D cylinder, in t = (r - R)/{/Symbol l}'
plot for [m in methods] 'work_precision_summary.csv' using ((strcol(1) eq m && strcol(2) eq 't' && $3 == 2) ? $6 : NaN):5 with linespoints pt 7 ps 0.6 title m, x/x*1e-14 with lines dt 3 lc 'gray' notitle
set title '3D sphere, in t = (r - R)/{/Symbol l}'
plot for [m in methods] 'work_precision_summary.csv' using ((strcol(1) eq m && strcol(2) eq 't' && $3 == 3) ? $6 : NaN):5 with linespoints pt 7 ps 0.6 title m, x/x*1e-14 with lines dt 3 lc 'gray' notitle
set title '2D cylinder, in the raw radius r/R (naive)'
plot for [m in methods] 'work_precision_summary.csv' using ((strcol(1) eq m && strcol(2) eq 'raw-r' && $3 == 2) ? $6 : NaN):5 with linespoints pt 7 ps 0.6 title m, x/x*1e-14 with lines dt 3 lc 'gray' notitle
set title '3D sphere, in the raw radius r/R (naive)'
plot for [m in methods] 'work_precision_summary.csv' using ((strcol(1) eq m && strcol(2) eq 'raw-r' && $3 == 3) ? $6 : NaN):5 with linespoints pt 7 ps 0.6 title m, x/x*1e-14 with lines dt 3 lc 'gray' notitle
unset multiplot
set terminal svg size 1400,1000 dynamic
set output '../work_precision.svg.tmp'
set datafile separator ','
set logscale xy
set format y '10^{%L}'
set format x '10^{%L}'
set xlabel 'time per C_{AM} [s]'
set ylabel 'worst accepted relative error, {/Symbol a} = 10^{-12} ... 10^{12}'
set key bottom right font ',8'
set grid
set yrange [1e-17:10]
set autoscale xfix
set offsets graph 0.04, graph 0.04, 0, 0
methods = 'gauss-laguerre gsl-qag gsl-qagiu boost-gauss-kronrod boost-exp-sinh auto'
set multiplot layout 2,2
set title '2D cylinder, in t = (r - R)/{/Symbol l}'
plot for [m in methods] 'work_precision_summary.csv' using ((strcol(1) eq m && strcol(2) eq 't' && $3 == 2) ? $6 : NaN):5 with linespoints pt 7 ps 0.6 title m, x/x*1e-14 with lines dt 3 lc 'gray' notitle
set title '3D sphere, in t = (r - R)/{/Symbol l}'
plot for [m in methods] 'work_precision_summary.csv' using ((strcol(1) eq m && strcol(2) eq 't' && $3 == 3) ? $6 : NaN):5 with linespoints pt 7 ps 0.6 title m, x/x*1e-14 with lines dt 3 lc 'gray' notitle
set title '2D cylinder, in the raw radius r/R (naive)'
plot for [m in methods] 'work_precision_summary.csv' using ((strcol(1) eq m && strcol(2) eq 'raw-r' && $3 == 2) ? $6 : NaN):5 with linespoints pt 7 ps 0.6 title m, x/x*1e-14 with lines dt 3 lc 'gray' notitle
set title '3D sphere, in the raw radius r/R (naive)'
plot for [m in methods] 'work_precision_summary.csv' using ((strcol(1) eq m && strcol(2) eq 'raw-r' && $3 == 3) ? $6 : NaN):5 with linespoints pt 7 ps 0.6 title m, x/x*1e-14 with lines dt 3 lc 'gray' notitle
unset multiplot
