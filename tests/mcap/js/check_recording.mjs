// The independent check of a hexapod_record file: the MCAP project's own indexed reader
// (@mcap/core, zstd from @mcap/support) reads it through its summary and chunk indexes, every
// message is decoded with the ros2idl schema of its channel (@foxglove/ros2idl-parser and
// @foxglove/rosmsg2-serialization) with nothing left over, and the messages per topic are the
// ones the recorder's --summary says it wrote.
//
//   node check_recording.mjs INSTALL_DIR FILE.mcap SUMMARY.json
import { readFileSync } from "node:fs";
import { open } from "node:fs/promises";
import assert from "node:assert/strict";

import { fail, installPinned } from "./install.mjs";

if (process.argv.length !== 5) fail("usage: node check_recording.mjs INSTALL_DIR FILE.mcap SUMMARY.json");
const [installDir, file, summaryFile] = process.argv.slice(2);
const require = installPinned(installDir);
const { McapIndexedReader } = require("@mcap/core");
const { loadDecompressHandlers } = require("@mcap/support");
const { FileHandleReadable } = require("@mcap/nodejs");
const { parseRos2idl } = require("@foxglove/ros2idl-parser");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");

const summary = JSON.parse(readFileSync(summaryFile, "utf8"));
const handle = await open(file, "r");
const reader = await McapIndexedReader.Initialize({
  readable: new FileHandleReadable(handle),
  decompressHandlers: await loadDecompressHandlers(),
});
assert.equal(reader.header.profile, "ros2");

// One decoder per channel: the root type first, then what it includes.
const decoders = new Map();
for (const [id, channel] of reader.channelsById) {
  const schema = reader.schemasById.get(channel.schemaId);
  assert.ok(schema, `${channel.topic}: no schema`);
  assert.equal(schema.encoding, "ros2idl", `${channel.topic}: schema encoding`);
  assert.equal(channel.messageEncoding, "cdr", `${channel.topic}: message encoding`);
  const definitions = parseRos2idl(new TextDecoder().decode(schema.data));
  const rootName = schema.name.replace(/\//g, "::");
  const root = definitions.find((d) => d.name === rootName || d.name === schema.name);
  assert.ok(root, `${channel.topic}: ${schema.name} is not among the schema's definitions`);
  const ordered = [root, ...definitions.filter((d) => d !== root)];
  decoders.set(id, { topic: channel.topic, type: schema.name, reader: new MessageReader(ordered) });
}

const counts = {};
for await (const message of reader.readMessages()) {
  const d = decoders.get(message.channelId);
  assert.ok(d, `message on unknown channel ${message.channelId}`);
  let decoded;
  try {
    decoded = d.reader.readMessage(message.data);
  } catch (e) {
    fail(`${d.topic} #${message.sequence}: does not decode as ${d.type}: ${e.message}`);
  }
  assert.ok(decoded && typeof decoded === "object", `${d.topic}: decoded to nothing`);
  if (d.type === "sensor_msgs/msg/JointState") assert.equal(decoded.name.length, 18, `${d.topic}: 18 joints`);
  counts[d.topic] = (counts[d.topic] ?? 0) + 1;
}
await handle.close();

let total = 0;
for (const t of summary.topics) {
  assert.equal(counts[t.topic] ?? 0, t.written, `${t.topic}: the file holds ${counts[t.topic] ?? 0}, the recorder wrote ${t.written}`);
  total += t.written;
}
assert.equal(Number(reader.statistics?.messageCount ?? -1n), total, "statistics message count");
console.log(`recording OK: ${total} messages on ${Object.keys(counts).length} topics decoded (${JSON.stringify(counts)})`);
