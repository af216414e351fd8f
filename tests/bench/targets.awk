# tests/bench/targets.awk - the table at the end of `make bench`: every line
#     target NAME VALUE OP LIMIT UNIT
# in the benchmarks' output (leading blanks allowed; OP one of <= >= < >; VALUE "-" when
# the figure could not be measured here) becomes a row with the figure beside its target.
# A row is "ok", "SHORT" (the figure misses its target), "SKIP" (not measured) or "BAD"
# (a malformed target line: a benchmark's bug).  Exits 1 when any row is SHORT or BAD.
#   awk -f tests/bench/targets.awk FILE...
function num(s) {
	return s ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/
}
function meets(v, op, l) {
	if (op == "<=") return v <= l
	if (op == ">=") return v >= l
	if (op == "<") return v < l
	return v > l
}
$1 == "target" {
	n++
	name[n] = $2; val[n] = $3; op[n] = $4; lim[n] = $5
	unit[n] = $6
	for (i = 7; i <= NF; i++) unit[n] = unit[n] " " $i
	if (NF < 6 || (op[n] != "<=" && op[n] != ">=" && op[n] != "<" && op[n] != ">") ||
	    !num(lim[n]) || (val[n] != "-" && !num(val[n]))) {
		res[n] = "BAD"; line[n] = $0; bad++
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
	printf "%d figures: %d meet their targets, %d fall short, %d not measured%s\n", n,
	    good, short, skip, bad ? ", " bad " malformed target lines" : ""
	exit (short || bad) ? 1 : 0
}
