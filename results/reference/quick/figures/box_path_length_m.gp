# box_path_length_m.png and box_path_length_m.pdf, drawn by imaginav; run `gnuplot box_path_length_m.gp` here to redraw them.
set terminal pngcairo size 800,480 font 'sans,10' noenhanced
set output 'box_path_length_m.png'
set style fill solid 0.25 border -1
set title 'path length [m] per episode'."\n".'box: quartiles (from 5 episodes); dots: episodes; diamond and bar: the mean and its 95 % interval (resampling paths)'
set ylabel 'path length [m]'
set style boxplot nooutliers
set boxwidth 0.5
set grid ytics
unset key
set xrange [0.4:2.6]
set xtics ('none (n 2)' 1, 'unet60ext (n 2)' 2) rotate by -30
plot \
  'box_path_length_m.dat' index 0 using 1:2 with points pt 6 ps 0.5 lc rgb '#000000', \
  'box_path_length_m.dat' index 1 using 1:2 with points pt 9 ps 0.5 lc rgb '#d55e00', \
  'box_path_length_m_mean.dat' using 1:2:3:4 with yerrorbars pt 12 ps 1.6 lw 1.5 lc rgb '#000000'

set terminal pdfcairo size 8.00in,4.80in font 'sans,7' noenhanced
set output 'box_path_length_m.pdf'
replot
unset output
