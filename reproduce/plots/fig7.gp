# Fig. 7: pressure field; verticals against hydrostatic; the far slope in time.
load 'common.gp'
do for [fmt in "png svg"] {
  eval(fmt eq "png" ? png("fig7") : svg("fig7"))
  set multiplot layout 2,2
  set xrange [0:0.36]; set yrange [0:0.16]
  set size ratio -1
  set xlabel 'x [m]'; set ylabel 'y [m]'
  set cbrange [0:2000]; set cblabel 'P [Pa]'
  set palette rgbformulae 22,13,-31
  do for [t in "0.01 0.04 0.10 0.14"] {
    set title sprintf("t = %s s", t)
    plot @solids, dir.'/pressure_'.t.'.csv' using 1:2:6 with points pt 7 ps 0.3 palette notitle
  }
  unset multiplot
  eval(fmt eq "png" ? png("fig7_verticals") : svg("fig7_verticals"))
  set multiplot layout 1,3
  set size noratio
  set autoscale
  set xlabel 'P [Pa]'; set ylabel 'y [m]'
  set key bottom left
  do for [t in "0.04 0.10 0.14"] {
    set title sprintf("t = %s s", t)
    plot dir.'/vertical_far_'.t.'.csv' using 2:1 with points pt 7 ps 0.6 lc rgb '#1f77b4' title 'far (x = L/4)', \
         dir.'/vertical_far_'.t.'.csv' using 3:1 with lines ls 1 title 'hydrostatic', \
         dir.'/vertical_gate_'.t.'.csv' using 2:1 with points pt 5 ps 0.6 lc rgb '#d62728' title 'at the gate', \
         dir.'/vertical_gate_'.t.'.csv' using 3:1 with lines ls 2 title 'hydrostatic'
  }
  unset multiplot
  eval(fmt eq "png" ? png("fig7_slope") : svg("fig7_slope"))
  unset title
  set xlabel 't [s]'; set ylabel '-dP/dy / (rho0 g)'
  set key top left
  plot dir.'/far_slope.csv' using 1:2 with linespoints ls 1 title 'ISPH, density criterion (the paper)', \
       dir.'/far_slope_position_divergence.csv' using 1:2 with linespoints ls 3 title 'ISPH, position-divergence criterion', \
       dir.'/far_slope_air_ghost.csv' using 1:2 with linespoints ls 4 title 'ISPH, P = 0 on the air (air\_ghost)', \
       dir.'/far_slope_ghost.csv' using 1:2 with linespoints ls 5 title 'ISPH, extrapolated ghosts + relaxed density term (holds a tank at rest)', \
       dir.'/far_slope.csv' using 1:3 with linespoints ls 2 title '1 + a_y/g from the level'
}
