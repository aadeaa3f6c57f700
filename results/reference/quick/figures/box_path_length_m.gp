# box_path_length_m.png, drawn by imaginav; run `gnuplot box_path_length_m.gp` here to redraw it.
set terminal pngcairo size 800,480 font 'sans,10' noenhanced
set output 'box_path_length_m.png'
set title 'path_length_m per episode (2 episodes per agent)'
set ylabel 'path_length_m [m]'
set style fill solid 0.35 border -1
set style boxplot outliers pointtype 7
set pointsize 0.5
set boxwidth 0.5
set grid ytics
unset key
set xrange [0.4:2.6]
set xtics ('none' 1, 'unet60ext' 2) rotate by -30
plot \
  'box_path_length_m.dat' index 0 using (1):1 with boxplot lc rgb '#003cc8', \
  'box_path_length_m.dat' index 1 using (2):1 with boxplot lc rgb '#c8c800'
