# gnuplot -e "dir='out/shock'; title='...'; margin=0.05; length=0.2" examples/channel/plot_shock.gp -> dir/shock.png
# The four figures of a shock run: surface dilation along the channel,
# arrival time against distance per depth, c_w against depth, and the wave
# strength delta_m/delta0 along the channel.
if (!exists("dir")) dir = "out/shock"
if (!exists("title")) title = "shock"
if (!exists("margin")) margin = 0
if (!exists("length")) length = 0
set terminal pngcairo size 1400,1000 font ",10"
set output dir."/shock.png"
set datafile separator ","
set datafile missing "nan"
set multiplot layout 2,2 title title
set grid
set xlabel "y [cm]"
set ylabel "{/Symbol D}z at rest [mm]"
set arrow 1 from margin*100, graph 0 to margin*100, graph 1 nohead dt 2 lc rgb "#888888"
set arrow 2 from (length-margin)*100, graph 0 to (length-margin)*100, graph 1 nohead dt 2 lc rgb "#888888"
plot dir."/dilation.csv" using ($1*100):($4*1e3) with linespoints pt 7 ps 0.6 lc rgb "#1f77b4" title "column {/Symbol D}z (dashed: measurement region)", \
     0 with lines lc rgb "#333333" notitle
unset arrow 1
unset arrow 2
set ylabel "arrival time [ms]"
set cblabel "depth [cm]"
set palette rgb 33,13,10
plot dir."/arrivals.csv" using ($1*100):($5*1e3):($3*100) with points pt 7 ps 0.6 palette title "first force maximum >= 10 x initial"
unset cblabel
set xlabel "depth [cm]"
set ylabel "wave speed [m/s]"
plot dir."/depth.csv" using ($1*100):5:6 with yerrorbars pt 7 lc rgb "#d62728" title "c_w", \
     "" using ($1*100):9:10 with yerrorbars pt 5 lc rgb "#2ca02c" title "c_p"
set xlabel "y [cm]"
set ylabel "{/Symbol d}_m / {/Symbol d}_0 (mean over depths)"
plot dir."/profile.csv" using ($1*100):4 with linespoints pt 7 ps 0.6 lc rgb "#9467bd" title "wave strength"
unset multiplot
