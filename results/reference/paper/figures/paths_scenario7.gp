# paths_scenario7.png and paths_scenario7.pdf, drawn by imaginav; run `gnuplot paths_scenario7.gp` here to redraw them.
set terminal pngcairo size 900,883 font 'sans,10' noenhanced
set output 'paths_scenario7.png'
set title "scenario7: every trajectory of every agent\nseed 1 bold with the agent's marker, the other seeds thin; highlighted where the robot was under an object"
set size ratio -1
set xrange [-1.98233:22.82]
set yrange [-4.61699:17.0133]
set xlabel 'x [m]'
set ylabel 'y [m]'
set key outside top center horizontal box opaque maxrows 3
set grid front lc rgb '#bbbbbb'
set label 'p1' at 4.0876,0.1978 offset char 0.8,0.8 front font ',11'
set label 'p2' at 14.1086,0.2637 offset char 0.8,0.8 front font ',11'
set label 'p3' at -1.1472,7.0214 offset char 0.8,0.8 front font ',11'
set label 'p4' at 1.2263,2.9997 offset char 0.8,0.8 front font ',11'
set label 'p5' at 9,8.4 offset char 0.8,0.8 front font ',11'
set label 'p6' at 1,11 offset char 0.8,0.8 front font ',11'
set label 'p7' at 20,2 offset char 0.8,0.8 front font ',11'
plot 'paths_scenario7_map.png' binary filetype=png dx=0.05 dy=0.05 origin=(-5.975,-5.975) with rgbimage notitle, \
  'paths_scenario7_under.dat' using 1:2 every ::0::0 with points pt -1 notitle, \
  'paths_scenario7_under.dat' using 1:2 with lines lw 9 lc rgb '#60F0E442' title 'under an object', \
  'paths_scenario7_seeds.dat' index 0 using 1:2 with lines lw 0.6 lc rgb '#000000' notitle, \
  'paths_scenario7.dat' index 0 using 1:2 with linespoints lw 2 pt 6 pi 12 ps 0.9 lc rgb '#000000' title 'none (under an object in 18 of 21)', \
  'paths_scenario7_seeds.dat' index 1 using 1:2 with lines lw 0.6 lc rgb '#e69f00' notitle, \
  'paths_scenario7.dat' index 1 using 1:2 with linespoints lw 2 pt 8 pi 12 ps 0.9 lc rgb '#e69f00' title 'unet60 (under an object in 0 of 21)', \
  'paths_scenario7_seeds.dat' index 2 using 1:2 with lines lw 0.6 lc rgb '#d55e00' notitle, \
  'paths_scenario7.dat' index 2 using 1:2 with linespoints lw 2 pt 9 pi 12 ps 0.9 lc rgb '#d55e00' title 'unet60ext (under an object in 0 of 21)', \
  'paths_scenario7_seeds.dat' index 3 using 1:2 with lines lw 0.6 lc rgb '#56b4e9' notitle, \
  'paths_scenario7.dat' index 3 using 1:2 with linespoints lw 2 pt 12 pi 12 ps 0.9 lc rgb '#56b4e9' title 'unet100 (under an object in 0 of 21)', \
  'paths_scenario7_seeds.dat' index 4 using 1:2 with lines lw 0.6 lc rgb '#0072b2' notitle, \
  'paths_scenario7.dat' index 4 using 1:2 with linespoints lw 2 pt 13 pi 12 ps 0.9 lc rgb '#0072b2' title 'unet100ext (under an object in 0 of 21)', \
  'paths_scenario7_seeds.dat' index 5 using 1:2 with lines lw 0.6 lc rgb '#cc79a7' notitle, \
  'paths_scenario7.dat' index 5 using 1:2 with linespoints lw 2 pt 4 pi 12 ps 0.9 lc rgb '#cc79a7' title 'dilate (under an object in 0 of 21)', \
  'paths_scenario7_seeds.dat' index 6 using 1:2 with lines lw 0.6 lc rgb '#009e73' notitle, \
  'paths_scenario7.dat' index 6 using 1:2 with linespoints lw 2 pt 7 pi 12 ps 0.9 lc rgb '#009e73' title 'oracle (under an object in 1 of 21)', \
  'paths_scenario7_marks.dat' index 0 using 1:2 with points pt 4 ps 1.6 lw 2 lc rgb '#000000' title 'start', \
  'paths_scenario7_marks.dat' index 1 using 1:2 with points pt 7 ps 1.4 lc rgb '#E69F00' title 'goal'

set terminal pdfcairo size 9.00in,8.83in font 'sans,7' noenhanced
set output 'paths_scenario7.pdf'
replot
unset output
