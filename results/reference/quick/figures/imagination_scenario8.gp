# imagination_scenario8.png and imagination_scenario8.pdf, drawn by imaginav; run `gnuplot imagination_scenario8.gp` here to redraw them.
set terminal pngcairo size 680,372 font 'sans,10' noenhanced
set output 'imagination_scenario8.png'
set title 'scenario8: each model''s imagination over its own truth'."\n".'at one pose (5.22 m, 7.87 m, -109 deg), the robot in orange'
set size ratio -1
unset xtics
unset ytics
unset border
set xrange [0:600]
set yrange [0:232]
set key below horizontal
set style fill solid 1.0
plot 'imagination_scenario8_panels.png' binary filetype=png with rgbimage notitle, \
  keyentry with boxes lc rgb '#8c28a0' title 'imagined, in the truth', \
  keyentry with boxes lc rgb '#e62828' title 'imagined, not in the truth (false positive)', \
  keyentry with boxes lc rgb '#96c8f0' title 'in the truth, missed'

set terminal pdfcairo size 6.80in,3.72in font 'sans,7' noenhanced
set output 'imagination_scenario8.pdf'
replot
unset output
