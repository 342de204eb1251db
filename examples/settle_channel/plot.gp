# gnuplot -e "dir='out'" examples/settle_channel/plot.gp  ->  out/settle.png
if (!exists("dir")) dir = "out"
set terminal pngcairo size 1200,450 font ",10"
set output dir."/settle.png"
set datafile separator ","
set multiplot layout 1,3 title "settle\\_channel: a slice of the seed paper's channel settling under lunar gravity"
set xlabel "time [s]"
set ylabel "kinetic energy [J]"
set logscale y
set format y "10^{%L}"
plot dir."/settle.csv" using 1:($2>0?$2:1/0) with lines lw 2 title "kinetic energy"
unset logscale y
set format y "%g"
set ylabel "contacts"
plot dir."/settle.csv" using 1:3 with lines lw 2 title "pair contacts", \
     "" using 1:4 with lines lw 2 title "floor contacts"
set xlabel "packing fraction"
set ylabel "height [cm]"
set xrange [0:0.7]
plot dir."/profile.csv" using 2:($1*100) with linespoints lw 2 pt 7 title "settled bed"
unset multiplot
