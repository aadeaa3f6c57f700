# imagination_scenario8.png, drawn by imaginav; run `gnuplot imagination_scenario8.gp` here to redraw it.
set terminal pngcairo size 2380,470 font 'sans,10' noenhanced
set output 'imagination_scenario8.png'
set title 'scenario8: each model''s imagination over its own truth, one pose'
set size ratio -1
unset xtics
unset ytics
unset border
set xrange [0:2300]
set yrange [0:330]
set key below horizontal
set style fill solid 1.0
plot 'imagination_scenario8_panels.png' binary filetype=png with rgbimage notitle, \
  keyentry with boxes lc rgb '#8c28a0' title 'imagined, in the truth', \
  keyentry with boxes lc rgb '#e62828' title 'imagined, not in the truth (false positive)', \
  keyentry with boxes lc rgb '#96c8f0' title 'in the truth, missed'
