// SPDX-License-Identifier: Apache-2.0
// hk-monitor as a Foxglove server, read by the protocol's own client (@foxglove/ws-protocol over
// the `ws` package) and decoded by an independent CDR/IDL decoder (@foxglove/omgidl-parser and
// @foxglove/omgidl-serialization, Foxglove's own): the channels of robot ROBOT advertised with
// their schemas, and the messages of each decoded. Writes what it decoded as JSON (the caller
// compares it with the monitor's records) once every channel has delivered `want` messages, or
// after `seconds`. A second connection sends what a hostile client would, and must get a status
// error for each while the first keeps receiving.
// With --stall it subscribes to every channel of ROBOT and then never reads again (its socket
// paused: a stalled client), until SECONDS have passed.
//   node foxglove_client_test.mjs WS_URL ROBOT RESULT.json [WANT] [SECONDS] [--stall]
import { createRequire } from "node:module";
import { writeFileSync } from "node:fs";

const require = createRequire(import.meta.url);
const modules = process.env.HK_NODE_MODULES;
const { FoxgloveClient } = require(modules + "/@foxglove/ws-protocol");
const WebSocket = require(modules + "/ws");
const { parseIDL } = require(modules + "/@foxglove/omgidl-parser");
const { MessageReader } = require(modules + "/@foxglove/omgidl-serialization");
const [url, robot, resultPath, wantText = "200", secondsText = "90", mode = ""] = process.argv.slice(2);
const stall = mode === "--stall";
const want = Number(wantText);

const result = { server_info: null, channels: {}, schema_errors: {}, decoded: {}, decode_errors: [],
                 statuses: [], hostile: {}, errors: [] };
const readers = new Map();  // subscription id -> { topic, read }
const counts = {};
const toPlain = (v) => (typeof v === "bigint" ? Number(v)
  : ArrayBuffer.isView(v) ? Array.from(v)
  : Array.isArray(v) ? v.map(toPlain)
  : v && typeof v === "object" ? Object.fromEntries(Object.entries(v).map(([k, x]) => [k, toPlain(x)]))
  : v);

const socket = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws: socket });
let done;
const finished = new Promise((resolve) => { done = resolve; });
const timer = setTimeout(() => { result.errors.push("timed out"); done(); }, Number(secondsText) * 1000);
client.on("error", (e) => result.errors.push(String(e)));
client.on("serverInfo", (info) => { result.server_info = info; });
client.on("status", (s) => result.statuses.push(s));
client.on("advertise", (channels) => {
  for (const c of channels) {
    if (!c.topic.startsWith("/" + robot + "/")) continue;
    const topic = c.topic.slice(robot.length + 2);
    result.channels[topic] = { id: c.id, encoding: c.encoding, schemaName: c.schemaName,
                               schemaEncoding: c.schemaEncoding, schema_chars: c.schema.length };
    let read;
    try {
      if (c.encoding === "cdr") {
        const reader = new MessageReader(c.schemaName, parseIDL(c.schema));
        read = (bytes) => reader.readMessage(bytes);
      } else {
        JSON.parse(c.schema);
        const decoder = new TextDecoder();
        read = (bytes) => JSON.parse(decoder.decode(bytes));
      }
    } catch (e) {
      result.schema_errors[topic] = String(e);
      continue;
    }
    counts[topic] = 0;
    result.decoded[topic] = [];
    readers.set(client.subscribe(c.id), { topic, read });
  }
  if (stall && Object.keys(result.channels).length >= 8) socket._socket.pause();  // reads no more
});
client.on("message", ({ subscriptionId, data }) => {
  const r = readers.get(subscriptionId);
  if (!r) { result.errors.push("a message of no subscription " + subscriptionId); return; }
  try {
    const message = r.read(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
    if (result.decoded[r.topic].length < want) result.decoded[r.topic].push(toPlain(message));
    counts[r.topic] += 1;
  } catch (e) {
    if (result.decode_errors.length < 10) result.decode_errors.push(r.topic + ": " + String(e));
  }
  const topics = Object.keys(counts);
  // Answers come only with parameter requests; health and reports once a second.
  if (topics.length >= 8 && topics.every((t) => t === "hk/param_status" || counts[t] >= want ||
      (t === "hk/health" || t === "hk/monitor_report") && counts[t] >= 2)) {
    done();
  }
});

// The hostile client: each request must get a status error; none may close the first client.
async function hostile() {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const statuses = [];
  ws.on("message", (data, binary) => {
    if (binary) return;
    const m = JSON.parse(data.toString());
    if (m.op === "status") statuses.push(m);
  });
  await new Promise((resolve, reject) => { ws.on("open", resolve); ws.on("error", reject); });
  const requests = {
    not_json: "{op: subscribe",
    no_op: JSON.stringify({ subscriptions: [] }),
    unknown_op: JSON.stringify({ op: "rm -rf /" }),
    set_parameters: JSON.stringify({ op: "setParameters", parameters: [{ name: "eps_c", value: 9 }] }),
    client_advertise: JSON.stringify({ op: "advertise", channels: [{ id: 1, topic: "hk/motors",
                                                                      encoding: "cdr", schemaName: "hk::MotorFrame" }] }),
    no_channel: JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: 99999 }] }),
    negative_id: JSON.stringify({ op: "subscribe", subscriptions: [{ id: -1, channelId: 1 }] }),
    huge_id: JSON.stringify({ op: "subscribe", subscriptions: [{ id: 2 ** 40, channelId: 1 }] }),
    twice: JSON.stringify({ op: "subscribe", subscriptions: [{ id: 5, channelId: 1 }, { id: 5, channelId: 2 }] }),
    unsubscribe_none: JSON.stringify({ op: "unsubscribe", subscriptionIds: [77] }),
    binary: Buffer.from([0x01, 1, 0, 0, 0, 0xde, 0xad]),
  };
  for (const [name, request] of Object.entries(requests)) {
    const before = statuses.length;
    ws.send(request);
    const until = Date.now() + 3000;
    while (statuses.length === before && Date.now() < until) await new Promise((r) => setTimeout(r, 20));
    result.hostile[name] = statuses.length > before && statuses[before].level === 2
      ? statuses[before].message : null;
  }
  // A subscription to a channel already subscribed is refused; the first one keeps its messages.
  ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 10, channelId: 1 }] }));
  ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 11, channelId: 1 }] }));
  let got = 0;
  ws.on("message", (data, binary) => { if (binary && data.readUInt32LE(1) === 10) got += 1; });
  await new Promise((r) => setTimeout(r, 1500));
  result.hostile.second_subscription_of_a_channel = statuses.length > 0 &&
    /subscribed already/.test(statuses[statuses.length - 1].message) ? statuses[statuses.length - 1].message : null;
  result.hostile.first_subscription_messages = got;
  result.hostile.open_after = ws.readyState === WebSocket.OPEN;
  ws.close();
}

// Once the robot's channels are there (its first frames), the hostile client has its turn.
const waitChannels = async () => {
  const until = Date.now() + 60000;
  while (Object.keys(result.channels).length < 8 && Date.now() < until) await new Promise((r) => setTimeout(r, 50));
};
await waitChannels();
if (!stall) {
  try { await hostile(); } catch (e) { result.errors.push("hostile client: " + String(e)); }
}
await finished;
clearTimeout(timer);
result.counts = counts;
writeFileSync(resultPath, JSON.stringify(result));
client.close();
process.exit(0);
