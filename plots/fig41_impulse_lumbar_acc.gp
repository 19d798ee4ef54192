# fig41_impulse_lumbar_acc.gp: the paper's Figure 41
# Written by tfgen --figures from the model seated12.model (built in).
# Render it in this directory: gnuplot fig41_impulse_lumbar_acc.gp          (PNG)
#                              gnuplot -e 'term="pdfcairo"' fig41_impulse_lumbar_acc.gp   (or "svg")
# The output is fig41_impulse_lumbar_acc.png, .pdf or .svg beside this script.

if (!exists("term")) term = "pngcairo"   # pngcairo, pdfcairo or svg
base = "fig41_impulse_lumbar_acc"

set encoding utf8
if (term eq "pngcairo") {
    set terminal pngcairo enhanced size 1400,1000 font "DejaVu Sans,14" linewidth 1.5
    ext = "png"; fs = 14
} else { if (term eq "pdfcairo") {
    set terminal pdfcairo enhanced size 7.50in,5.36in font "DejaVu Sans,11" linewidth 1
    ext = "pdf"; fs = 11
} else { if (term eq "svg") {
    set terminal svg enhanced size 1400,1000 font "DejaVu Sans,14" linewidth 1.5 background "white"
    ext = "svg"; fs = 14
} else {
    print base.".gp: term must be pngcairo, pdfcairo or svg, not ".term
    exit status 2
} } }
# fs: the font size in points; titles and notes are sized relative to it.
set output base.".".ext

set multiplot title "Figure 41. Impulse-function input signal and the corresponding lumbar spine's acceleration" font sprintf(",%d", fs + 3)
set xrange [-0.050000000000000003:2]
set grid xtics ytics lt 1 lc rgb "#c0c0c0" lw 0.7
set border lw 1
set lmargin at screen 0.13
set rmargin at screen 0.96

# The input force, above; each legend above its panel, outside the data.
set key at screen 0.1300,0.9350 left top vertical maxrows 1 Left reverse samplen 3 spacing 1 width 0 nobox noopaque
set tmargin at screen 0.9003
set bmargin at screen 0.6603
set format x ""
unset xlabel
set ylabel "Input force (N)"
set yrange [-0.1:1.3]
set ytics 0.5
set arrow 1 from 0,0 to 0,1 head filled size screen 0.012,25 lw 3 lc rgb "#0072BD"
set label 1 "unit impulse, 1 N s, at t = 0 (F(t) = δ(t))" at graph 0.06, 0.72 left
plot "time_impulse.dat" using 1:2 with lines lw 2 lc rgb "#0072BD" title "F(t) at mass seat"
unset arrow 1
unset label 1
set ytics autofreq

# The response, below.
set key at screen 0.1300,0.6403 left top vertical maxrows 1 Left reverse samplen 3 spacing 1 width 0 nobox noopaque
set tmargin at screen 0.6056
set bmargin at screen 0.10
set format x "%g"
set xlabel "Time (s)"
set yrange [*:*]
set offsets 0, 0, graph 0.05, graph 0.05
set ylabel "Lumbar spine acceleration (m s^{-2} per N s)"
plot "time_impulse.dat" using 1:9 with lines lw 2 lc rgb "#A2142F" title "lumbar (z_{4}), d^2z/dt^2"
unset multiplot
