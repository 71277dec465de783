colours = "#1f77b4 #d62728 #2ca02c #9467bd #ff7f0e #8c564b #e377c2 #17becf #7f7f7f"
# Written by jamsweep report; rerun with: gnuplot hertz-pi-gamma.gp
set terminal pngcairo size 960,700 enhanced font 'DejaVu Sans,12'
set encoding utf8
set output 'hertz-pi-gamma.png'
set datafile separator ','
set tmargin 3
set label 100 "hertz, N = 1728, eta = 1, dt = 0.05: Π against Γ (paper Fig. 3)" at screen 0.5, screen 0.97 center noenhanced
set grid lc rgb '#dddddd'
set key outside right top spacing 1.1
set logscale xy
set format x '10^{%L}'
set format y '10^{%L}'
set xlabel "Γ' = γ(m/k''a^{1/2})^{1/2}"
set ylabel "Π' = pa^{1/2}/k''"
set xrange [2.10819e-05:0.0474342]
set yrange [2.85028e-07:0.0250216]
set key title 'ν'
nus = "0.62 0.63 0.64 0.645 0.65 0.655 0.66 0.67 0.68"
plot for [i=1:words(nus)] 'hertz-flow-curves.csv' skip 1 using 2:(abs($1-real(word(nus,i)))<1e-9 ? $5 : NaN):6 with yerrorlines lw 1.5 pt (i%13+1) ps 0.9 lc rgb word(colours,i) title word(nus,i), \
     0.04041058122*x**(0.5888692385) with lines lw 3 lc rgb 'black' title 'Γ^{0.59} (fitted at ν_c)', \
     (x/0.001)**2 with lines dt 2 lw 1 lc rgb '#777777' title 'I = 10^{-3}', \
     (x/0.01)**2 with lines dt 2 lw 1 lc rgb '#777777' title 'I = 10^{-2}', \
     (x/0.1)**2 with lines dt 2 lw 1 lc rgb '#777777' title 'I = 10^{-1}', \
     (x/1)**2 with lines dt 2 lw 1 lc rgb '#777777' title 'I = 10^{0}'
