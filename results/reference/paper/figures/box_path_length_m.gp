# box_path_length_m.png, drawn by imaginav; run `gnuplot box_path_length_m.gp` here to redraw it.
set terminal pngcairo size 800,480 font 'sans,10' noenhanced
set output 'box_path_length_m.png'
set title 'path_length_m per episode (63 episodes per agent)'
set ylabel 'path_length_m [m]'
set style fill solid 0.35 border -1
set style boxplot outliers pointtype 7
set pointsize 0.5
set boxwidth 0.5
set grid ytics
unset key
set xrange [0.4:7.6]
set xtics ('none' 1, 'unet60' 2, 'unet60ext' 3, 'unet100' 4, 'unet100ext' 5, 'dilate' 6, 'oracle' 7) rotate by -30
plot \
  'box_path_length_m.dat' index 0 using (1):1 with boxplot lc rgb '#003cc8', \
  'box_path_length_m.dat' index 1 using (2):1 with boxplot lc rgb '#ff8c00', \
  'box_path_length_m.dat' index 2 using (3):1 with boxplot lc rgb '#c8c800', \
  'box_path_length_m.dat' index 3 using (4):1 with boxplot lc rgb '#7878ff', \
  'box_path_length_m.dat' index 4 using (5):1 with boxplot lc rgb '#c83c78', \
  'box_path_length_m.dat' index 5 using (6):1 with boxplot lc rgb '#a000a0', \
  'box_path_length_m.dat' index 6 using (7):1 with boxplot lc rgb '#00a000'
