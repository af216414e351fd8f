// osc_vmc.js - a second, independent VMC receiver (the `osc` npm package) for
// tests/interop/run: every message's address and type tags against the VMC table of
// glovepup(1), the bone names against the documented mapping of the replay's joints, and
// the bundles' time tags "immediately" or monotonic.  Prints "port N" once it listens,
// then, after the stream has been quiet for a second, "ok - ..." / "not ok - ..." lines.
//
//   node osc_vmc.js MANPAGE JOINTS.json FRAMES bundle|nobundle
"use strict";
const fs = require("fs");
const osc = require("osc");

const [manPath, jointsPath, framesArg, mode] = process.argv.slice(2);
const frames = Number(framesArg);
let failed = 0;
function report(ok, what) {
    console.log((ok ? "ok - " : "not ok - ") + what);
    failed += ok ? 0 : 1;
}

// The table: ".It Li ADDRESS Vt TYPES" lines of the VMC subsection.
const man = fs.readFileSync(manPath, "utf8").split("\n");
const table = {};
let inVmc = false;
for (const line of man) {
    if (/^\.S[hs] /.test(line)) inVmc = line === ".Ss VMC";
    const m = inVmc && line.match(/^\.It Li (\/\S+) Vt (\S+)$/);
    if (m) table[m[1]] = m[2];
}
report(Object.keys(table).length === 4,
    "glovepup(1) lists 4 VMC messages: " + Object.entries(table).map(([a, t]) => a + " " + t).join(", "));

// glovepup(1)'s bone names: the replay's joints renamed as documented.
function unityName(j) {
    const finger = j.match(/^(Left|Right)Hand(Thumb|Index|Middle|Ring|Pinky)([123])$/);
    if (finger)
        return finger[1] + (finger[2] === "Pinky" ? "Little" : finger[2]) +
            ["Proximal", "Intermediate", "Distal"][finger[3] - 1];
    const limb = { Arm: "UpperArm", ForeArm: "LowerArm", UpLeg: "UpperLeg", Leg: "LowerLeg",
        ToeBase: "Toes" };
    const side = j.match(/^(Left|Right)(.*)$/);
    if (side && limb[side[2]]) return side[1] + limb[side[2]];
    return j;
}
const joints = JSON.parse(fs.readFileSync(jointsPath, "utf8"));
const bones = new Set(joints.map(unityName));

const bad = [];          // first few faults, for the report
let messages = 0, nbundles = 0, badBundles = 0, immediate = 0, lastTag = null, tagFault = "";
let lastT = -Infinity, tFault = "";
const seenBones = new Set();
function fault(s) { if (bad.length < 5 && !bad.includes(s)) bad.push(s); }

function checkMessage(msg) {
    messages++;
    const types = msg.args.map(a => a.type).join("");
    if (!(msg.address in table)) return fault("unknown address " + msg.address);
    if (types !== table[msg.address])
        fault(msg.address + " has type tags " + types + ", glovepup(1) says " + table[msg.address]);
    if (msg.address === "/VMC/Ext/Bone/Pos") {
        const name = msg.args[0].value;
        if (!bones.has(name)) fault("bone name " + name + " is not in glovepup(1)'s mapping");
        seenBones.add(name);
    }
    if (msg.address === "/VMC/Ext/T") {
        const t = msg.args[0].value;
        if (t < lastT && !tFault) tFault = t + " after " + lastT;
        lastT = t;
    }
}

const port = new osc.UDPPort({ localAddress: "127.0.0.1", localPort: 0, metadata: true });
let quiet = null;
function finish() {
    port.close();
    const want = frames * (3 + bones.size);
    report(messages >= 0.9 * want,
        `received ${messages} of the ${want} messages sent (at least 90%, UDP may drop)`);
    report(bad.length === 0, "every message's address and type tags are glovepup(1)'s" +
        (bad.length ? ": " + bad.join("; ") : ""));
    report(seenBones.size === bones.size,
        `all ${bones.size} bones arrive, named as glovepup(1) maps the joints (${seenBones.size} seen)`);
    report(!tFault, "/VMC/Ext/T never goes back" + (tFault ? " (" + tFault + ")" : ""));
    if (mode === "bundle") {
        report(nbundles >= 0.9 * frames && badBundles === 0,
            `${nbundles} bundles, each one frame: OK, T, Root/Pos and ${bones.size} Bone/Pos` +
            (badBundles ? ` (${badBundles} not)` : ""));
        report(!tagFault, "every bundle's time tag is \"immediately\" or later than the last" +
            ` (${immediate} immediately, ${nbundles - immediate} timed)` +
            (tagFault ? ": " + tagFault : ""));
    } else {
        report(nbundles === 0, `--vmc-no-bundle sends no bundle (${nbundles} seen)`);
    }
    process.exit(failed ? 1 : 0);
}
function touch() {
    clearTimeout(quiet);
    quiet = setTimeout(finish, 1000);
}

port.on("ready", () => {
    console.log("port " + port.socket.address().port);
    setTimeout(() => { if (quiet === null) finish(); }, 30000);
});
port.on("message", (msg) => { touch(); checkMessage(msg); });
port.on("bundle", (bundle) => {
    touch();
    nbundles++;
    const count = {};
    for (const p of bundle.packets) count[p.address] = (count[p.address] || 0) + 1;
    if (count["/VMC/Ext/OK"] !== 1 || count["/VMC/Ext/T"] !== 1 ||
        count["/VMC/Ext/Root/Pos"] !== 1 || count["/VMC/Ext/Bone/Pos"] !== bones.size)
        badBundles++;
    const raw = bundle.timeTag.raw;
    if (raw[0] === 0 && raw[1] === 1) {
        immediate++;
    } else {
        if (lastTag && (raw[0] < lastTag[0] || (raw[0] === lastTag[0] && raw[1] < lastTag[1])) &&
            !tagFault)
            tagFault = raw.join(".") + " after " + lastTag.join(".");
        lastTag = raw;
    }
});
port.on("error", (e) => { fault("receiver error: " + e.message); });
port.open();
