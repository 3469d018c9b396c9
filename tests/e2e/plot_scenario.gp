# The plots of a scenario's two runs (the paper's Fig. 8-9), beside its logs:
# gnuplot (Debian gnuplot-nox), SVG. Called by plot_scenario.sh, which sets:
#   dir          the scenario's folder: feet_ref.csv (hycol fk --trajectory of
#                pilot.csv's q_ref_, the same in both runs), safety-off/ and
#                safety-on/ with softboard.csv (hycol-softboard --csv) and
#                feet.csv (hycol fk --trajectory of joints.csv)
#   name         the title: robot and scenario
#   t_end_us     the runs' last softboard.csv time
#   cap, js      softboard.csv's columns of the closest capsule pair (m) and
#                joint-space pair (rad)
#   joints, tau  the joints whose safety torque is not zero (safety on) and
#                their softboard.csv columns
#   feet, ref    the foot frames the scenario drives and the column of each
#                one's x in feet_ref.csv (y, z follow; feet.csv has them in
#                this order from column 2)
#   x_mid, y_mid, z_mid, span  the feet views' centre and side (m): one
#                scale on every axis
# Writes dir/distances.svg, dir/safety_torques.svg, dir/feet.svg. Any error
# (a missing file or column) stops gnuplot with a non-zero exit.
#
# Every "using" names plain column numbers: gnuplot installs a signal
# handler around each expression it evaluates per point, two system calls
# that cost ~25 us each inside user-mode Linux (seconds per plot). Time is
# therefore plotted in us, its axis labelled in s.

set terminal svg size 1000,700 font "sans,12" noenhanced background rgb "white"
set datafile separator ","
set datafile columnheaders
set grid
off = dir."/safety-off/"
on = dir."/safety-on/"

# The time axis: ticks every 0.1, 0.2, 0.5, 1, 2 or 5 s (at most ~10).
t_end = t_end_us * 1e-6
step = 0.1
do for [s in "0.2 0.5 1 2 5 10 20 50"] { if (t_end / step > 10) { step = real(s) } }
set xrange [0:t_end_us]
set xtics ()
do for [k = 0:int(t_end / step + 1e-9)] { set xtics add (sprintf("%g", k * step) k * step * 1e6) }
set xlabel "time (s)"

# 1. The model's closest pairs over time, safety off against on.
set output dir."/distances.svg"
set key outside top center horizontal
set style line 1 lc rgb "#d62728" lw 3.5
set style line 2 lc rgb "#1f77b4" lw 1.5
set multiplot layout 2,1 title name.": the model's closest pairs (hycol-softboard, every ms)"
set ylabel "capsule pair distance (m)"
plot 0 with lines lc rgb "black" dt 2 notitle, \
     off."softboard.csv" using 1:cap with lines ls 1 title "closest capsule pair, safety off", \
     on."softboard.csv" using 1:cap with lines ls 2 title "closest capsule pair, safety on"
set ylabel "joint-space pair distance (rad)"
plot 0 with lines lc rgb "black" dt 2 notitle, \
     off."softboard.csv" using 1:js with lines ls 1 title "closest joint-space pair, safety off", \
     on."softboard.csv" using 1:js with lines ls 2 title "closest joint-space pair, safety on"
unset multiplot
set output

# 2. The safety torque the gateway added, safety on.
set output dir."/safety_torques.svg"
set key inside left top vertical Left reverse width 2 box opaque
set title name.": safety torque added to each command (safety on; joints where it is not zero)"
set ylabel "safety torque (N·m)"
plot for [i = 1:words(joints)] on."softboard.csv" using 1:int(word(tau, i)) with lines lw 1.5 title word(joints, i)
unset title
set output

# 3. The feet: reference (the pilot's q_ref) and actual (the simulated
# joints), safety off and on; three views in the base frame, each square
# over the same span. A dot where the reference starts; the legend once,
# under the views.
set terminal svg size 1400,620 font "sans,12" noenhanced background rgb "white"
set output dir."/feet.svg"
set xtics autofreq
set autoscale xy
set size square
set key at screen 0.5, 0.02 center bottom horizontal Left reverse maxrows 2 box opaque
colour(i) = word("#2ca02c #9467bd #ff7f0e #8c564b #e377c2 #17becf", (i - 1) % 6 + 1)
axis(c) = strstrt("xyz", c) - 1
mid(c) = value(c."_mid")
set multiplot layout 1,3 title name.": foot paths, reference and actual (base frame)" margins 0.06, 0.98, 0.26, 0.92 spacing 0.06, 0
do for [view in "x:z y:z x:y"] {
  a = substr(view, 1, 1)
  b = substr(view, 3, 3)
  set xlabel a." (m)"
  set ylabel b." (m)"
  set xrange [mid(a) - span / 2:mid(a) + span / 2]
  set yrange [mid(b) - span / 2:mid(b) + span / 2]
  if (view eq "x:z") { set key on } else { set key off }
  plot for [i = 1:words(feet)] dir."/feet_ref.csv" using int(word(ref, i)) + axis(a):int(word(ref, i)) + axis(b) \
         with lines dt 2 lw 1.5 lc rgb colour(i) title word(feet, i)." reference", \
       for [i = 1:words(feet)] off."feet.csv" using 2 + 3 * (i - 1) + axis(a):2 + 3 * (i - 1) + axis(b) \
         with lines lw 1 lc rgb colour(i) title word(feet, i)." safety off", \
       for [i = 1:words(feet)] on."feet.csv" using 2 + 3 * (i - 1) + axis(a):2 + 3 * (i - 1) + axis(b) \
         with lines lw 2.5 lc rgb colour(i) title word(feet, i)." safety on", \
       for [i = 1:words(feet)] dir."/feet_ref.csv" every ::0::0 using int(word(ref, i)) + axis(a):int(word(ref, i)) + axis(b) \
         with points pt 7 ps 0.6 lc rgb colour(i) notitle
}
unset multiplot
set output
