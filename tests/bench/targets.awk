# SPDX-License-Identifier: MIT
# tests/bench/targets.awk - the table at the end of `make bench`: every line
#     target NAME VALUE OP LIMIT UNIT
#     wall NAME VALUE OP REFERENCE UNIT
# in the benchmarks' output (leading blanks allowed; OP one of <= >= < >; VALUE "-" when
# the figure could not be measured here) becomes a row with the figure beside its target.
# Targets are on what a busy machine does not change: instruction counts, bytes, writes,
# ratios.  A target row is "ok", "SHORT" (the figure misses its target), "SKIP" (not
# measured) or "BAD" (a malformed line, or a target on a wall-clock unit: a benchmark's
# bug).  Wall-clock figures (times, rates per second) come as `wall` lines: each is shown
# beside its reference as "wall" or "slow" (with the load average), and never fails the
# run, since another program on the machine slows it.  Exits 1 when any target row is
# SHORT or BAD.
#   awk [-v load=LOADAVG] -f tests/bench/targets.awk FILE...
function num(s) {
	return s ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/
}
function meets(v, op, l) {
	if (op == "<=") return v <= l
	if (op == ">=") return v >= l
	if (op == "<") return v < l
	return v > l
}
# a unit of time or of something per second: what the wall clock measures
function wallclock(u) {
	sub(/ .*/, "", u)
	return u ~ /^(ns|us|µs|ms|s|min|Hz|fps)$/ || u ~ /^[a-z]+\/s$/
}
$1 == "wall" {
	nw++
	wname[nw] = $2; wval[nw] = $3; wop[nw] = $4; wref[nw] = $5; wunit[nw] = $6
	for (i = 7; i <= NF; i++) wunit[nw] = wunit[nw] " " $i
	if (NF < 6 || (wop[nw] != "<=" && wop[nw] != ">=" && wop[nw] != "<" && wop[nw] != ">") ||
	    !num(wref[nw]) || (wval[nw] != "-" && !num(wval[nw]))) {
		wres[nw] = "BAD"; wline[nw] = $0; bad++
	} else if (wval[nw] == "-") {
		wres[nw] = "SKIP"
	} else if (meets(wval[nw] + 0, wop[nw], wref[nw] + 0)) {
		wres[nw] = "wall"; wgood++
	} else {
		wres[nw] = "slow"; wslow++
	}
	if (length(wname[nw]) > w) w = length(wname[nw])
	next
}
$1 == "target" {
	n++
	name[n] = $2; val[n] = $3; op[n] = $4; lim[n] = $5
	unit[n] = $6
	for (i = 7; i <= NF; i++) unit[n] = unit[n] " " $i
	if (NF < 6 || (op[n] != "<=" && op[n] != ">=" && op[n] != "<" && op[n] != ">") ||
	    !num(lim[n]) || (val[n] != "-" && !num(val[n]))) {
		res[n] = "BAD"; line[n] = $0; bad++
	} else if (wallclock(unit[n])) {
		res[n] = "BAD"; line[n] = $0 " (a wall-clock unit: make it a wall line)"; bad++
	} else if (val[n] == "-") {
		res[n] = "SKIP"; skip++
	} else if (meets(val[n] + 0, op[n], lim[n] + 0)) {
		res[n] = "ok"; good++
	} else {
		res[n] = "SHORT"; short++
	}
	if (length(name[n]) > w) w = length(name[n])
}
END {
	print "== targets (issue figures beside their targets; SHORT: falls short, make bench fails)"
	if (n == 0) {
		print "  no target lines in the benchmarks' output"
		exit 1
	}
	for (i = 1; i <= n; i++) {
		if (res[i] == "BAD") {
			printf "  %-5s malformed target line: %s\n", res[i], line[i]
			continue
		}
		printf "  %-5s %-" w "s %12s  %-2s %-10s %s\n", res[i], name[i], val[i],
		    op[i], lim[i], unit[i]
	}
	if (nw > 0)
		printf "  wall-clock figures beside their references (never failing%s):\n",
		    load != "" ? "; load average " load : ""
	for (i = 1; i <= nw; i++) {
		if (wres[i] == "BAD") {
			printf "  %-5s malformed wall line: %s\n", wres[i], wline[i]
			continue
		}
		printf "  %-5s %-" w "s %12s  %-2s %-10s %s\n", wres[i], wname[i], wval[i],
		    wop[i], wref[i], wunit[i]
	}
	printf "%d figures: %d meet their targets, %d fall short, %d not measured%s", n,
	    good, short, skip, bad ? ", " bad " malformed target lines" : ""
	if (nw > 0)
		printf "; %d wall-clock figures, %d within their references, %d slower", nw,
		    wgood, wslow
	printf "\n"
	exit (short || bad) ? 1 : 0
}
