# Written by jamsweep report; rerun with: gnuplot linear-friction.gp
set terminal pngcairo size 960,700 enhanced font 'DejaVu Sans,12'
set encoding utf8
set output 'linear-friction.png'
set datafile separator ','
set tmargin 3
set label 100 "linear, N = 1728, eta = 1, dt = 0.05: σ/p against I at constant Π, by inversion (paper Fig. 1)" at screen 0.5, screen 0.97 center noenhanced
set grid lc rgb '#dddddd'
set key outside right top spacing 1.1
set logscale xy
set format x '10^{%L}'
set xlabel 'I = Γ/Π^{1/2}'
set ylabel 'σ/p'
set xrange [0.000141421:0.860587]
set yrange [0.0771402:0.704198]
set key title 'Π (inversion)'
pis = "0.00125 5.4e-05"
colours = "#1f77b4 #d62728"
set format y '%g'
set ytics (0.1, 0.2, 0.3, 0.5)
plot for [i=1:words(pis)] 'linear-inversion.csv' skip 1 using 6:(abs($1-real(word(pis,i)))<1e-9*real(word(pis,i)) && strcol(3) eq 'ok' ? $8 : NaN):9 with yerrorlines lw 1.5 pt (i%13+1) lc rgb word(colours,i) title word(pis,i).' inverted', \
     for [i=1:words(pis)] 'linear-direct.csv' skip 1 using 9:(abs($1-real(word(pis,i)))<1e-9*real(word(pis,i)) ? $11 : NaN):10:12 with xyerrorbars pt 5 ps 1.3 lc rgb word(colours,i) title word(pis,i).' direct', \
     0.4592473613*x**0.2 with lines lw 3 lc rgb 'black' title 'I^{1/5}', \
     (x>=0.001 && x<=0.1) ? 0.432075175*x**0.1951324737 : NaN with lines dt 2 lw 2 lc rgb '#1f77b4' title 'fit Π = 0.00125: φ = 0.195', \
     (x>=0.001 && x<=0.1) ? 0.3666867568*x**0.1519993937 : NaN with lines dt 2 lw 2 lc rgb '#d62728' title 'fit Π = 5.4e-05: φ = 0.152'
