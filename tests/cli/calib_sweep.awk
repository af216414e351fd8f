# SPDX-License-Identifier: MIT
# calib_sweep.awk - a synthetic calibration session as a trace, for tests/cli/calibrate.sh:
# rest 0..3 s at each box centre, sweep 3..13 s (a clipped-sine Lissajous that dwells at
# the box faces), fingers 13..19 s (open, fist), with noise, lost samples and outliers.
# Variables: meta=1 writes the calib.* @meta windows; flat=1 keeps the fingers still;
# cont=1 sweeps and bends the fingers all the time (any window works: the wizard test).
function noise(a) { return (rand() * 2 - 1) * a }
function wave(t, f, ph,    v) { v = 1.3 * sin(6.2831853 * f * t + ph); return v > 1 ? 1 : v < -1 ? -1 : v }
BEGIN {
	srand(7)
	lo["L",0] = -0.40; hi["L",0] = -0.05; lo["R",0] = 0.05; hi["R",0] = 0.40
	for (h = 0; h < 2; h++) {
		s = h ? "R" : "L"
		lo[s,1] = -0.10; hi[s,1] = 0.25; lo[s,2] = -0.20; hi[s,2] = 0.15
	}
	print "glovepup-trace 1"
	if (meta) print "@meta source=synthetic calib.rest=0..3 calib.sweep=3..13 calib.fingers=13..19"
	for (i = 0; i <= 19 * 60; i++) {
		t = i / 60
		for (h = 0; h < 2; h++) {
			s = h ? "R" : "L"
			if (rand() < 0.01) { printf "%.6f %s lost\n", t, s; continue }
			for (a = 0; a < 3; a++) {
				c = (lo[s,a] + hi[s,a]) / 2; r = (hi[s,a] - lo[s,a]) / 2
				p[a] = c + noise(0.002)
				if ((t >= 3 && t < 13) || cont)
					p[a] = c + r * wave(t, 0.31 + 0.17 * a + 0.05 * h, a) + noise(0.002)
				if (rand() < 0.006) p[a] = c + (rand() < 0.5 ? -1.5 : 1.5)
			}
			b = 0.1
			if ((t >= 13 || cont) && !flat) b = 0.1 + 0.8 * (0.5 - 0.5 * cos(3.14159265 * (t - 13)))
			printf "%.6f %s %.4f %.4f %.4f 0 0 0", t, s, p[0], p[1], p[2]
			for (f = 0; f < 5; f++) printf " %.4f", b + noise(0.01) + 0.02
			printf "\n"
		}
	}
}
