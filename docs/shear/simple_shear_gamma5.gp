# Simple shear F12: 0 -> 5 of the seed PMMA, hypoelastic MGEOS (Jaumann rate) against hyperelastic HEMGEOS
# (neo-Hookean).  Top: shear stress sxy; bottom: normal-stress difference sxx - syy (the pressure cancels).
# Left: elastic (lines: mgdriver's default integrator; points: the closed forms of
# reference/generate_closed_form.py); right: Linear hardening (points: the converged references).
# Drawn by make_plots.sh, which sets run_dir (the four runs) and out; run from the repository root.
if (!exists("run_dir")) { run_dir = "build/shear" }
if (!exists("out")) { out = "docs/shear/simple_shear_gamma5.svg" }
run(s) = run_dir . "/simple_shear_gamma5_" . s . ".csv"
cf(s) = "reference/closed_form/simple_shear_gamma5_" . s . ".csv"
cv(s) = "reference/converged/simple_shear_gamma5_" . s . ".csv"

set encoding utf8
set terminal svg size 1100,800 dynamic noenhanced font 'sans,12' background '#ffffff'
set output out
set datafile separator ','
set datafile columnheaders
set grid
set key nobox Left reverse top left
set xrange [0:5]
set xlabel 'shear strain γ = F12'
set style line 1 lc rgb '#d62728' lw 2            # MGEOS run
set style line 2 lc rgb '#1f77b4' lw 2            # HEMGEOS run
set style line 3 lc rgb '#d62728' pt 6 ps 0.8     # MGEOS reference
set style line 4 lc rgb '#1f77b4' pt 4 ps 0.8     # HEMGEOS reference
# sxx - syy of the current row (gnuplot functions need an argument; it is unused)
N1(unused) = column("sxx_MPa") - column("syy_MPa")

set multiplot layout 2,2 title 'Seed PMMA, simple shear F12: 0 → 5 at 1e3 /s, adiabatic (paths/simple_shear_gamma5_*.path)'
set title 'elastic: sxy'
set ylabel 'sxy (MPa)'
plot run("mgeos") using "F12":"sxy_MPa" with lines ls 1 title 'MGEOS (Jaumann)', \
     cf("mgeos") every 5 using "F12":"sxy_MPa" with points ls 3 title 'closed form G sin γ', \
     run("hemgeos") using "F12":"sxy_MPa" with lines ls 2 title 'HEMGEOS (neo-Hookean)', \
     cf("hemgeos") every 5 using "F12":"sxy_MPa" with points ls 4 title 'closed form G γ'
set title 'Linear hardening (yield 40 MPa, Ep 1500 MPa): sxy'
plot run("plastic_mgeos") using "F12":"sxy_MPa" with lines ls 1 title 'MGEOS (Jaumann)', \
     cv("plastic_mgeos") every 5 using "F12":"sxy_MPa" with points ls 3 title 'converged reference', \
     run("plastic_hemgeos") using "F12":"sxy_MPa" with lines ls 2 title 'HEMGEOS (neo-Hookean)', \
     cv("plastic_hemgeos") every 5 using "F12":"sxy_MPa" with points ls 4 title 'converged reference'
set title 'elastic: sxx - syy'
set ylabel 'sxx - syy (MPa)'
plot run("mgeos") using "F12":(N1(0)) with lines ls 1 title 'MGEOS (Jaumann)', \
     cf("mgeos") every 5 using "F12":(N1(0)) with points ls 3 title 'closed form 2G (1 - cos γ)', \
     run("hemgeos") using "F12":(N1(0)) with lines ls 2 title 'HEMGEOS (neo-Hookean)', \
     cf("hemgeos") every 5 using "F12":(N1(0)) with points ls 4 title 'closed form G γ²'
set title 'Linear hardening: sxx - syy'
plot run("plastic_mgeos") using "F12":(N1(0)) with lines ls 1 title 'MGEOS (Jaumann)', \
     cv("plastic_mgeos") every 5 using "F12":(N1(0)) with points ls 3 title 'converged reference', \
     run("plastic_hemgeos") using "F12":(N1(0)) with lines ls 2 title 'HEMGEOS (neo-Hookean)', \
     cv("plastic_hemgeos") every 5 using "F12":(N1(0)) with points ls 4 title 'converged reference'
unset multiplot
unset output
