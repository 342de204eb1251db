# gnuplot -e "dir='out/prepare'" examples/channel/plot_packing.gp  ->  dir/packing.png
# Packing fraction and mean contact overlap against depth for a prepared bed.
if (!exists("dir")) dir = "out/prepare"
set terminal pngcairo size 1200,500 font ",10"
set output dir."/packing.png"
set datafile separator ","
set key autotitle columnhead
set multiplot layout 1,3 title "prepared bed: packing fraction, overlap and settling"
set ylabel "depth [cm]"
set yrange [*:*] reverse
set xlabel "packing fraction {/Symbol f}_0 [%]"
plot dir."/packing.csv" using ($3*100):($1*100):($4*100) with xerrorbars pt 7 lc rgb "#1f77b4" title "all bins (mean, sigma)", \
     "" using ($5*100):($1*100) with linespoints pt 6 lc rgb "#d62728" title "away from the end walls"
set xlabel "{/Symbol d}_0 [{/Symbol m}m]"
plot dir."/packing.csv" using ($6*1e6):($1*100) with linespoints pt 7 lc rgb "#1f77b4" title "simulated mean overlap", \
     "" using ($7*1e6):($1*100) with lines dt 2 lw 2 lc rgb "#333333" title "Coste, F_0 = {/Symbol r} {/Symbol f} z {/Symbol p} R^2 g"
unset yrange
set yrange [*:*] noreverse
set logscale y
set format y "10^{%L}"
set xlabel "time [s]"
set ylabel "mean |f| per particle [N]"
plot dir."/settle.csv" using 1:2 with linespoints pt 7 ps 0.5 title "settling criterion"
unset multiplot
