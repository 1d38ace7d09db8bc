# Plots of a pairs study: gnuplot -e "dat='plots/pairs.dat'; dir='plots'" summary.gp
set terminal pngcairo size 900,500 font ",10"
set style fill solid 0.7
set boxwidth 0.7
set xtics rotate by -60 noenhanced
set grid ytics
set rmargin 8
unset key
set yrange [0:*]
set output dir."/C.png"
set title "Correspondence error C per pair"
set ylabel "C (fraction of the geodesic diameter)"
plot dat using 1:3:xtic(2) with boxes lc rgb "#3070b0"
set output dir."/wall.png"
set title "Wall time per pair (own stages + share of its meshes')"
set ylabel "seconds"
plot dat using 1:4:xtic(2) with boxes lc rgb "#b07030"
