// Shared helpers for the operator-console and MCAP tests: start `kestrel run`,
// connect the independent Foxglove client, check messages against Foxglove's
// published JSON schemas (@foxglove/schemas), read MCAP with @mcap/core.
"use strict";
const { spawn } = require("node:child_process");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
if (!fs.existsSync(path.join(__dirname, "node_modules")))
  throw new Error("tests/js/node_modules is missing: run `npm ci` in tests/js (tools/setup.sh does)");
const WebSocket = require("ws");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const foxgloveSchemas = require("@foxglove/schemas/jsonschema");
const fzstd = require("fzstd");
const lz4 = require("lz4js");

const KESTREL = process.env.KESTREL;
if (!KESTREL || !fs.existsSync(KESTREL)) throw new Error("set KESTREL to the kestrel binary (CTest does)");
const CONFIGS = path.join(__dirname, "configs");

// What Kestrel must advertise: topic -> schema name (docs/operator-console.md).
const CHANNELS = {
  "/scan": "foxglove.PointCloud",
  "/map/obstacles": "foxglove.PointCloud",
  "/planned_path": "foxglove.SceneUpdate",
  "/flown_path": "foxglove.PosesInFrame",
  "/waypoint": "foxglove.PoseInFrame",
  "/pose": "foxglove.PoseInFrame",
  "/tf": "foxglove.FrameTransform",
  "/estimator": "kestrel.EstimatorState",
  "/mission": "kestrel.MissionStatus",
  "/log": "foxglove.Log",
  "/geofence": "foxglove.SceneUpdate",
};

// Recordings are large: removed when the test process ends (KESTREL_KEEP_TMP=1 keeps them).
const made = [];
process.on("exit", () => {
  if (!process.env.KESTREL_KEEP_TMP) for (const d of made) fs.rmSync(d, { recursive: true, force: true });
});
function tmpdir(name) {
  const d = fs.mkdtempSync(path.join(os.tmpdir(), `kestrel-js-${name}-`));
  made.push(d);
  return d;
}

/** Starts `kestrel run CONFIG ...args`; resolves `port` once the live console listens (if --live). */
function startKestrel(config, args) {
  const proc = spawn(KESTREL, ["run", path.join(CONFIGS, config), "--quiet", "--no-report", ...args], {
    stdio: ["ignore", "pipe", "pipe"],
  });
  let stderr = "";
  let stdout = "";
  let onPort;
  const port = new Promise((resolve) => (onPort = resolve));
  proc.stderr.on("data", (d) => {
    stderr += d;
    const m = /live console on ws:\/\/127\.0\.0\.1:(\d+)/.exec(stderr);
    if (m) onPort(Number(m[1]));
  });
  proc.stdout.on("data", (d) => (stdout += d));
  const exit = new Promise((resolve) => proc.on("exit", (code, signal) => resolve({ code, signal })));
  return { proc, port, exit, output: () => stdout + stderr };
}

function connect(port) {
  const ws = new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  return { ws, client: new FoxgloveClient({ ws }) };
}

/** Polls `cond` until it returns a truthy value; the limit only stops a hung test. */
async function waitFor(cond, what, limitMs = 120000) {
  const t0 = Date.now();
  for (;;) {
    const v = cond();
    if (v) return v;
    if (Date.now() - t0 > limitMs) throw new Error(`gave up waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 50));
  }
}

const decoder = new TextDecoder();
function decodeJson(bytes) {
  return JSON.parse(decoder.decode(bytes));
}

/**
 * Checks a decoded message against a JSON schema: required fields present,
 * no field the schema does not know, types and enum values right. Returns
 * a list of problems ("" path = the message).
 */
function schemaProblems(value, schema, where = "") {
  const out = [];
  const type = schema.type;
  if (schema.oneOf && schema.oneOf.every((o) => "const" in o)) {
    if (!schema.oneOf.some((o) => o.const === value)) out.push(`${where}: ${value} is not one of the enum values`);
    return out;
  }
  if (type === "object") {
    if (typeof value !== "object" || value === null || Array.isArray(value)) return [`${where}: expected an object`];
    for (const k of schema.required || []) if (!(k in value)) out.push(`${where}.${k}: missing`);
    for (const [k, v] of Object.entries(value)) {
      const sub = schema.properties && schema.properties[k];
      if (!sub) out.push(`${where}.${k}: not in the schema`);
      else out.push(...schemaProblems(v, sub, `${where}.${k}`));
    }
  } else if (type === "array") {
    if (!Array.isArray(value)) return [`${where}: expected an array`];
    value.forEach((v, i) => out.push(...schemaProblems(v, schema.items || {}, `${where}[${i}]`)));
  } else if (type === "number" && typeof value !== "number") out.push(`${where}: expected a number, got ${value}`);
  else if (type === "integer" && !Number.isInteger(value)) out.push(`${where}: expected an integer, got ${value}`);
  else if (type === "string" && typeof value !== "string") out.push(`${where}: expected a string`);
  else if (type === "boolean" && typeof value !== "boolean") out.push(`${where}: expected a boolean`);
  return out;
}

/** Problems of a message against Foxglove's own schema for `schemaName` (foxglove.* only). */
function foxgloveProblems(schemaName, msg) {
  const official = foxgloveSchemas[schemaName.replace(/^foxglove\./, "")];
  if (!official) throw new Error(`no official schema ${schemaName}`);
  return schemaProblems(msg, official);
}

/** The points of a foxglove.PointCloud, as arrays of its FLOAT32 fields. */
function pointCloudPoints(msg) {
  const data = Buffer.from(msg.data, "base64");
  if (data.length % msg.point_stride !== 0) throw new Error("PointCloud data is not a whole number of points");
  const view = new DataView(data.buffer, data.byteOffset, data.byteLength);
  const pts = [];
  for (let o = 0; o < data.length; o += msg.point_stride)
    pts.push(msg.fields.map((f) => (f.type === 7 ? view.getFloat32(o + f.offset, true) : NaN)));
  return pts;
}

const decompressHandlers = {
  zstd: (buf) => fzstd.decompress(buf),
  lz4: (buf, size) => Uint8Array.from(lz4.decompress(buf, Number(size))),
};

function fileReadable(buf) {
  return {
    size: async () => BigInt(buf.length),
    read: async (offset, length) => buf.subarray(Number(offset), Number(offset + length)),
  };
}

module.exports = {
  CHANNELS, tmpdir, startKestrel, connect, waitFor, decodeJson, foxgloveProblems, schemaProblems,
  pointCloudPoints, decompressHandlers, fileReadable,
};
