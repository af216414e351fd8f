// SPDX-License-Identifier: MIT
// osc_vmc.js - a second, independent VMC receiver (the `osc` npm package) for
// tests/interop/run: every message's address and type tags against the VMC table of
// glovepup(1), the bone names against the documented mapping of the replay's joints, and
// the bundles' time tags "immediately" or monotonic.  Prints "port N" once it listens,
// then, after the stream has been quiet for a second, "ok - ..." / "not ok - ..." lines.
//
// It is also a reference receiver: it rebuilds the avatar as the Unity receiver does
// (the root's transform from /VMC/Ext/Root/Pos, then each bone's local position and
// rotation down Unity's humanoid hierarchy, a missing optional bone such as Chest skipped
// to its nearest present ancestor), and every bone must land where `replay --headless
// --joints all` has that joint (FRAMES.jsonl), within 1 mm.
//
//   node osc_vmc.js MANPAGE JOINTS.json FRAMES bundle|nobundle [FRAMES.jsonl]
"use strict";
const fs = require("fs");
const osc = require("osc");

const [manPath, jointsPath, framesArg, mode, jsonlPath] = process.argv.slice(2);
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
const ourName = {};
for (const j of joints) ourName[unityName(j)] = j;

// --- the reference receiver --------------------------------------------------------------
// Unity's humanoid parents, each with the optional bones it may skip, nearest first.
const unityParent = { Spine: ["Hips"], Chest: ["Spine"], UpperChest: ["Chest"],
    Neck: ["UpperChest", "Chest", "Spine"], Head: ["Neck"] };
for (const side of ["Left", "Right"]) {
    unityParent[side + "Shoulder"] = ["UpperChest", "Chest", "Spine"];
    unityParent[side + "UpperArm"] = [side + "Shoulder", "UpperChest", "Chest", "Spine"];
    unityParent[side + "LowerArm"] = [side + "UpperArm"];
    unityParent[side + "Hand"] = [side + "LowerArm"];
    unityParent[side + "UpperLeg"] = ["Hips"];
    unityParent[side + "LowerLeg"] = [side + "UpperLeg"];
    unityParent[side + "Foot"] = [side + "LowerLeg"];
    unityParent[side + "Toes"] = [side + "Foot"];
    for (const f of ["Thumb", "Index", "Middle", "Ring", "Little"]) {
        unityParent[side + f + "Proximal"] = [side + "Hand"];
        unityParent[side + f + "Intermediate"] = [side + f + "Proximal"];
        unityParent[side + f + "Distal"] = [side + f + "Intermediate"];
    }
}
// Quaternions as [x, y, z, w], as VMC sends them.
function qmul(a, b) {
    return [a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
            a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
            a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
            a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2]];
}
function qrot(q, v) {
    const r = qmul(qmul(q, [v[0], v[1], v[2], 0]), [-q[0], -q[1], -q[2], q[3]]);
    return [r[0], r[1], r[2]];
}
// frame time -> joints, keyed to 0.1 ms: the JSON's times have 6 decimals, T is a float32
const expected = new Map();
const tkey = t => Math.round(t * 1e4);
if (jsonlPath) {
    for (const line of fs.readFileSync(jsonlPath, "utf8").split("\n")) {
        if (!line) continue;
        const f = JSON.parse(line);
        expected.set(tkey(f.t), f.joints);
    }
}
let posed = 0, unmatched = 0, worst = 0, worstAt = "";
function pose(msgs) { // one frame's messages: T, Root/Pos and every Bone/Pos
    let t = null, root = null;
    const local = {};
    for (const m of msgs) {
        const v = m.args.map(a => a.value);
        if (m.address === "/VMC/Ext/T") t = v[0];
        else if (m.address === "/VMC/Ext/Root/Pos") root = v;
        else if (m.address === "/VMC/Ext/Bone/Pos") local[v[0]] = v;
    }
    if (t === null || root === null || !expected.size) return;
    const want = expected.get(tkey(t));
    if (!want) { unmatched++; return; }
    const world = {};
    function place(name) {
        if (world[name] || !local[name]) return world[name];
        const l = local[name];
        let parent = null;
        if (name === "Hips") {
            parent = { p: root.slice(1, 4), q: root.slice(4, 8) };
        } else {
            for (const cand of unityParent[name] || []) {
                parent = place(cand);
                if (parent) break;
            }
            if (!parent) return undefined;
        }
        const d = qrot(parent.q, l.slice(1, 4));
        world[name] = { p: [parent.p[0] + d[0], parent.p[1] + d[1], parent.p[2] + d[2]],
            q: qmul(parent.q, l.slice(4, 8)) };
        return world[name];
    }
    for (const name of Object.keys(local)) {
        const w = place(name), j = want[ourName[name]];
        if (!w || !j) { fault("bone " + name + " cannot be placed"); continue; }
        const e = Math.hypot(w.p[0] - j[0], w.p[1] - j[1], w.p[2] - j[2]);
        if (e > worst) { worst = e; worstAt = name + " at t=" + t.toFixed(3); }
    }
    posed++;
}
let frameMsgs = [];

const bad = [];          // first few faults, for the report
let messages = 0, nbundles = 0, badBundles = 0, immediate = 0, lastTag = null, tagFault = "";
let lastT = -Infinity, tFault = "";
const seenBones = new Set();
function fault(s) { if (bad.length < 5 && !bad.includes(s)) bad.push(s); }

function checkMessage(msg) {
    messages++;
    // unbundled, a frame runs from one /VMC/Ext/OK to the next
    if (mode !== "bundle") {
        if (msg.address === "/VMC/Ext/OK") { pose(frameMsgs); frameMsgs = []; }
        frameMsgs.push(msg);
    }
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
    if (jsonlPath) {
        pose(frameMsgs);
        report(posed >= 0.9 * frames && worst <= 1e-3,
            `a receiver applying Root/Pos, then the bones' local transforms, puts every bone ` +
            `where replay --headless has it: ${posed} frames, worst ${(worst * 1000).toFixed(3)} mm` +
            (worstAt ? " (" + worstAt + ")" : "") + (unmatched ? `, ${unmatched} frames unmatched` : ""));
    }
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
    pose(bundle.packets);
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
