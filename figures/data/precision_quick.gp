# precision_quick: addedmass figure precision --out figures --jobs 2
set terminal pngcairo size 1200,550 font 'DejaVu Sans,11'
set output '../precision_quick.png.tmp'
set datafile separator ','
set multiplot layout 1,2
set logscale x
set grid
set key top right font ',9'
set xlabel 'cost of the runs [grain-steps; about 1e8 a core-second]'
set ylabel 'deviation of F_S from the reference [relative]'
set yrange [-0.4:0.4]
plot 'precision_quick.csv' using ($10):((strcol(1) eq 'step_factor' && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):($8/$6) with yerrorbars pt 7 lc 1 title "time step: dt = t_c / setting" noenhanced, '' using ($10):((strcol(1) eq 'step_factor' && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):(strcol(2)) with labels offset 0,0.9 font ',7' tc lt 1 notitle noenhanced, \
  'precision_quick.csv' using ($10):((strcol(1) eq 'youngs_modulus' && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):($8/$6) with yerrorbars pt 7 lc 2 title "stiffness: Young's modulus E [Pa]" noenhanced, '' using ($10):((strcol(1) eq 'youngs_modulus' && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):(strcol(2)) with labels offset 0,0.9 font ',7' tc lt 2 notitle noenhanced, \
  'precision_quick.csv' using ($10):((strcol(1) eq 'container_length' && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):($8/$6) with yerrorbars pt 7 lc 3 title "container length L [m]" noenhanced, '' using ($10):((strcol(1) eq 'container_length' && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):(strcol(2)) with labels offset 0,0.9 font ',7' tc lt 3 notitle noenhanced, \
  'precision_quick.csv' using ($10):((strcol(1) eq 'window' && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):($8/$6) with yerrorbars pt 7 lc 4 title "averaging window (F_S at U = 0.5 m/s)" noenhanced, '' using ($10):((strcol(1) eq 'window' && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):(strcol(2)) with labels offset 0,0.9 font ',7' tc lt 4 notitle noenhanced, \
  0.05 dt 2 lc 'gray40' title '5%', -0.05 dt 2 lc 'gray40' notitle
set ylabel 'deviation of C_{AM} from the reference'
set yrange [-0.6:0.6]
plot 'precision_quick.csv' using ($10):((strcol(1) eq 'step_factor' && strcol(3) eq 'C_AM') ? $7 : NaN):8 with yerrorbars pt 7 lc 1 title "time step: dt = t_c / setting" noenhanced, '' using ($10):((strcol(1) eq 'step_factor' && strcol(3) eq 'C_AM') ? $7 : NaN):(strcol(2)) with labels offset 0,0.9 font ',7' tc lt 1 notitle noenhanced, \
  'precision_quick.csv' using ($10):((strcol(1) eq 'youngs_modulus' && strcol(3) eq 'C_AM') ? $7 : NaN):8 with yerrorbars pt 7 lc 2 title "stiffness: Young's modulus E [Pa]" noenhanced, '' using ($10):((strcol(1) eq 'youngs_modulus' && strcol(3) eq 'C_AM') ? $7 : NaN):(strcol(2)) with labels offset 0,0.9 font ',7' tc lt 2 notitle noenhanced, \
  'precision_quick.csv' using ($10):((strcol(1) eq 'container_length' && strcol(3) eq 'C_AM') ? $7 : NaN):8 with yerrorbars pt 7 lc 3 title "container length L [m]" noenhanced, '' using ($10):((strcol(1) eq 'container_length' && strcol(3) eq 'C_AM') ? $7 : NaN):(strcol(2)) with labels offset 0,0.9 font ',7' tc lt 3 notitle noenhanced, \
  0.1 dt 2 lc 'gray40' title 'paper: +-0.1', -0.1 dt 2 lc 'gray40' notitle
unset multiplot
set terminal svg size 1200,550 dynamic
set output '../precision_quick.svg.tmp'
set datafile separator ','
set multiplot layout 1,2
set logscale x
set grid
set key top right font ',9'
set xlabel 'cost of the runs [grain-steps; about 1e8 a core-second]'
set ylabel 'deviation of F_S from the reference [relative]'
set yrange [-0.4:0.4]
plot 'precision_quick.csv' using ($10):((strcol(1) eq 'step_factor' && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):($8/$6) with yerrorbars pt 7 lc 1 title "time step: dt = t_c / setting" noenhanced, '' using ($10):((strcol(1) eq 'step_factor' && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):(strcol(2)) with labels offset 0,0.9 font ',7' tc lt 1 notitle noenhanced, \
  'precision_quick.csv' using ($10):((strcol(1) eq 'youngs_modulus' && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):($8/$6) with yerrorbars pt 7 lc 2 title "stiffness: Young's modulus E [Pa]" noenhanced, '' using ($10):((strcol(1) eq 'youngs_modulus' && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):(strcol(2)) with labels offset 0,0.9 font ',7' tc lt 2 notitle noenhanced, \
  'precision_quick.csv' using ($10):((strcol(1) eq 'container_length' && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):($8/$6) with yerrorbars pt 7 lc 3 title "container length L [m]" noenhanced, '' using ($10):((strcol(1) eq 'container_length' && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):(strcol(2)) with labels offset 0,0.9 font ',7' tc lt 3 notitle noenhanced, \
  'precision_quick.csv' using ($10):((strcol(1) eq 'window' && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):($8/$6) with yerrorbars pt 7 lc 4 title "averaging window (F_S at U = 0.5 m/s)" noenhanced, '' using ($10):((strcol(1) eq 'window' && strcol(3)[1:3] eq 'F_S') ? $9 : NaN):(strcol(2)) with labels offset 0,0.9 font ',7' tc lt 4 notitle noenhanced, \
  0.05 dt 2 lc 'gray40' title '5%', -0.05 dt 2 lc 'gray40' notitle
set ylabel 'deviation of C_{AM} from the reference'
set yrange [-0.6:0.6]
plot 'precision_quick.csv' using ($10):((strcol(1) eq 'step_factor' && strcol(3) eq 'C_AM') ? $7 : NaN):8 with yerrorbars pt 7 lc 1 title "time step: dt = t_c / setting" noenhanced, '' using ($10):((strcol(1) eq 'step_factor' && strcol(3) eq 'C_AM') ? $7 : NaN):(strcol(2)) with labels offset 0,0.9 font ',7' tc lt 1 notitle noenhanced, \
  'precision_quick.csv' using ($10):((strcol(1) eq 'youngs_modulus' && strcol(3) eq 'C_AM') ? $7 : NaN):8 with yerrorbars pt 7 lc 2 title "stiffness: Young's modulus E [Pa]" noenhanced, '' using ($10):((strcol(1) eq 'youngs_modulus' && strcol(3) eq 'C_AM') ? $7 : NaN):(strcol(2)) with labels offset 0,0.9 font ',7' tc lt 2 notitle noenhanced, \
  'precision_quick.csv' using ($10):((strcol(1) eq 'container_length' && strcol(3) eq 'C_AM') ? $7 : NaN):8 with yerrorbars pt 7 lc 3 title "container length L [m]" noenhanced, '' using ($10):((strcol(1) eq 'container_length' && strcol(3) eq 'C_AM') ? $7 : NaN):(strcol(2)) with labels offset 0,0.9 font ',7' tc lt 3 notitle noenhanced, \
  0.1 dt 2 lc 'gray40' title 'paper: +-0.1', -0.1 dt 2 lc 'gray40' notitle
unset multiplot
