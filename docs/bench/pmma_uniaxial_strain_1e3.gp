# Written by mgdriver: work-precision: pmma_uniaxial_strain_1e3
# Redraw with `gnuplot docs/bench/pmma_uniaxial_strain_1e3.gp` from the same working directory (file names are relative to it).
set encoding utf8
set terminal svg size 900,600 dynamic noenhanced font 'sans,12' background '#ffffff'
if (!exists("mgd_output")) { mgd_output = 'docs/bench/pmma_uniaxial_strain_1e3.svg' }
set output mgd_output
set datafile separator ','
# An empty cell (e.g. Us_m_s on a row that is not a shock) is a missing value: the point is skipped.
set datafile missing ''
set title 'work-precision: pmma_uniaxial_strain_1e3'
set xlabel 'wall time per run (s, median)'
set ylabel 'error (max |x - x_ref| / max |x_ref|)'
set grid
set key nobox Left reverse height 1.5
set key top right
set logscale x
set logscale y
plot 'docs/bench/pmma_uniaxial_strain_1e3.incremental.csv' using (column('wall_s')):(column('error')) with linespoints lw 2 pt 6 ps 0.8 title 'incremental', \
     'docs/bench/pmma_uniaxial_strain_1e3.cvode-bdf.csv' using (column('wall_s')):(column('error')) with linespoints lw 2 pt 7 ps 1.1 title 'cvode-bdf', \
     'docs/bench/pmma_uniaxial_strain_1e3.cvode-adams.csv' using (column('wall_s')):(column('error')) with linespoints lw 2 pt 4 ps 0.8 title 'cvode-adams', \
     'docs/bench/pmma_uniaxial_strain_1e3.arkode-erk.csv' using (column('wall_s')):(column('error')) with linespoints lw 2 pt 5 ps 1.1 title 'arkode-erk', \
     'docs/bench/pmma_uniaxial_strain_1e3.arkode-dirk.csv' using (column('wall_s')):(column('error')) with linespoints lw 2 pt 8 ps 0.8 title 'arkode-dirk'
unset output
