# paths_scenario8.png and paths_scenario8.pdf, drawn by imaginav; run `gnuplot paths_scenario8.gp` here to redraw them.
set terminal pngcairo size 900,1207 font 'sans,10' noenhanced
set output 'paths_scenario8.png'
set title 'scenario8: every trajectory of every agent'."\n".'seed 1 bold with the agent''s marker, the other seeds thin; highlighted where the robot was under an object'
set size ratio -1
set xrange [5.2:15.8495]
set yrange [-0.3:13.5263]
set xlabel 'x [m]'
set ylabel 'y [m]'
set key outside top center horizontal box opaque maxrows 3
set grid front lc rgb '#bbbbbb'
set label 'p2' at 14.9789,12.711 offset char 0.8,0.8 front font ',11'
set label 'p6' at 6,0.5 offset char 0.8,0.8 front font ',11'
plot 'paths_scenario8_map.png' binary filetype=png dx=0.05 dy=0.05 origin=(-5.975,-5.975) with rgbimage notitle, \
  'paths_scenario8_under.dat' using 1:2 every ::0::0 with points pt -1 notitle, \
  'paths_scenario8_under.dat' using 1:2 with lines lw 9 lc rgb '#60F0E442' title 'under an object', \
  'paths_scenario8.dat' index 0 using 1:2 with linespoints lw 2 pt 6 pi 12 ps 0.9 lc rgb '#000000' title 'none (under an object in 2 of 2)', \
  'paths_scenario8.dat' index 1 using 1:2 with linespoints lw 2 pt 9 pi 12 ps 0.9 lc rgb '#d55e00' title 'unet60ext (under an object in 0 of 2)', \
  'paths_scenario8_marks.dat' index 0 using 1:2 with points pt 4 ps 1.6 lw 2 lc rgb '#000000' title 'start', \
  'paths_scenario8_marks.dat' index 1 using 1:2 with points pt 7 ps 1.4 lc rgb '#E69F00' title 'goal'

set terminal pdfcairo size 9.00in,12.07in font 'sans,7' noenhanced
set output 'paths_scenario8.pdf'
replot
unset output
