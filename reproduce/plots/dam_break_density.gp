# The dam break's density error (not in the paper), from history.csv of
# target `dam_break_density`: the interior E_d of Eq. (24) against time for
# each method (column method: 0 df, 1 df_relaxed, 2 df_xu, 3 di_eq20,
# 4 di_eq19, 5 di_eq19_xu), left with the continuity density, right with
# the summation density; dotted: issue 11's target of +-0.1 %.
load 'common.gp'
names = "df df_relaxed df_xu di_eq20 di_eq19 di_eq19_xu"
f = dir.'/history.csv'
do for [fmt in "png svg"] {
  eval(fmt eq "png" ? png("dam_break_density") : svg("dam_break_density"))
  set multiplot layout 1,2 title 'dam break (Koshizuka and Oka, dx = 0.02 m): interior E_d of Eq. (24), one thread'
  set xlabel 't [s]'
  set key top left
  set ylabel 'E_d, continuity density (Eq. 20) [%]'
  plot for [k=0:5] f using 't':(column('method') == k ? 100 * column('Ed_continuity') : NaN) with lines ls (k + 1) title word(names, k + 1) noenhanced, \
       0.1 with lines lc rgb '#888888' dt 3 notitle, -0.1 with lines lc rgb '#888888' dt 3 notitle
  set ylabel 'E_d, summation density (Eq. 2) [%]'
  plot for [k=0:5] f using 't':(column('method') == k ? 100 * column('Ed_summation') : NaN) with lines ls (k + 1) title word(names, k + 1) noenhanced, \
       0.1 with lines lc rgb '#888888' dt 3 notitle, -0.1 with lines lc rgb '#888888' dt 3 notitle
  unset multiplot
}
