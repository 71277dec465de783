# Written by jamsweep report; rerun with: gnuplot linear-nu-c.gp
set terminal pngcairo size 960,700 enhanced font 'DejaVu Sans,12'
set encoding utf8
set output 'linear-nu-c.png'
set datafile separator ','
set tmargin 3
set label 100 "linear, N = 1728, eta = 1, dt = 0.05: curvature of the flow curves, Γ 1e-05 .. 0.001" at screen 0.5, screen 0.97 center noenhanced
set grid lc rgb '#dddddd'
set key outside right top spacing 1.1
set xlabel 'ν'
set ylabel 'd^2 ln y / d(ln Γ)^2'
set key title ''
set xzeroaxis lt -1
set object 1 rect from 0.6454836896, graph 0 to 0.6471455401, graph 1 fc rgb '#dddddd' fs solid 0.6 noborder behind
set arrow 1 from 0.6463146148, graph 0 to 0.6463146148, graph 1 nohead lw 2 lc rgb 'black'
set label 1 'ν_c = 0.64631 ± 0.00083' at 0.6463146148, graph 0.93 offset 1,0
plot 'linear-nu-c.csv' skip 1 using 1:3:4 with yerrorlines lw 1.5 pt 7 lc rgb '#1f77b4' title 'y = Σ', '' skip 1 using 1:8:9 with yerrorlines lw 1.5 pt 5 lc rgb '#d62728' title 'y = Π'
