# kernel_validation: bash scripts/kernel_validation.sh
set terminal pngcairo size 1200,900 font 'DejaVu Sans,11'
set output '../kernel_validation.png.tmp'
set datafile separator ','
set multiplot layout 2,3 title 'D = 15 d: the force beyond the steady line, DEM (points) against the kernel fitted to ramps 1 -> 2 m/s (lines)'
set grid
set xlabel 't - t_a [ms]'
set ylabel 'F - F_S(U) [mN]'
set key bottom right font ',9'
panel(name, t0, t1) = sprintf("< grep '^%s,' kernel_validation_blocks.csv", name)
do for [p in "two-ramps:0.06:0.075 decel-gamma-31.25:0.06:0.11 decel-gamma-1000:0.06:0.08 sine-20hz-a0.2:0.06:0.16 sine-150hz-a0.04:0.06:0.085 sine-150hz:0.06:0.085"] {
  name = word(system(sprintf("echo %s | tr ':' ' '", p)), 1)
  t0 = real(word(system(sprintf("echo %s | tr ':' ' '", p)), 2))
  t1 = real(word(system(sprintf("echo %s | tr ':' ' '", p)), 3))
  set title name
  set xrange [0:(t1 - t0) * 1e3]
  plot panel(name, t0, t1) using (($2 - t0) * 1e3):($4 * 1e3) with points pt 7 ps 0.5 lc 'black' title 'DEM', \
       '' using (($2 - t0) * 1e3):($5 * 1e3) with lines lw 2 lc 'blue' title 'exponential', \
       '' using (($2 - t0) * 1e3):($6 * 1e3) with lines lw 2 dt 2 lc 'red' title 'two-part'
}
unset multiplot
