# heap_paper: bash scripts/heap.sh
set terminal pngcairo size 1000,800 font 'DejaVu Sans,11'
set output '../heap_paper.png.tmp'
set datafile separator ','
set datafile columnheaders
set multiplot layout 3,1 title 'D = 15 d at U = 0.5 m/s (Fr = 1.27): the bed ahead of the intruder against its travel'
set grid
set key top left
set xlabel 'travel / D'
set ylabel 'F_S / ({/Symbol r} g h D d)'
plot 'heap_paper.csv' using "travel_over_D":"drag_over_scale" with linespoints pt 7 lc 'black' title 'drag over 2/3 D of travel'
set ylabel 'heap / D'
plot 'heap_paper.csv' using "travel_over_D":"heap_height_over_D" with linespoints pt 7 lc 'blue' title 'highest rise of the surface within 3 D ahead', \
     '' using "travel_over_D":"heap_area_over_D2" with linespoints pt 6 lc 'dark-green' title 'its area over 4 D, / D^2'
set ylabel 'area fraction'
plot 'heap_paper.csv' using "travel_over_D":"packing_ahead" with linespoints pt 7 lc 'red' title 'D x D box ahead, now', \
     '' using "travel_over_D":"packing_before" with linespoints pt 6 lc 'gray40' title 'the same box before the intruder came'
unset multiplot
