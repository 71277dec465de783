colours = "#1f77b4 #d62728 #2ca02c #9467bd #ff7f0e #8c564b #e377c2 #17becf #7f7f7f #bcbd22 #000080"
# Written by jamsweep report; rerun with: gnuplot linear-pi-gamma.gp
set terminal pngcairo size 960,700 enhanced font 'DejaVu Sans,12'
set encoding utf8
set output 'linear-pi-gamma.png'
set datafile separator ','
set tmargin 3
set label 100 "linear, N = 1728, eta = 1, dt = 0.05: Π against Γ (paper Fig. 3)" at screen 0.5, screen 0.97 center noenhanced
set grid lc rgb '#dddddd'
set key outside right top spacing 1.1
set logscale xy
set format x '10^{%L}'
set format y '10^{%L}'
set xlabel "Γ = γ(m/k)^{1/2}"
set ylabel "Π = pa/k"
set xrange [6.66667e-06:0.15]
set yrange [3.26552e-09:0.135186]
set key title 'ν'
nus = "0.6 0.62 0.63 0.635 0.64 0.645 0.65 0.655 0.66 0.67 0.68"
plot for [i=1:words(nus)] 'linear-flow-curves.csv' skip 1 using 2:(abs($1-real(word(nus,i)))<1e-9 ? $5 : NaN):6 with yerrorlines lw 1.5 pt (i%13+1) ps 0.9 lc rgb word(colours,i) title word(nus,i), \
     0.3555228591*x**(0.5714285714) with lines lw 3 lc rgb 'black' title 'Γ^{4/7}', \
     (x/0.001)**2 with lines dt 2 lw 1 lc rgb '#777777' title 'I = 10^{-3}', \
     (x/0.01)**2 with lines dt 2 lw 1 lc rgb '#777777' title 'I = 10^{-2}', \
     (x/0.1)**2 with lines dt 2 lw 1 lc rgb '#777777' title 'I = 10^{-1}', \
     (x/1)**2 with lines dt 2 lw 1 lc rgb '#777777' title 'I = 10^{0}'
