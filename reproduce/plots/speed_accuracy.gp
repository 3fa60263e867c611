# Speed against accuracy (not in the paper), from the CSV files of target
# `speed_accuracy`: (left) the mean surface RMS against the physical VOF
# against the wall time on one thread, one line a configuration
# (points.csv, column method: 0 projection 1 paper, 1 projection 2 paper,
# 2 projection 1 Eq. 28, 3 projection 1 PPE 1e-3, 4 E-13, 5 WCSPH,
# 6 position divergence, 7 air ghosts, 8 extrapolated ghosts, 9 half-spacing
# faces, from 2.5 mm), log-log;
# (middle) the RMS against dx, with the VOF's own meshes against the finest
# (vof_mesh.csv); (right) the discharge under the gate's error against the
# VOF's (points.csv, discharge_error, its magnitude) against the wall time.
# The machine, threads and load: the comment line of points.csv.
# Second figure, speed_accuracy_steps: the RMS and the wall time against the
# Courant number (courant.csv, a line per projection and dx as
# courant_lines.gp names them; failed runs as crosses at plot_y, above the
# rest), the step's own error (each surface against its line's smallest
# step: the tank's columns, and thin, the jet's), and the orifice's RMS
# against dx (orifice.csv).
# Third figure, speed_accuracy_scenes: the dam break's mean surface RMS
# against the wall time and its front error against dx (dam_break.csv,
# column method: 0 projection 1 paper, 1 projection 2 paper, 2 projection 1
# E-13, 3 WCSPH, 4 half-spacing faces), and the tank at rest's hydrostatic
# error against the wall time (tank.csv, method: 0 projection 1 E-13,
# 1 projection 2 E-13, 2 projection 1 paper, 3 projection 2 paper, 4 WCSPH,
# 5 projection 1 E-13 with half-spacing faces).
load 'common.gp'
setting = system(sprintf("sed -n '1s/^# //p' '%s/points.csv'", dir))
array names[10] = ["projection 1, paper", "projection 2, paper", "projection 1, Eq. (28)", "projection 1, PPE 1e-3", "projection 1, E-13", "WCSPH", "projection 1, position divergence", "projection 1, air ghosts", "projection 1, extrapolated ghosts", "projection 1, half-spacing faces"]
set style line 7 lc rgb '#e377c2' lw 2 dt 2
set style line 8 lc rgb '#7f7f7f' lw 2 dt 3
set style line 10 lc rgb '#17becf' lw 2 dt 4
set style line 11 lc rgb '#000000' lw 2 dt 1
do for [fmt in "png svg"] {
  eval(fmt eq "png" ? png("speed_accuracy") : svg("speed_accuracy"))
  # Three panels: wider than common.gp's default.
  if (fmt eq "png") { set terminal pngcairo size 1650,800 font 'Helvetica,11' } else { set terminal svg size 1650,800 font 'Helvetica,11' }
  set multiplot layout 1,3 title "The gate against the physical flow (VOF, physical geometry)\n".setting noenhanced
  set logscale xy
  set key bottom left
  set xlabel 'wall time of the run to 0.14 s [s]'
  set ylabel 'mean surface RMS [mm]'
  plot for [m = 0:9] dir.'/points.csv' using (column('method') == m ? column('wall_s') : NaN):(1000 * column('rms_mean')) \
       with linespoints ls (m == 9 ? 11 : m == 8 ? 10 : m + 1) pt (m + 4) title names[m + 1]
  set xlabel 'dx [mm]'
  set key top left
  plot for [m = 0:9] dir.'/points.csv' using (column('method') == m ? 1000 * column('dx') : NaN):(1000 * column('rms_mean')) \
       with linespoints ls (m == 9 ? 11 : m == 8 ? 10 : m + 1) pt (m + 4) title names[m + 1], \
       dir.'/vof_mesh.csv' using (1000 * column('cell')):(1000 * column('rms')) with points pt 6 ps 2 lc rgb 'black' title 'VOF mesh vs finest'
  set xlabel 'wall time of the run to 0.14 s [s]'
  set ylabel 'discharge error |Q - Q_{VOF}| / Q_{VOF} over 0.10-0.14 s [%]'
  plot for [m = 0:9] dir.'/points.csv' using (column('method') == m ? column('wall_s') : NaN):(100 * abs(column('discharge_error'))) \
       with linespoints ls (m == 9 ? 11 : m == 8 ? 10 : m + 1) pt (m + 4) notitle
  unset multiplot
}

