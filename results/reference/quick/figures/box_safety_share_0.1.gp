# box_safety_share_0.1.png, drawn by imaginav; run `gnuplot box_safety_share_0.1.gp` here to redraw it.
set terminal pngcairo size 800,480 font 'sans,10' noenhanced
set output 'box_safety_share_0.1.png'
set title 'safety_share_0.1 per episode (2 episodes per agent)'
set ylabel 'safety_share_0.1'
set style fill solid 0.35 border -1
set style boxplot outliers pointtype 7
set pointsize 0.5
set boxwidth 0.5
set grid ytics
unset key
set xrange [0.4:2.6]
set xtics ('none' 1, 'unet60ext' 2) rotate by -30
plot \
  'box_safety_share_0.1.dat' index 0 using (1):1 with boxplot lc rgb '#003cc8', \
  'box_safety_share_0.1.dat' index 1 using (2):1 with boxplot lc rgb '#c8c800'
