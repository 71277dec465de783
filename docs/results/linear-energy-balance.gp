# Written by jamsweep report; rerun with: gnuplot linear-energy-balance.gp
set terminal pngcairo size 960,700 enhanced font 'DejaVu Sans,12'
set encoding utf8
set output 'linear-energy-balance.png'
set datafile separator ','
set tmargin 3
set label 100 "linear, N = 1728, eta = 1, dt = 0.05: energy balance (paper Fig. 4)" at screen 0.5, screen 0.97 center noenhanced
set grid lc rgb '#dddddd'
set key outside right top spacing 1.1
set logscale xy
set format x '10^{%L}'
set format y '10^{%L}'
set xlabel 'ΣΓ'
set ylabel 'ν (T/ka^2)^{3/2}'
set xrange [7.79573e-17:0.00565877]
set yrange [7.79573e-17:0.00565877]
set key title 'ν'
nus = "0.645 0.65"
colours = "#1f77b4 #d62728"
plot for [i=1:words(nus)] 'linear-energy-balance.csv' skip 1 using 3:(abs($1-real(word(nus,i)))<1e-9 ? $5 : NaN):4:6 with xyerrorbars pt (i%13+1) lc rgb word(colours,i) title word(nus,i), \
     x with lines lw 2 lc rgb 'black' title 'ν T^{3/2} = ΣΓ (Eq. 7)', \
     0.02324382445*x**1.136593515 with lines dt 2 lw 2 lc rgb '#d62728' title 'fit: (ΣΓ)^{1.14}'
