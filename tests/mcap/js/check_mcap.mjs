// An independent reader for files of hexapod::mcap::Writer: the MCAP project's own TypeScript
// readers (@mcap/core, zstd from @mcap/support) read what tests/mcap/mcap_write_sample writes,
// and Foxglove's ROS 2 libraries decode every message with the ros2msg schema of its channel.
//
//   node check_mcap.mjs INSTALL_DIR MCAP_WRITE_SAMPLE OUT_PREFIX
//
// INSTALL_DIR gets the packages of package-lock.json (npm ci). Without npm or the registry the
// check fails: it never passes on a reader it did not run.
import { spawnSync } from "node:child_process";
import { readFileSync } from "node:fs";
import { open } from "node:fs/promises";
import { crc32 } from "node:zlib";
import path from "node:path";
import assert from "node:assert/strict";

import { fail, installPinned } from "./install.mjs";

if (process.argv.length !== 5) fail("usage: node check_mcap.mjs INSTALL_DIR MCAP_WRITE_SAMPLE OUT_PREFIX");
const [installDir, writer, outPrefix] = process.argv.slice(2);
const require = installPinned(installDir);
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { loadDecompressHandlers } = require("@mcap/support");
const { FileHandleReadable } = require("@mcap/nodejs");
const { parse: parseMsg } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");
const packages = ["@mcap/core", "@mcap/support", "@mcap/nodejs"];
packages.push("@foxglove/rosmsg", "@foxglove/rosmsg2-serialization");
const versionOf = (name) => JSON.parse(readFileSync(path.join(installDir, "node_modules", name, "package.json"))).version;
console.log(`readers: ${packages.map((name) => `${name}@${versionOf(name)}`).join(" ")}`);

// --- What mcap_write_sample writes (tests/mcap/ros2_samples.hpp computes the same) -----------------
const jointNames = ["FR1", "FL1", "FR2", "FL2", "FR3", "FL3"].flatMap((leg) =>
  ["coxa", "femur", "tibia"].map((joint) => `${leg}_${joint}`),
);
const stampOf = (t) => ({ sec: Number(t / 1000000000n), nanosec: Number(t % 1000000000n) });

function expected(topic, seq, logTime) {
  const stamp = stampOf(logTime);
  if (topic === "/joint_states") {
    return {
      header: { stamp, frame_id: "base_link" },
      name: jointNames,
      position: jointNames.map((_, i) => (seq % 1000) * 0.25 + i),
      velocity: seq % 3 === 0 ? jointNames.map(() => -0.5) : [],
      effort: [],
    };
  }
  if (topic === "/imu") {
    const s = seq % 4096;
    return {
      header: { stamp, frame_id: "imu_link" },
      orientation: { x: 0, y: 0, z: s * 0.125, w: 1 },
      orientation_covariance: [...Array(9).keys()].map((i) => i * 0.125),
      angular_velocity: { x: s, y: -s, z: 0.5 },
      angular_velocity_covariance: [...Array(9).keys()].map((i) => (i === 0 ? -1 : 0)),
      linear_acceleration: { x: 0, y: 0, z: 9.8125 },
      linear_acceleration_covariance: Array(9).fill(0),
    };
  }
  if (topic === "/hexapod/log") return { data: `log ${seq}: ${"x".repeat(seq % 50)} µ` };
  throw new Error(`unexpected topic ${topic}`);
}

// Typed arrays (float64[] decodes to Float64Array) compared as plain arrays.
function plain(v) {
  if (ArrayBuffer.isView(v)) return Array.from(v);
  if (Array.isArray(v)) return v.map(plain);
  if (v && typeof v === "object") return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, plain(x)]));
  return v;
}

// Decodes and checks messages of a file whose Schema and Channel records `schemas`/`channels` hold.
class Decoder {
  constructor(schemas, channels) {
    this.schemas = schemas;
    this.channels = channels;
    this.readers = new Map();
  }
  check(message, where) {
    const channel = this.channels.get(message.channelId);
    assert.ok(channel, `${where}: message on unknown channel ${message.channelId}`);
    let reader = this.readers.get(channel.id);
    if (!reader) {
      const schema = this.schemas.get(channel.schemaId);
      assert.equal(schema.encoding, "ros2msg");
      assert.equal(channel.messageEncoding, "cdr");
      reader = new MessageReader(parseMsg(new TextDecoder().decode(schema.data), { ros2: true }));
      this.readers.set(channel.id, reader);
    }
    const decoded = reader.readMessage(message.data);
    const what = `${where}: ${channel.topic} #${message.sequence}`;
    assert.equal(reader.lastReadHadTrailingBytes(), false, `${what}: payload longer than its schema`);
    assert.deepStrictEqual(plain(decoded), expected(channel.topic, message.sequence, message.logTime),
      `${what} decodes to other values`);
    return channel.topic;
  }
}

