# paths_scenario6.png, drawn by imaginav; run `gnuplot paths_scenario6.gp` here to redraw it.
set terminal pngcairo size 1100,746 font 'sans,10' noenhanced
set output 'paths_scenario6.png'
set title 'scenario6: the trajectories of seed 1 (red: under an object)'
set size ratio -1
set xrange [-6:27.3]
set yrange [-6:20.05]
set xlabel 'x [m]'
set ylabel 'y [m]'
set key outside right top box opaque
set grid front lc rgb '#bbbbbb'
plot 'paths_scenario6_map.png' binary filetype=png dx=0.05 dy=0.05 origin=(-5.975,-5.975) with rgbimage notitle, \
  'paths_scenario6_under.dat' using 1:2 every ::0::0 with points pt -1 notitle, \
  'paths_scenario6_under.dat' using 1:2 with lines lw 6 lc rgb '#e60000' title 'under an object', \
  'paths_scenario6.dat' index 0 using 1:2 with lines lw 1.5 lc rgb '#003cc8' title 'none', \
  'paths_scenario6.dat' index 1 using 1:2 with lines lw 1.5 lc rgb '#ff8c00' title 'unet60', \
  'paths_scenario6.dat' index 2 using 1:2 with lines lw 1.5 lc rgb '#c8c800' title 'unet60ext', \
  'paths_scenario6.dat' index 3 using 1:2 with lines lw 1.5 lc rgb '#7878ff' title 'unet100', \
  'paths_scenario6.dat' index 4 using 1:2 with lines lw 1.5 lc rgb '#c83c78' title 'unet100ext', \
  'paths_scenario6.dat' index 5 using 1:2 with lines lw 1.5 lc rgb '#a000a0' title 'dilate', \
  'paths_scenario6.dat' index 6 using 1:2 with lines lw 1.5 lc rgb '#00a000' title 'oracle', \
  'paths_scenario6_marks.dat' index 0 using 1:2 with points pt 5 ps 1.4 lc rgb '#000000' title 'start', \
  'paths_scenario6_marks.dat' index 1 using 1:2 with points pt 7 ps 1.4 lc rgb '#d08000' title 'goal'
