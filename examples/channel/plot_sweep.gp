# gnuplot -e "dir='out/sweep'; paper='data/paper/wave_sweep.csv'" examples/channel/plot_sweep.gp -> dir/sweep.png
# Wave speeds and surface dilation against the piston speed, beside the
# seed paper's 2 m x 20 cm sweep (compact C, medium M, loose L).
if (!exists("dir")) dir = "out/sweep"
if (!exists("paper")) paper = "data/paper/wave_sweep.csv"
set terminal pngcairo size 1400,500 font ",10"
set output dir."/sweep.png"
set datafile separator ","
set datafile missing "nan"
set multiplot layout 1,3 title "v_p sweep"
set grid
set logscale x
set xlabel "v_p [m/s]"
set ylabel "wave speed [m/s]"
set key top left
# c_w ~ v_p^(1/5) for strong impacts, through the largest v_p measured
stats dir."/sweep.csv" using 3:5 nooutput name "S"
a = S_max_y / S_max_x**0.2
plot dir."/sweep.csv" using 3:5:6 with yerrorbars pt 7 lc rgb "#d62728" title "c_w", \
     "" using 3:7:8 with yerrorbars pt 5 lc rgb "#2ca02c" title "c_p", \
     "" using 3:17 with lines dt 3 lc rgb "#333333" title "(sqrt(3)/2) c_0({/Symbol d}_0)", \
     [x=0.3:*] a*x**0.2 with lines dt 2 lc rgb "#d62728" title "~ v_p^{1/5}", \
     paper using (10**$2):(strcol(1) eq "C" ? $3 : NaN) with linespoints pt 6 lc rgb "#ff9896" title "paper c_w (C)", \
     paper using (10**$2):(strcol(1) eq "C" ? $5 : NaN) with linespoints pt 4 lc rgb "#98df8a" title "paper c_p (C)"
set ylabel "v_m [mm/s], {/Symbol d}_m [{/Symbol m}m]"
set logscale y
plot dir."/sweep.csv" using 3:9 with linespoints pt 7 lc rgb "#1f77b4" title "v_m", \
     "" using 3:11 with linespoints pt 5 lc rgb "#9467bd" title "{/Symbol d}_m", \
     paper using (10**$2):(strcol(1) eq "C" ? $7 : NaN) with linespoints pt 6 lc rgb "#aec7e8" title "paper v_m (C)", \
     paper using (10**$2):(strcol(1) eq "C" ? $9 : NaN) with linespoints pt 4 lc rgb "#c5b0d5" title "paper {/Symbol d}_m (C)"
unset logscale y
set ylabel "{/Symbol D}z at the end of the run [mm]"
plot dir."/sweep.csv" using 3:14:15 with yerrorbars pt 7 lc rgb "#8c564b" title "{/Symbol D}z", \
     paper using (10**$2):(strcol(1) eq "C" ? $12 : NaN) with linespoints pt 6 lc rgb "#c49c94" title "paper (C)", \
     0 with lines lc rgb "#333333" notitle
unset multiplot
