# box_spl.png and box_spl.pdf, drawn by imaginav; run `gnuplot box_spl.gp` here to redraw them.
set terminal pngcairo size 800,480 font 'sans,10' noenhanced
set output 'box_spl.png'
set style fill solid 0.25 border -1
set title "SPL (success weighted by path length) per episode\nbox: quartiles; dots: episodes; diamond and bar: the mean and its 95 % interval (resampling paths)"
set ylabel 'SPL (success weighted by path length)'
set style boxplot nooutliers
set boxwidth 0.5
set grid ytics
unset key
set xrange [0.4:7.6]
set xtics ('none (n 63)' 1, 'unet60 (n 63)' 2, 'unet60ext (n 63)' 3, 'unet100 (n 63)' 4, 'unet100ext (n 63)' 5, 'dilate (n 63)' 6, 'oracle (n 63)' 7) rotate by -30
plot \
  'box_spl.dat' index 0 using (1):2 with boxplot lc rgb '#000000', \
  'box_spl.dat' index 0 using 1:2 with points pt 6 ps 0.5 lc rgb '#000000', \
  'box_spl.dat' index 1 using (2):2 with boxplot lc rgb '#e69f00', \
  'box_spl.dat' index 1 using 1:2 with points pt 8 ps 0.5 lc rgb '#e69f00', \
  'box_spl.dat' index 2 using (3):2 with boxplot lc rgb '#d55e00', \
  'box_spl.dat' index 2 using 1:2 with points pt 9 ps 0.5 lc rgb '#d55e00', \
  'box_spl.dat' index 3 using (4):2 with boxplot lc rgb '#56b4e9', \
  'box_spl.dat' index 3 using 1:2 with points pt 12 ps 0.5 lc rgb '#56b4e9', \
  'box_spl.dat' index 4 using (5):2 with boxplot lc rgb '#0072b2', \
  'box_spl.dat' index 4 using 1:2 with points pt 13 ps 0.5 lc rgb '#0072b2', \
  'box_spl.dat' index 5 using (6):2 with boxplot lc rgb '#cc79a7', \
  'box_spl.dat' index 5 using 1:2 with points pt 4 ps 0.5 lc rgb '#cc79a7', \
  'box_spl.dat' index 6 using (7):2 with boxplot lc rgb '#009e73', \
  'box_spl.dat' index 6 using 1:2 with points pt 7 ps 0.5 lc rgb '#009e73', \
  'box_spl_mean.dat' using 1:2:3:4 with yerrorbars pt 12 ps 1.6 lw 1.5 lc rgb '#000000'

set terminal pdfcairo size 8.00in,4.80in font 'sans,7' noenhanced
set output 'box_spl.pdf'
replot
unset output
