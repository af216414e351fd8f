# SPDX-License-Identifier: MIT
# udev_rules.awk - a strict reader of udev rules files, for tests/cli/udev.sh where
# `udevadm verify` (systemd 254 and later; Debian 12 has 252) is missing.  Syntax and keys
# are those of udev(7): a rule is one line of comma-separated KEY OP "VALUE" pairs, a
# trailing backslash continues it, and '#' starts a comment line.  Stricter than udev on
# purpose: only ==, = and += are accepted, each only where udev(7) allows it for the key,
# so that a match written as an assignment (SUBSYSTEM="usb") is refused.
# Prints FILE:LINE: message for each fault and exits 1 when there is one.
function fault(msg) { printf "%s:%d: %s\n", FILENAME, start, msg; bad = 1 }
function check(rule,    key, attr, op, val, seen) {
	seen = 0
	while (rule != "") {
		sub(/^[ \t]+/, "", rule)
		if (!match(rule, /^[A-Z]+/)) { fault("expected a key at '" rule "'"); return }
		key = substr(rule, 1, RLENGTH); rule = substr(rule, RLENGTH + 1)
		attr = ""
		if (match(rule, /^\{[^}]*\}/)) {
			attr = substr(rule, 2, RLENGTH - 2); rule = substr(rule, RLENGTH + 1)
		}
		if (!(key in ops)) { fault("unknown key " key); return }
		if (braces[key] == "required" && attr == "") { fault(key " needs {name}"); return }
		if (braces[key] == "" && attr != "") { fault(key " takes no {name}"); return }
		sub(/^[ \t]+/, "", rule)
		if (!match(rule, /^(==|\+=|=)/)) { fault("expected ==, = or += after " key); return }
		op = substr(rule, 1, RLENGTH); rule = substr(rule, RLENGTH + 1)
		if (index(ops[key], "," op ",") == 0) {
			fault(key " cannot be used with " op " (udev(7))"); return
		}
		sub(/^[ \t]+/, "", rule)
		if (!match(rule, /^"([^"\\]|\\.)*"/)) { fault("value of " key " is not a quoted string"); return }
		val = substr(rule, 2, RLENGTH - 2); rule = substr(rule, RLENGTH + 1)
		seen++
		sub(/^[ \t]+/, "", rule)
		if (rule == "") break
		if (substr(rule, 1, 1) != ",") { fault("expected ',' after " key); return }
		rule = substr(rule, 2)
		sub(/^[ \t]+/, "", rule)
		if (rule == "") { fault("trailing ','"); return }
	}
	if (seen == 0) fault("empty rule")
}
BEGIN {
	# key -> the operators udev(7) documents for it: m = match (==), a = assign (= +=)
	n = split("ACTION:m DEVPATH:m KERNEL:m KERNELS:m SUBSYSTEM:m SUBSYSTEMS:m DRIVER:m " \
	    "DRIVERS:m ATTRS:m TAGS:m TEST:m PROGRAM:m RESULT:m CONST:m " \
	    "NAME:ma SYMLINK:ma ATTR:ma SYSCTL:ma ENV:ma TAG:ma " \
	    "OWNER:a GROUP:a MODE:a SECLABEL:a RUN:a LABEL:a GOTO:a IMPORT:a OPTIONS:a", kv, " ")
	for (i = 1; i <= n; i++) {
		split(kv[i], p, ":")
		ops[p[1]] = "," (index(p[2], "m") ? "==," : "") (index(p[2], "a") ? "=,+=," : "")
	}
	# keys that name an attribute, variable or type in braces: required or optional
	split("ATTR ATTRS SYSCTL ENV CONST SECLABEL IMPORT", r, " ")
	for (i in r) braces[r[i]] = "required"
	braces["TEST"] = "optional"; braces["RUN"] = "optional"
}
{
	line = $0
	if (cont == "") start = FNR
	if (sub(/\\$/, "", line)) { cont = cont line; next }
	line = cont line; cont = ""
	if (line ~ /^[ \t]*(#|$)/) next
	check(line)
}
END {
	if (cont != "") { start = FNR; fault("the file ends inside a continued line") }
	exit bad
}
