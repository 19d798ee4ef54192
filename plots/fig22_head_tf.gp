# fig22_head_tf.gp: the transfer function of one output, typeset as the paper prints it (Figures 21-23)
# Written by tfgen --figures from the model seated12.model (built in).
# Render it in this directory: gnuplot fig22_head_tf.gp          (PNG)
#                              gnuplot -e 'term="pdfcairo"' fig22_head_tf.gp   (or "svg")
# The output is fig22_head_tf.png, .pdf or .svg beside this script.

if (!exists("term")) term = "pngcairo"   # pngcairo, pdfcairo or svg
base = "fig22_head_tf"

set encoding utf8
if (term eq "pngcairo") {
    set terminal pngcairo enhanced size 1500,644 font "DejaVu Sans,15" linewidth 1.5
    ext = "png"; fs = 15
} else { if (term eq "pdfcairo") {
    set terminal pdfcairo enhanced size 10.00in,4.26in font "DejaVu Sans,11" linewidth 1
    ext = "pdf"; fs = 11
} else { if (term eq "svg") {
    set terminal svg enhanced size 1500,644 font "DejaVu Sans,15" linewidth 1.5 background "white"
    ext = "svg"; fs = 15
} else {
    print base.".gp: term must be pngcairo, pdfcairo or svg, not ".term
    exit status 2
} } }
# fs: the font size in points; titles and notes are sized relative to it.
set output base.".".ext

unset border
unset tics
unset key
set margins 0,0,0,0
set xrange [0:1]
set yrange [0:1]
set label "Transfer function of mass head (displacement z_{10}) per unit force F at mass seat" at screen 0.5,0.9231 center font sprintf(",%d", fs + 3)
set label "G(s) = " at screen 0.07,0.5433 left font sprintf(",%d", fs + 2)
set label "2.6×10^{12} s^{17} + 1×10^{16} s^{16} + 1.7×10^{19} s^{15} + 1.3×10^{22} s^{14} + 5.4×10^{24} s^{13} + 1.4×10^{27} s^{12}" at screen 0.5600,0.7885 center
set label "+ 2.3×10^{29} s^{11} + 2.6×10^{31} s^{10} + 2.1×10^{33} s^{9} + 1.3×10^{35} s^{8} + 5.3×10^{36} s^{7} + 1.6×10^{38} s^{6}" at screen 0.5600,0.6923 center
set label "+ 3.3×10^{39} s^{5} + 5×10^{40} s^{4} + 5×10^{41} s^{3} + 3.5×10^{42} s^{2} + 1.411×10^{43} s + 2.5×10^{43}" at screen 0.5600,0.5962 center
set arrow from screen 0.18,0.5433 to screen 0.94,0.5433 nohead lw 1.2
set label "s^{24} + 17250 s^{23} + 1×10^{8} s^{22} + 3.4×10^{11} s^{21} + 6.0×10^{14} s^{20} + 6×10^{17} s^{19}" at screen 0.5600,0.4856 center
set label "+ 4×10^{20} s^{18} + 1.7×10^{23} s^{17} + 4.8×10^{25} s^{16} + 9×10^{27} s^{15} + 1.3×10^{30} s^{14} + 1.3×10^{32} s^{13}" at screen 0.5600,0.3894 center
set label "+ 1×10^{34} s^{12} + 5.8×10^{35} s^{11} + 2.6×10^{37} s^{10} + 8.9×10^{38} s^{9} + 2.3×10^{40} s^{8} + 4.49×10^{41} s^{7}" at screen 0.5600,0.2933 center
set label "+ 6×10^{42} s^{6} + 6.35×10^{43} s^{5} + 4.2×10^{44} s^{4} + 1.7×10^{45} s^{3} + 3×10^{45} s^{2}" at screen 0.5600,0.1971 center
set label "Coefficients computed by tfgen from the model's poles and zeros, rounded to the digits the paper prints. The denominator ends in exactly s^{2}: 2 poles at s = 0 (the body floats freely)." at screen 0.5,0.0577 center font sprintf(",%d", fs - 3)
plot NaN notitle
