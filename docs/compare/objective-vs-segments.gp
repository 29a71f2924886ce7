# lobatto compare lunar-transfer, case A
# written by lobatto; re-run with: gnuplot objective-vs-segments.gp
$d_0 << EOD
616 0.129959 18 33.7521961003 1.240651e-03 1.064399e+00 2.322835e-02 NaN
1177 0.620368 35 33.7184581186 2.398321e-04 1.715536e-02 1.039921e-03 NaN
2332 0.346696 70 33.7103731269 4.809885e-09 3.905119e-04 7.092700e-07 NaN
4642 1.650136 140 33.7103732891 NaN 4.522459e-05 1.900716e-09 NaN
EOD
$d_1 << EOD
792 0.140768 70 33.6596390541 1.505004e-03 7.942707e-01 5.589009e-03 NaN
1562 0.302045 140 33.7013431897 2.678730e-04 3.622215e-01 1.709495e-03 NaN
3102 0.445005 280 33.7100033644 1.097361e-05 6.535391e-02 3.342065e-04 NaN
6182 0.964473 560 33.7103452665 8.312760e-07 1.022228e-02 2.967818e-05 NaN
EOD
$d_2 << EOD
2272 0.410836 250 33.5764689907 3.972199e-03 1.821981e+01 1.914199e-01 NaN
4522 0.678557 500 33.6756990334 1.028593e-03 3.445793e+00 3.142391e-02 NaN
9022 2.646142 1000 33.7028023122 2.245889e-04 3.547151e-01 2.224598e-03 NaN
18022 8.270824 2000 33.7087356807 4.857877e-05 4.670515e-02 4.738958e-04 NaN
EOD
set terminal pngcairo size 1280,800 noenhanced font 'Sans,11'
set output "docs/compare/objective-vs-segments.png.tmp"
reset
set grid
set border lw 1
set key inside bottom right box opaque
set title "lobatto compare lunar-transfer, case A\nobjective against mesh size" font ',13'
set xlabel "segments (total over the phases)"
set ylabel "objective"
set logscale x
set format x '%g'
set arrow from graph 0, first 33.7103732891 to graph 1, first 33.7103732891 nohead dt 3 lc rgb '#555555'
set label 'reference 33.7103733' at graph 0.02, first 33.7103732891 offset 0,0.7 tc rgb '#555555'
plot $d_0 using 3:4 with linespoints lw 2 pt 5 ps 1.3 dt 1 lc rgb '#1f77b4' title "gauss-lobatto-7", \
     $d_1 using 3:4 with linespoints lw 2 pt 7 ps 1.3 dt 1 lc rgb '#d62728' title "hermite-simpson", \
     $d_2 using 3:4 with linespoints lw 2 pt 9 ps 1.3 dt 1 lc rgb '#2ca02c' title "trapezoid"
set terminal svg size 1280,800 noenhanced font 'Sans,11' background rgb 'white'
set output "docs/compare/objective-vs-segments.svg.tmp"
reset
set grid
set border lw 1
set key inside bottom right box opaque
set title "lobatto compare lunar-transfer, case A\nobjective against mesh size" font ',13'
set xlabel "segments (total over the phases)"
set ylabel "objective"
set logscale x
set format x '%g'
set arrow from graph 0, first 33.7103732891 to graph 1, first 33.7103732891 nohead dt 3 lc rgb '#555555'
set label 'reference 33.7103733' at graph 0.02, first 33.7103732891 offset 0,0.7 tc rgb '#555555'
plot $d_0 using 3:4 with linespoints lw 2 pt 5 ps 1.3 dt 1 lc rgb '#1f77b4' title "gauss-lobatto-7", \
     $d_1 using 3:4 with linespoints lw 2 pt 7 ps 1.3 dt 1 lc rgb '#d62728' title "hermite-simpson", \
     $d_2 using 3:4 with linespoints lw 2 pt 9 ps 1.3 dt 1 lc rgb '#2ca02c' title "trapezoid"
unset output
