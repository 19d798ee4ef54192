# fig33_sine_head_vel.gp: the paper's Figure 33, and its Figures 24 and 44 (the three models are one linear system)
# Written by tfgen --figures from the model seated12.model (built in).
# Render it in this directory: gnuplot fig33_sine_head_vel.gp          (PNG)
#                              gnuplot -e 'term="pdfcairo"' fig33_sine_head_vel.gp   (or "svg")
# The output is fig33_sine_head_vel.png, .pdf or .svg beside this script.

if (!exists("term")) term = "pngcairo"   # pngcairo, pdfcairo or svg
base = "fig33_sine_head_vel"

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

set multiplot title "Figure 33. Sinusoidal wave input signal and the corresponding head's velocity" font sprintf(",%d", fs + 3)
set xrange [0:2]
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
set yrange [*:*]
set offsets 0, 0, graph 0.08, graph 0.08
plot "time_sine.dat" using 1:2 with lines lw 2 lc rgb "#0072BD" title "F(t) = 15 sin(2π·5 t) N at mass seat"

# The response, below.
set key at screen 0.1300,0.6403 left top vertical maxrows 1 Left reverse samplen 3 spacing 1 width 0 nobox noopaque
set tmargin at screen 0.6056
set bmargin at screen 0.10
set format x "%g"
set xlabel "Time (s)"
set yrange [*:*]
set offsets 0, 0, graph 0.05, graph 0.05
set ylabel "Head velocity (m s^{-1})"
plot "time_sine.dat" using 1:5 with lines lw 2 lc rgb "#D95319" title "head (z_{10}), dz/dt"
unset multiplot
