# The dense map's cumulative error curve (the curve correspondence papers plot):
# share of A's evaluated vertices whose error is <= x d_g, against x, one thin
# line per pair and their mean in black.
#   gnuplot -e "data='out/tosca/5k/cumulative.dat'; out='out/tosca/5k/cumulative.png'; name='tosca_5k'" \
#           pipelines/dense_cumulative.gp
# `data` (pipelines/table.py --cumulative): a header line "threshold
# <pair>... mean", then one row per threshold (fraction of d_g). With
# mode='series' (study_table.py's plots/cumulative.dat: one column per
# degradation) every column is a titled line of its own.
if (!exists("data")) data = "cumulative.dat"
if (!exists("out")) out = "cumulative.png"
if (!exists("name")) name = ""
if (!exists("mode")) mode = "pairs"

set terminal pngcairo size 900,650 font "sans,11"
set output out
set title "dense map: cumulative geodesic error".(name eq "" ? "" : " (".name.")")
set xlabel "geodesic error (fraction of the geodesic diameter d_g of A)"
set ylabel "share of vertices with error <= x"
set xrange [0:0.25]
set yrange [0:1.02]
set grid
set key bottom right
set datafile missing "NaN"
# Columns: 1 threshold, 2 .. n-1 the pairs, n the mean.
stats data skip 1 nooutput
n = STATS_columns
set arrow from 0.05, graph 0 to 0.05, graph 1 nohead dt 3 lc rgb "red"
if (mode eq "series") {
  set key autotitle columnhead
  plot for [c=2:n] data using 1:c with lines lw 2
} else { if (n <= 2) {
  plot data skip 1 using 1:2 with lines lw 3 lc rgb "black" title "mean"
} else {
  plot for [c=2:n-1] data skip 1 using 1:c with lines lw 1 lc rgb "#a0b8d8" notitle, \
       data skip 1 using 1:n with lines lw 3 lc rgb "black" title sprintf("mean of %d pairs", n - 2)
} }
