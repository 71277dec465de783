# Written by jamsweep report; rerun with: gnuplot hertz-friction.gp
set terminal pngcairo size 960,700 enhanced font 'DejaVu Sans,12'
set encoding utf8
set output 'hertz-friction.png'
set datafile separator ','
set tmargin 3
set label 100 "hertz, N = 1728, eta = 1, dt = 0.05: σ/p against I at constant Π, by inversion (paper Fig. 1)" at screen 0.5, screen 0.97 center noenhanced
set grid lc rgb '#dddddd'
set key outside right top spacing 1.1
set logscale xy
set format x '10^{%L}'
set xlabel 'I = Γ/Π^{1/2}'
set ylabel 'σ/p'
set xrange [0.000614295:0.0777029]
set yrange [0.0844723:0.367302]
set key title 'Π (inversion)'
pis = "0.0006625"
colours = "#1f77b4"
set format y '%g'
set ytics (0.1, 0.2, 0.3)
plot for [i=1:words(pis)] 'hertz-inversion.csv' skip 1 using 6:(abs($1-real(word(pis,i)))<1e-9*real(word(pis,i)) && strcol(3) eq 'ok' ? $8 : NaN):9 with yerrorlines lw 1.5 pt (i%13+1) lc rgb word(colours,i) title word(pis,i).' inverted', \
     0.3811337421*x**0.2 with lines lw 3 lc rgb 'black' title 'I^{1/5}', \
     (x>=0.001 && x<=0.1) ? 0.4523123642*x**0.1960758713 : NaN with lines dt 2 lw 2 lc rgb '#1f77b4' title 'fit Π = 0.0006625: φ = 0.196'
