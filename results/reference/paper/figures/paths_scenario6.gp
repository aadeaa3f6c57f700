# paths_scenario6.png and paths_scenario6.pdf, drawn by imaginav; run `gnuplot paths_scenario6.gp` here to redraw them.
set terminal pngcairo size 900,763 font 'sans,10' noenhanced
set output 'paths_scenario6.png'
set title "scenario6: every trajectory of every agent\nseed 1 bold with the agent's marker, the other seeds thin; highlighted where the robot was under an object"
set size ratio -1
set xrange [-2.03:23.4876]
set yrange [-1.079:17.1531]
set xlabel 'x [m]'
set ylabel 'y [m]'
set key outside top center horizontal box opaque maxrows 3
set grid front lc rgb '#bbbbbb'
set label 'p1' at 2.22,-0.24 offset char 0.8,0.8 front font ',11'
set label 'p2' at 14.99,-0.02 offset char 0.8,0.8 front font ',11'
set label 'p3' at -1.0549,10.087 offset char 0.8,0.8 front font ',11'
set label 'p4' at 20.54,-0.01 offset char 0.8,0.8 front font ',11'
set label 'p5' at 2.96,0.1 offset char 0.8,0.8 front font ',11'
set label 'p6' at 9.62,0.09 offset char 0.8,0.8 front font ',11'
set label 'p7' at 15.96,0.22 offset char 0.8,0.8 front font ',11'
plot 'paths_scenario6_map.png' binary filetype=png dx=0.05 dy=0.05 origin=(-5.975,-5.975) with rgbimage notitle, \
  'paths_scenario6_under.dat' using 1:2 every ::0::0 with points pt -1 notitle, \
  'paths_scenario6_under.dat' using 1:2 with lines lw 9 lc rgb '#60F0E442' title 'under an object', \
  'paths_scenario6_seeds.dat' index 0 using 1:2 with lines lw 0.6 lc rgb '#000000' notitle, \
  'paths_scenario6.dat' index 0 using 1:2 with linespoints lw 2 pt 6 pi 12 ps 0.9 lc rgb '#000000' title 'none (under an object in 19 of 21)', \
  'paths_scenario6_seeds.dat' index 1 using 1:2 with lines lw 0.6 lc rgb '#e69f00' notitle, \
  'paths_scenario6.dat' index 1 using 1:2 with linespoints lw 2 pt 8 pi 12 ps 0.9 lc rgb '#e69f00' title 'unet60 (under an object in 2 of 21)', \
  'paths_scenario6_seeds.dat' index 2 using 1:2 with lines lw 0.6 lc rgb '#d55e00' notitle, \
  'paths_scenario6.dat' index 2 using 1:2 with linespoints lw 2 pt 9 pi 12 ps 0.9 lc rgb '#d55e00' title 'unet60ext (under an object in 0 of 21)', \
  'paths_scenario6_seeds.dat' index 3 using 1:2 with lines lw 0.6 lc rgb '#56b4e9' notitle, \
  'paths_scenario6.dat' index 3 using 1:2 with linespoints lw 2 pt 12 pi 12 ps 0.9 lc rgb '#56b4e9' title 'unet100 (under an object in 0 of 21)', \
  'paths_scenario6_seeds.dat' index 4 using 1:2 with lines lw 0.6 lc rgb '#0072b2' notitle, \
  'paths_scenario6.dat' index 4 using 1:2 with linespoints lw 2 pt 13 pi 12 ps 0.9 lc rgb '#0072b2' title 'unet100ext (under an object in 0 of 21)', \
  'paths_scenario6_seeds.dat' index 5 using 1:2 with lines lw 0.6 lc rgb '#cc79a7' notitle, \
  'paths_scenario6.dat' index 5 using 1:2 with linespoints lw 2 pt 4 pi 12 ps 0.9 lc rgb '#cc79a7' title 'dilate (under an object in 0 of 21)', \
  'paths_scenario6_seeds.dat' index 6 using 1:2 with lines lw 0.6 lc rgb '#009e73' notitle, \
  'paths_scenario6.dat' index 6 using 1:2 with linespoints lw 2 pt 7 pi 12 ps 0.9 lc rgb '#009e73' title 'oracle (under an object in 0 of 21)', \
  'paths_scenario6_marks.dat' index 0 using 1:2 with points pt 4 ps 1.6 lw 2 lc rgb '#000000' title 'start', \
  'paths_scenario6_marks.dat' index 1 using 1:2 with points pt 7 ps 1.4 lc rgb '#E69F00' title 'goal'

set terminal pdfcairo size 9.00in,7.63in font 'sans,7' noenhanced
set output 'paths_scenario6.pdf'
replot
unset output
