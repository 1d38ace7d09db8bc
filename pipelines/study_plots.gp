# Figure 1 of the paper from the study's data (pipelines/study.mk):
#   gnuplot -e "dir='out/study/plots'; classes='cat centaur horse'; level='2'" pipelines/study_plots.gp
# Reads dir/kappa.dat, tau.dat, mean_c.dat, clean.gp, pairs-<class>.dat
# (pipelines/study_table.py table) and writes dir/fig1*.png.
if (!exists("dir")) dir = "out/study/plots"
if (!exists("classes")) classes = "cat centaur horse"
if (!exists("level")) level = "2"

set terminal pngcairo size 900,600 font "sans,11"
set datafile missing "NaN"
set style fill solid 0.85 border -1
set grid ytics
set key outside right top

c_correct = "#2ca02c"; c_symmetric = "#ff7f0e"; c_mismatch = "#d62728"

# (a), (b): matches by category on cat0--cat6, stacked.
set style data histograms
set style histogram rowstacked
set boxwidth 0.7
set ylabel "number of matches (Σ3)"
set yrange [0:*]

set output dir."/fig1a-kappa.png"
set title "Figure 1 (a): cat0 vs cat6, matches by category against κ (τ default)"
set xlabel "persistence threshold κ"
plot dir."/kappa.dat" using 2:xtic(1) title "correct" lc rgb c_correct, \
     "" using 3 title "symmetric" lc rgb c_symmetric, \
     "" using 4 title "mismatch" lc rgb c_mismatch

set output dir."/fig1b-tau.png"
set title "Figure 1 (b): cat0 vs cat6, matches by category against τ (κ default)"
set xlabel "stretch tolerance τ"
plot dir."/tau.dat" using 2:xtic(1) title "correct" lc rgb c_correct, \
     "" using 3 title "symmetric" lc rgb c_symmetric, \
     "" using 4 title "mismatch" lc rgb c_mismatch

# (c): mean C per degradation (groups) and level (bars), one panel per class
# and all classes; dashed: the clean mean C, dotted: the 0.03 target.
load dir."/clean.gp"
set style histogram clustered gap 1
set boxwidth 0.9
set ylabel "mean C (fraction of geodesic diameter)"
set xlabel ""
set key outside right top
scopes = classes." all"
nscopes = words(scopes)
set output dir."/fig1c-mean-c.png"
set terminal pngcairo size 1400,900 font "sans,10"
set multiplot layout 2,2 title "Figure 1 (c): mean correspondence error C by degradation and level"
do for [i=1:nscopes] {
  s = word(scopes, i)
  cl = value("clean_".s)
  set title s.(s eq "all" ? " classes" : "")." (clean: ".sprintf("%.3f", cl).")"
  base = 1 + 3 * (i - 1)
  plot dir."/mean_c.dat" using (column(base + 1)):xtic(1) title "level 1" lc rgb "#9ecae1", \
       "" using (column(base + 2)) title "level 2" lc rgb "#4292c6", \
       "" using (column(base + 3)) title "level 3" lc rgb "#08519c", \
       cl with lines dt 2 lw 2 lc rgb "black" title "clean", \
       0.03 with lines dt 3 lw 2 lc rgb "red" title "0.03"
}
unset multiplot

# (d): C per pair, clean and every degradation at one level.
set terminal pngcairo size 1200,600 font "sans,11"
set key outside right top vertical
set style histogram clustered gap 2
set ylabel "C (fraction of geodesic diameter)"
do for [i=1:words(classes)] {
  c = word(classes, i)
  set output dir."/fig1d-".c.".png"
  set title "Figure 1 (d): C per ".c." pose against ".c."0, clean and level ".level
  set xlabel "pose"
  plot dir."/pairs-".c.".dat" using 2:xtic(1) title "clean" lc rgb "#636363", \
       "" using 3 title "noise" lc rgb "#1f77b4", \
       "" using 4 title "outliers" lc rgb "#9467bd", \
       "" using 5 title "holes" lc rgb "#8c564b", \
       "" using 6 title "partial" lc rgb "#e377c2", \
       "" using 7 title "topology" lc rgb "#17becf", \
       0.03 with lines dt 3 lw 2 lc rgb "red" title "0.03"
}