# The time step and the orifice.
load dir.'/courant_lines.gp'
steps_setting = system(sprintf("sed -n '1s/^# //p' '%s/courant.csv'", dir))
do for [fmt in "png svg"] {
  eval(fmt eq "png" ? png("speed_accuracy_steps") : svg("speed_accuracy_steps"))
  set multiplot layout 2,2 title "The gate against the time step (dt = 0.02 s / n); the orifice\n".steps_setting noenhanced
  set logscale xy
  set xrange [0.08:2.6]
  set yrange [0.4:*]
  set key bottom left
  set xlabel 'Courant number C = U dt / h'
  set ylabel 'mean surface RMS against the physical VOF [mm]'
  set arrow 1 from 0.408, graph 0 to 0.408, graph 1 nohead dt 3 lc rgb 'black'
  set label 1 "dt = 1 ms at 3.5 mm" at 0.42, graph 0.94 left
  plot for [l = 0:n_lines - 1] dir.'/courant.csv' using (column('line') == l && column('completed') == 1 ? column('C') : NaN):(1000 * column('rms_mean')) \
       with linespoints ls (l + 1) pt (l + 4) title line_names[l + 1], \
       for [l = 0:n_lines - 1] dir.'/courant.csv' using (column('line') == l ? column('C') : NaN):(1100 * column('best')) \
       with lines ls (l + 1) lw 1 notitle, \
       dir.'/courant.csv' using (column('completed') == 0 ? column('C') : NaN):(1000 * column('plot_y')) \
       with points pt 2 ps 2 lc rgb 'black' title 'failed (not compared)'
  set autoscale y
  set ylabel "the step's own error: RMS against the smallest step [mm]"
  unset label 1
  set key bottom right
  plot for [l = 0:n_lines - 1] dir.'/courant.csv' using (column('line') == l ? column('C') : NaN):(1000 * column('step_error_tank')) \
       with linespoints ls (l + 1) pt (l + 4) title line_names[l + 1].', tank', \
       for [l = 0:n_lines - 1] dir.'/courant.csv' using (column('line') == l ? column('C') : NaN):(1000 * column('step_error_jet')) \
       with lines ls (l + 1) lw 1 title line_names[l + 1].', jet'
  set ylabel 'wall time of the run [s]'
  set key top right
  plot for [l = 0:n_lines - 1] dir.'/courant.csv' using (column('line') == l ? column('C') : NaN):(column('wall_s')) \
       with linespoints ls (l + 1) pt (l + 4) title line_names[l + 1]
  unset arrow 1
  set autoscale x
  set key top left
  set xlabel 'dx [mm]'
  set ylabel 'orifice: surface RMS at 0.14 s [mm]'
  plot dir.'/orifice.csv' using (1000 * column('dx')):(1000 * column('rms_0.14')) with linespoints ls 1 pt 4 \
       title 'projection 1 against the VOF of the physical orifice', \
       dir.'/orifice.csv' using (1000 * column('dx')):(1000 * column('rms_0.14_lattice_vof')) with linespoints ls 2 pt 6 \
       title 'against the VOF of the 3.5 mm lattice geometry (E-18)'
  unset multiplot
}

# The dam break and the tank at rest.
scenes_setting = system(sprintf("sed -n '1s/^# .*; 1 OpenMP/1 OpenMP/p' '%s/tank.csv'", dir))
array dam_names[5] = ["projection 1, paper", "projection 2, paper", "projection 1, E-13", "WCSPH", "projection 1, half-spacing faces"]
array tank_names[6] = ["projection 1, E-13", "projection 2, E-13", "projection 1, paper", "projection 2, paper", "WCSPH", "projection 1, E-13, half-spacing faces"]
do for [fmt in "png svg"] {
  eval(fmt eq "png" ? png("speed_accuracy_scenes") : svg("speed_accuracy_scenes"))
  set multiplot layout 1,3 title "The dry-bed dam break against its physical VOF; the tank at rest against hydrostatic\n".scenes_setting noenhanced
  set logscale xy
  set autoscale xy
  set key bottom left
  set xlabel 'wall time of the run to 0.14 s [s]'
  set ylabel 'dam break: mean surface RMS [mm]'
  plot for [m = 0:4] dir.'/dam_break.csv' using (column('method') == m ? column('wall_s') : NaN):(1000 * column('rms_mean')) \
       with linespoints ls (m == 4 ? 11 : m + 1) pt (m + 4) title dam_names[m + 1]
  set xlabel 'dx [mm]'
  set ylabel "dam break: front error [% of the VOF front's run]"
  set key top left
  plot for [m = 0:4] dir.'/dam_break.csv' using (column('method') == m ? 1000 * column('dx') : NaN):(100 * column('front_error')) \
       with linespoints ls (m == 4 ? 11 : m + 1) pt (m + 4) title dam_names[m + 1]
  set xlabel 'wall time of the run [s]'
  set ylabel 'tank at rest: RMS of P - rho0 g (H - y) [% of rho0 g H]'
  set key top right
  plot for [m = 0:5] dir.'/tank.csv' using (column('method') == m ? column('wall_s') : NaN):(100 * column('error')) \
       with linespoints ls (m == 5 ? 11 : m + 1) pt (m + 4) title tank_names[m + 1]
  unset multiplot
}
