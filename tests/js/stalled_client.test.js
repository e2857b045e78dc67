// A client that stops reading must not change the flight: the same seed
// flown with a stalled Foxglove client attached records exactly the flight
// flown without one, control step for control step (flight.jsonl holds every
// command, state and waypoint with its simulated time).
"use strict";
const { test } = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const path = require("node:path");
const L = require("./lib");

test("a stalled client changes nothing in the flight", async () => {
  const plain = L.tmpdir("plain");
  const a = L.startKestrel("short_flight.yaml", ["--pace", "0", "--out", plain]);
  const ra = await a.exit;
  assert.ok(ra.code === 0 || ra.code === 1, a.output());

  const live = L.tmpdir("stalled");
  // Paced, so that the flight is still going while the client is stalled.
  const b = L.startKestrel("short_flight.yaml", ["--live", "0", "--pace", "2", "--out", live]);
  try {
    const port = await b.port;
    const { ws, client } = L.connect(port);
    const channels = await new Promise((resolve) => client.on("advertise", resolve));
    for (const c of channels) client.subscribe(c.id);
    let received = 0;
    client.on("message", () => ++received);
    await L.waitFor(() => received > 20, "the first messages");
    ws._socket.pause();  // stop reading: the server's socket to this client fills up
    const rb = await b.exit;
    assert.equal(rb.code, ra.code, b.output());
    // The server did fall behind this client (and said so), so the comparison below means something.
    assert.match(b.output(), /live console dropped [1-9]\d* messages for slow clients/);
  } finally {
    b.proc.kill("SIGKILL");
  }
  const read = (d, f) => fs.readFileSync(path.join(d, f));
  assert.ok(read(plain, "flight.jsonl").equals(read(live, "flight.jsonl")), "flight.jsonl identical");
  const sa = JSON.parse(read(plain, "summary.json")), sb = JSON.parse(read(live, "summary.json"));
  assert.equal(sb.mission_time_s, sa.mission_time_s);
  assert.deepEqual(sb.tasks, sa.tasks);
  // The log of the live run is the log of the plain one too: nothing was lost on the disk's side.
  assert.ok(read(plain, "flight.mcap").equals(read(live, "flight.mcap")), "flight.mcap identical");
});
