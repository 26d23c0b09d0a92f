# precision_quick: addedmass figure precision --out figures --jobs 2
set terminal pngcairo size 1200,550 font 'DejaVu Sans,11'
set output '../precision_quick.png.tmp'
set datafile separator ','
set multiplot layout 1,2
set logscale x
set grid
set key top right font ',9'
set xlabel 'wall time of the runs on one core [s]'
set ylabel 'deviation of F_S from the reference [relative]'
set yrange [-0.4:0.4]
plot for [s in 'step_factor youngs_modulus container_length window'] 'precision_quick.csv' using ($10):((strcol(1) eq s && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):($8/$6) with yerrorbars pt 7 title s noenhanced, \
  0.05 dt 2 lc 'gray40' title '5%', -0.05 dt 2 lc 'gray40' notitle
set ylabel 'deviation of C_{AM} from the reference'
set yrange [-0.6:0.6]
plot for [s in 'step_factor youngs_modulus container_length'] 'precision_quick.csv' using ($10):((strcol(1) eq s && strcol(3) eq 'C_AM') ? $7 : NaN):8 with yerrorbars pt 7 title s noenhanced, \
  0.1 dt 2 lc 'gray40' title 'paper: +-0.1', -0.1 dt 2 lc 'gray40' notitle
unset multiplot
set terminal svg size 1200,550 dynamic
set output '../precision_quick.svg.tmp'
set datafile separator ','
set multiplot layout 1,2
set logscale x
set grid
set key top right font ',9'
set xlabel 'wall time of the runs on one core [s]'
set ylabel 'deviation of F_S from the reference [relative]'
set yrange [-0.4:0.4]
plot for [s in 'step_factor youngs_modulus container_length window'] 'precision_quick.csv' using ($10):((strcol(1) eq s && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):($8/$6) with yerrorbars pt 7 title s noenhanced, \
  0.05 dt 2 lc 'gray40' title '5%', -0.05 dt 2 lc 'gray40' notitle
set ylabel 'deviation of C_{AM} from the reference'
set yrange [-0.6:0.6]
plot for [s in 'step_factor youngs_modulus container_length'] 'precision_quick.csv' using ($10):((strcol(1) eq s && strcol(3) eq 'C_AM') ? $7 : NaN):8 with yerrorbars pt 7 title s noenhanced, \
  0.1 dt 2 lc 'gray40' title 'paper: +-0.1', -0.1 dt 2 lc 'gray40' notitle
unset multiplot
