// Eleven ordinary messages to curtain, each sent with one npm OSC library's plain call, as
// its README shows it: numbers are JavaScript numbers and the library picks their type tags
// (node-osc and osc-js send a whole number as 'i', osc.js and osc-min every number as 'f').
// Usage: node plain_calls.mjs osc|node-osc|osc-js|osc-min PORT
// Driven by tests/e2e/osc_clients_test.cpp (NpmClients), which checks what curtain made of them.
import dgram from "node:dgram";
import { createRequire } from "node:module";

const require = createRequire(import.meta.url);
const [library, portText] = process.argv.slice(2);
const port = Number(portText);

// [address, args] for a message; {bundle: [...]} for a bundle of messages.
const tuioFrame = {
  bundle: [
    ["/tuio/2Dcur", ["alive", 1, 2]],
    ["/tuio/2Dcur", ["set", 1, 0.5, 0.5, 0, 0, 0]],  // zero velocities: whole numbers
    ["/tuio/2Dcur", ["set", 2, 0.25, 0.5, 0, 0, 0]],
    ["/tuio/2Dcur", ["fseq", 1]],
  ],
};
const messages = [
  ["/curtain/pointer", ["edge", 0, 0.5, 1]],  // x = 0: the image's edge, action 1 (down)
  ["/curtain/pointer", ["middle", 0.5, 0.5]],
  ["/curtain/pointer", ["corner", 1, 1, 2]],
  ["/curtain/gravity", [0]],
  ["/curtain/set", ["sim.iterations", 5]],
  ["/curtain/reset", []],
  ["/righthand_pos_screen", [320, 240, 1500]],                  // Synapse, depth in whole mm
  ["/bodies/1/joints/HandRight", [0.1, 0.2, 2, "Tracked"]],  // KinectV2-OSC, depth 2 m
  ["/joint", ["r_hand", 1, 0.5, 0.5, 1]],                      // OSCeleton, user 1
  tuioFrame,
  // Last: its log line tells the test that everything before it was read.
  ["/curtain/set", ["pointer.force_scale", 0.75]],
];

// osc.js and osc-js send without a callback, and a socket closed at once drops what it had
// not yet handed to the kernel: these two close a moment later.
const lingerThen = (close) => new Promise((done) => setTimeout(() => { close(); done(); }, 100));

// Each library's plain calls: send(packet) for a message or a bundle, then close().
async function client() {
  if (library === "osc") {
    const osc = require("osc");
    const udp = new osc.UDPPort({ localAddress: "127.0.0.1", localPort: 0, remoteAddress: "127.0.0.1", remotePort: port });
    await new Promise((ready, fail) => { udp.on("ready", ready); udp.on("error", fail); udp.open(); });
    const packet = (m) => m.bundle ? { timeTag: osc.timeTag(0), packets: m.bundle.map(packet) } : { address: m[0], args: m[1] };
    return { send: (m) => udp.send(packet(m)), close: () => lingerThen(() => udp.close()) };
  }
  if (library === "node-osc") {
    const { Client, Bundle } = await import("node-osc");
    const c = new Client("127.0.0.1", port);
    const send = (m) => m.bundle ? c.send(new Bundle(...m.bundle.map(([a, args]) => [a, ...args]))) : c.send(m[0], ...m[1]);
    return { send, close: () => c.close() };
  }
  if (library === "osc-js") {
    const OSC = require("osc-js");
    const osc = new OSC({ plugin: new OSC.DatagramPlugin({ send: { host: "127.0.0.1", port } }) });
    await new Promise((ready) => { osc.on("open", ready); osc.open({ host: "127.0.0.1", port: 0 }); });
    const packet = (m) => m.bundle ? new OSC.Bundle(m.bundle.map(packet)) : new OSC.Message(m[0], ...m[1]);
    return { send: (m) => osc.send(packet(m)), close: () => lingerThen(() => osc.close()) };
  }
  if (library === "osc-min") {
    const osc = await import("osc-min");
    const socket = dgram.createSocket("udp4");
    const packet = (m) => m.bundle ? { oscType: "bundle", timetag: [0, 1], elements: m.bundle.map(packet) } : { address: m[0], args: m[1] };
    const send = (m) => new Promise((done, fail) => {
      const bytes = osc.toBuffer(packet(m));
      socket.send(bytes, 0, bytes.byteLength, port, "127.0.0.1", (e) => (e ? fail(e) : done()));
    });
    return { send, close: () => socket.close() };
  }
  throw new Error(`unknown library ${library}: osc, node-osc, osc-js or osc-min`);
}

const c = await client();
// One at a time, in order: curtain reads one socket in order, and each call may be async.
for (const m of messages) await c.send(m);
await c.close();
