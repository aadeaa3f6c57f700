# imagination_scenario8.png and imagination_scenario8.pdf, drawn by imaginav; run `gnuplot imagination_scenario8.gp` here to redraw them.
set terminal pngcairo size 720,836 font 'sans,10' noenhanced
set output 'imagination_scenario8.png'
set title "scenario8: each model's imagination over its own truth\nat one pose (4.49 m, 8.45 m, -22 deg), the robot in orange"
set size ratio -1
unset xtics
unset ytics
unset border
set xrange [0:640]
set yrange [0:696]
set key below horizontal
set style fill solid 1.0
plot 'imagination_scenario8_panels.png' binary filetype=png with rgbimage notitle, \
  keyentry with boxes lc rgb '#8c28a0' title 'imagined, in the truth', \
  keyentry with boxes lc rgb '#e62828' title 'imagined, not in the truth (false positive)', \
  keyentry with boxes lc rgb '#96c8f0' title 'in the truth, missed'

set terminal pdfcairo size 7.20in,8.36in font 'sans,7' noenhanced
set output 'imagination_scenario8.pdf'
replot
unset output
