# Written by mgdriver: tolerance proportionality: largest error / rtol over the bench scenes
# Redraw with `gnuplot docs/bench/tolerance_proportionality.gp` from the same working directory (file names are relative to it).
set encoding utf8
set terminal svg size 900,600 dynamic noenhanced font 'sans,12' background '#ffffff'
if (!exists("mgd_output")) { mgd_output = 'docs/bench/tolerance_proportionality.svg' }
set output mgd_output
set datafile separator ','
# An empty cell (e.g. Us_m_s on a row that is not a shock) is a missing value: the point is skipped.
set datafile missing ''
set title 'tolerance proportionality: largest error / rtol over the bench scenes'
set xlabel 'rtol (atol = 1e-3 rtol)'
set ylabel 'error / rtol'
set grid
set key nobox Left reverse height 1.5
set key top left
set logscale x
set logscale y
plot 'docs/bench/proportionality.cvode-bdf.csv' using (column('rtol')):(column('ratio')) with linespoints lw 2 pt 6 ps 0.8 title 'cvode-bdf', \
     'docs/bench/proportionality.cvode-adams.csv' using (column('rtol')):(column('ratio')) with linespoints lw 2 pt 7 ps 1.1 title 'cvode-adams', \
     'docs/bench/proportionality.arkode-erk.csv' using (column('rtol')):(column('ratio')) with linespoints lw 2 pt 4 ps 0.8 title 'arkode-erk', \
     'docs/bench/proportionality.arkode-dirk.csv' using (column('rtol')):(column('ratio')) with linespoints lw 2 pt 5 ps 1.1 title 'arkode-dirk'
unset output