async function checkFile(compression) {
  const file = `${outPrefix}-${compression}.mcap`;
  const run = spawnSync(writer, [file, compression], { encoding: "utf8" });
  if (run.error || run.status !== 0) fail(`${writer} ${file} ${compression}: ${run.error ?? run.stderr}`);
  const wrote = JSON.parse(run.stdout);
  const bytes = readFileSync(file);
  assert.equal(bytes.length, wrote.bytes);
  const decompressHandlers = await loadDecompressHandlers();

  // 1. The stream reader: every record in file order, chunk CRCs checked.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  const schemas = new Map();
  const channels = new Map();
  const counts = {};
  const types = {};
  let decoder;
  for (let record; (record = stream.nextRecord()); ) {
    types[record.type] = (types[record.type] ?? 0) + 1;
    if (record.type === "Header") {
      assert.equal(record.profile, "ros2");
      assert.equal(record.library, "hexapod-dds");
    } else if (record.type === "Schema") {
      schemas.set(record.id, record);
    } else if (record.type === "Channel") {
      channels.set(record.id, record);
      assert.ok(record.metadata.get("offered_qos_profiles")?.includes("reliability"), "no offered_qos_profiles");
    } else if (record.type === "Message") {
      decoder ??= new Decoder(schemas, channels);
      const topic = decoder.check(record, "stream reader");
      assert.equal(record.sequence, counts[topic] ?? 0, `${topic}: messages out of order`);
      counts[topic] = (counts[topic] ?? 0) + 1;
    }
  }
  assert.ok(stream.done(), "the stream reader did not reach the footer");
  for (const [topic, { count }] of Object.entries(wrote.topics)) {
    assert.equal(counts[topic], count, `stream reader: ${topic}`);
  }
  assert.equal(types.Message, wrote.messages);
  assert.equal(types.Schema, 6); // in the data section and in the summary
  assert.equal(types.Channel, 6);
  assert.equal(types.ChunkIndex, wrote.chunks);
  assert.equal(types.DataEnd, 1);
  assert.equal(types.Statistics, 1);
  assert.equal(types.Footer, 1);

  // 2. The indexed reader: footer, summary (its CRC checked), chunk and message indexes.
  const handle = await open(file, "r");
  try {
    const readable = new FileHandleReadable(handle);
    const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    assert.equal(indexed.chunkIndexes.length, wrote.chunks);
    // data_section_crc, against node's own CRC-32 (zlib's): the bytes before the Data End record.
    const dataSection = bytes.subarray(0, Number(indexed.dataEndOffset));
    assert.equal(indexed.dataSectionCrc, crc32(dataSection), "data_section_crc");
    assert.equal(indexed.statistics.messageCount, BigInt(wrote.messages));
    assert.equal(indexed.statistics.chunkCount, wrote.chunks);
    assert.equal(indexed.statistics.messageStartTime, BigInt(wrote.start));
    for (const [id, channel] of indexed.channelsById) {
      const count = BigInt(wrote.topics[channel.topic].count);
      assert.equal(indexed.statistics.channelMessageCounts.get(id), count, channel.topic);
      assert.equal(indexed.schemasById.get(channel.schemaId).name, wrote.topics[channel.topic].schema);
    }
    let messageIndexes = 0;
    for (const ci of indexed.chunkIndexes) {
      assert.equal(ci.compression, compression === "zstd" ? "zstd" : "");
      messageIndexes += ci.messageIndexOffsets.size;
    }
    assert.equal(types.MessageIndex, messageIndexes, "Message Index records: in the file, in the chunk indexes");
    const indexedDecoder = new Decoder(indexed.schemasById, indexed.channelsById);
    const indexedCounts = {};
    let previous = 0n;
    for await (const message of indexed.readMessages()) {
      const topic = indexedDecoder.check(message, "indexed reader");
      indexedCounts[topic] = (indexedCounts[topic] ?? 0) + 1;
      assert.ok(message.logTime >= previous, "indexed reader: log times out of order");
      previous = message.logTime;
    }
    assert.deepStrictEqual(indexedCounts, counts);
    // One topic through the message indexes alone.
    let logs = 0;
    for await (const message of indexed.readMessages({ topics: ["/hexapod/log"] })) {
      assert.equal(indexedDecoder.check(message, "by topic"), "/hexapod/log");
      ++logs;
    }
    assert.equal(logs, wrote.topics["/hexapod/log"].count);
  } finally {
    await handle.close();
  }
  const summary = Object.entries(counts).map(([t, n]) => `${t} ${n}`).join(", ");
  console.log(`PASS ${file}: ${compression}, ${wrote.bytes} bytes, ${wrote.chunks} chunks, ${wrote.messages} messages` +
    ` (${summary}) read and decoded by the stream and the indexed reader`);
}

try {
  for (const compression of ["zstd", "none"]) await checkFile(compression);
} catch (e) {
  fail(e.stack ?? String(e));
}
