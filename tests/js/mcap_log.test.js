// The MCAP flight log, read with the independent reader (@mcap/core): every
// channel and message present and decodable, log times monotonic, the index
// consistent, both compressions, and a file cut mid-write (or a killed
// flight) still readable up to its last complete chunk.
"use strict";
const { test } = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const path = require("node:path");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const L = require("./lib");

/** Every record of a (possibly cut) file, in file order, with the chunk each message came from. */
function stream(buf) {
  const reader = new McapStreamReader({ includeChunks: true, decompressHandlers: L.decompressHandlers, validateCrcs: true });
  reader.append(buf);
  const messages = [];
  let chunk = -1;
  let rec;
  while ((rec = reader.nextRecord())) {
    if (rec.type === "Chunk") ++chunk;
    if (rec.type === "Message") messages.push({ ...rec, chunk });
  }
  return { messages, chunks: chunk + 1, done: reader.done() };
}

async function flown(compressionConfig) {
  const out = L.tmpdir("mcap");
  const run = L.startKestrel(compressionConfig, ["--pace", "0", "--out", out]);
  const { code } = await run.exit;
  assert.ok(code === 0 || code === 1, run.output());
  return fs.readFileSync(path.join(out, "flight.mcap"));
}

for (const [config, compression] of [["short_flight.yaml", "zstd"], ["short_flight_lz4.yaml", "lz4"]]) {
  test(`MCAP (${compression}): channels, messages, index, times`, async () => {
    const buf = await flown(config);
    const reader = await McapIndexedReader.Initialize({ readable: L.fileReadable(buf), decompressHandlers: L.decompressHandlers });
    const topics = Object.fromEntries([...reader.channelsById.values()].map((c) => [c.topic, reader.schemasById.get(c.schemaId).name]));
    assert.deepEqual(topics, L.CHANNELS);
    for (const c of reader.channelsById.values()) {
      assert.equal(c.messageEncoding, "json");
      assert.equal(reader.schemasById.get(c.schemaId).encoding, "jsonschema");
    }
    assert.ok(reader.chunkIndexes.length > 1, "several chunks");
    for (const ci of reader.chunkIndexes) assert.equal(ci.compression, compression);

    // Indexed read: every message, each decodes and matches its schema.
    const counts = new Map();
    const checked = new Set();
    let last = -1n;
    for await (const m of reader.readMessages()) {
      const ch = reader.channelsById.get(m.channelId);
      const msg = JSON.parse(new TextDecoder().decode(m.data));
      if (ch.topic.startsWith("/") && !checked.has(ch.topic) && reader.schemasById.get(ch.schemaId).name.startsWith("foxglove.")) {
        checked.add(ch.topic);
        assert.deepEqual(L.foxgloveProblems(reader.schemasById.get(ch.schemaId).name, msg), [], ch.topic);
      }
      assert.ok(m.logTime >= last, "indexed read in log-time order");
      last = m.logTime;
      counts.set(m.channelId, (counts.get(m.channelId) || 0) + 1);
    }
    for (const [id, c] of reader.channelsById) assert.ok(counts.get(id) > 0, `messages on ${c.topic}`);
    const stats = reader.statistics;
    assert.equal(BigInt([...counts.values()].reduce((a, b) => a + b, 0)), stats.messageCount);
    for (const [id, n] of stats.channelMessageCounts) assert.equal(BigInt(counts.get(id)), n);

    // Linear read: the same messages, log times never decreasing in file order.
    const s = stream(buf);
    assert.ok(s.done, "the complete file ends with its magic");
    assert.equal(BigInt(s.messages.length), stats.messageCount);
    for (let i = 1; i < s.messages.length; ++i) assert.ok(s.messages[i].logTime >= s.messages[i - 1].logTime, "monotonic log times");
  });
}

test("MCAP cut in the middle of a chunk: readable up to the last complete chunk", async () => {
  const buf = await flown("short_flight.yaml");
  const reader = await McapIndexedReader.Initialize({ readable: L.fileReadable(buf), decompressHandlers: L.decompressHandlers });
  const full = stream(buf);
  const k = Math.floor(reader.chunkIndexes.length / 2);
  const ci = reader.chunkIndexes[k];
  const cut = buf.subarray(0, Number(ci.chunkStartOffset + ci.chunkLength / 2n));
  const part = stream(cut);
  assert.equal(part.done, false, "the cut file is known to be incomplete");
  assert.equal(part.chunks, k, "every chunk before the cut");
  const expected = full.messages.filter((m) => m.chunk < k);
  assert.ok(expected.length > 0);
  assert.equal(part.messages.length, expected.length, "every message of the complete chunks");
  for (const m of part.messages) JSON.parse(new TextDecoder().decode(m.data));
});

test("MCAP of a killed flight: readable up to the last chunk written", async () => {
  const out = L.tmpdir("killed");
  const run = L.startKestrel("short_flight.yaml", ["--pace", "2", "--out", out]);
  const file = path.join(out, "flight.mcap");
  // Kill it mid-flight, once a few chunks are on disk.
  await L.waitFor(() => fs.existsSync(file) && fs.statSync(file).size > 400000, "some chunks on disk");
  run.proc.kill("SIGKILL");
  await run.exit;
  const part = stream(fs.readFileSync(file));
  assert.equal(part.done, false, "no footer: the flight was killed");
  assert.ok(part.chunks >= 1 && part.messages.length > 0, "complete chunks survive");
  const topics = new Set(part.messages.map((m) => m.channelId));
  assert.ok(topics.size > 3, "several channels in what survived");
});
