# kernel_factors: bash scripts/kernel_factors.sh
set terminal pngcairo size 1100,800 font 'DejaVu Sans,11'
set output '../kernel_factors.png.tmp'
set datafile separator ','
set multiplot layout 2,2 title 'D = 15 d: the lag time T of the response, one factor at a time (the reference in red)'
set grid
set ylabel 'T [ms]'
set yrange [0:*]
set key off
keys = "U_f_m_s E_GPa e_n h_mm"
labels = "'U_f [m/s] (U_i = U_f / 2)' 'E [GPa]' 'e_n' 'h [mm]'"
do for [i = 1:4] {
  factor = word(keys, i)
  set xlabel word(labels, i)
  if (factor eq "E_GPa") { set logscale x } else { unset logscale x }
  set offsets graph 0.1, graph 0.1, 0, 0
  plot sprintf("< grep '^%s,' kernel_factors.csv", factor) using 2:($7 * 1e3):($8 * 1e3) with yerrorbars pt 7 lc 'black', \
       sprintf("< grep '^%s,.*,reference,' kernel_factors.csv", factor) using 2:($7 * 1e3):($8 * 1e3) with yerrorbars pt 7 ps 1.5 lc 'red'
}
unset multiplot
