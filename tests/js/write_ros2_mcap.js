// Writes a ROS 2 recording as rosbag2 does: an MCAP file (with @mcap/core's
// own writer) whose channels carry CDR-encoded sensor_msgs/msg/PointCloud2
// and sensor_msgs/msg/Imu. The messages come from a JSON file that a C++
// test wrote (tools/recordings/test): the scene is made there, the encoding
// here, independently of Kestrel's reader.
//   node write_ros2_mcap.js MESSAGES.json OUT.mcap [none|lz4|bz2]
// (bz2: chunks labelled with a compression Kestrel's reader lacks, their
// records left as they are, for the test of its error).
"use strict";
const fs = require("node:fs");
const { McapWriter } = require("@mcap/core");
const lz4 = require("lz4js");

/** XCDR1 little-endian: a 4-byte encapsulation header, then each primitive aligned to its size. */
class CdrWriter {
  constructor() {
    this.bytes = [0x00, 0x01, 0x00, 0x00];
  }
  align(n) {
    while ((this.bytes.length - 4) % n !== 0) this.bytes.push(0);
  }
  raw(view, n) {
    this.align(n);
    for (let i = 0; i < n; ++i) this.bytes.push(view.getUint8(i));
  }
  u8(v) {
    this.bytes.push(v & 0xff);
  }
  i32(v) {
    const d = new DataView(new ArrayBuffer(4));
    d.setInt32(0, v, true);
    this.raw(d, 4);
  }
  u32(v) {
    const d = new DataView(new ArrayBuffer(4));
    d.setUint32(0, v, true);
    this.raw(d, 4);
  }
  f64(v) {
    const d = new DataView(new ArrayBuffer(8));
    d.setFloat64(0, v, true);
    this.raw(d, 8);
  }
  string(s) {
    const b = Buffer.from(s, "utf8");
    this.u32(b.length + 1);  // the length counts the closing NUL
    for (const c of b) this.bytes.push(c);
    this.bytes.push(0);
  }
  octets(buf) {
    this.u32(buf.length);
    for (const c of buf) this.bytes.push(c);
  }
  done() {
    return Uint8Array.from(this.bytes);
  }
}

function header(w, m) {
  w.i32(m.sec);
  w.u32(m.nsec);
  w.string(m.frame_id);
}

function pointCloud2(m) {
  const w = new CdrWriter();
  header(w, m);
  w.u32(m.height);
  w.u32(m.width);
  w.u32(m.fields.length);
  for (const f of m.fields) {
    w.string(f.name);
    w.u32(f.offset);
    w.u8(f.datatype);
    w.u32(f.count);
  }
  w.u8(m.is_bigendian ? 1 : 0);
  w.u32(m.point_step);
  w.u32(m.row_step);
  w.octets(Buffer.from(m.data, "base64"));
  w.u8(m.is_dense ? 1 : 0);
  return w.done();
}

function imu(m) {
  const w = new CdrWriter();
  header(w, m);
  for (const v of m.orientation) w.f64(v);  // x y z w
  for (const v of m.orientation_covariance) w.f64(v);
  for (const v of m.angular_velocity) w.f64(v);
  for (let i = 0; i < 9; ++i) w.f64(0);
  for (const v of m.linear_acceleration) w.f64(v);
  for (let i = 0; i < 9; ++i) w.f64(0);
  return w.done();
}

// The .msg definitions rosbag2 stores as a ros2msg schema (dependencies after '=' lines).
const HEADER_MSG = "builtin_interfaces/Time stamp\nstring frame_id\n";
const TIME_MSG = "int32 sec\nuint32 nanosec\n";
const SEP = "=".repeat(80) + "\n";
const SCHEMAS = {
  "sensor_msgs/msg/PointCloud2":
    "std_msgs/Header header\nuint32 height\nuint32 width\nPointField[] fields\nbool is_bigendian\n" +
    "uint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n" +
    SEP + "MSG: std_msgs/Header\n" + HEADER_MSG + SEP + "MSG: builtin_interfaces/Time\n" + TIME_MSG +
    SEP + "MSG: sensor_msgs/PointField\nstring name\nuint32 offset\nuint8 datatype\nuint32 count\n",
  "sensor_msgs/msg/Imu":
    "std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n" +
    "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n" +
    "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n" +
    SEP + "MSG: std_msgs/Header\n" + HEADER_MSG + SEP + "MSG: builtin_interfaces/Time\n" + TIME_MSG +
    SEP + "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n" +
    SEP + "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n",
};

async function main() {
  const [input, output, compression = "none"] = process.argv.slice(2);
  if (!input || !output) throw new Error("usage: node write_ros2_mcap.js MESSAGES.json OUT.mcap [none|lz4|bz2]");
  const spec = JSON.parse(fs.readFileSync(input, "utf8"));
  const fd = fs.openSync(output, "w");
  let position = 0n;
  const writable = {
    position: () => position,
    write: async (data) => {
      fs.writeSync(fd, data);
      position += BigInt(data.byteLength);
    },
  };
  const options = { writable, chunkSize: 256 * 1024 };
  if (compression === "lz4") options.compressChunk = (data) => ({ compression: "lz4", compressedData: lz4.compress(data) });
  else if (compression === "bz2") options.compressChunk = (data) => ({ compression: "bz2", compressedData: data });
  else if (compression !== "none") throw new Error(`compression '${compression}': this writer has none, lz4 and bz2`);
  const writer = new McapWriter(options);
  await writer.start({ profile: "ros2", library: "kestrel tests/js write_ros2_mcap.js" });
  const channels = {};
  for (const [topic, type] of Object.entries(spec.topics)) {
    const schemaId = await writer.registerSchema({
      name: type, encoding: "ros2msg", data: new TextEncoder().encode(SCHEMAS[type] ?? ""),
    });
    channels[topic] = await writer.registerChannel({
      topic, schemaId, messageEncoding: "cdr", metadata: new Map([["offered_qos_profiles", ""]]),
    });
  }
  let sequence = 0;
  for (const m of spec.messages) {
    const data = m.kind === "cloud" ? pointCloud2(m) : imu(m);
    const logTime = BigInt(m.log_ns);
    await writer.addMessage({ channelId: channels[m.topic], sequence: ++sequence, logTime, publishTime: logTime, data });
  }
  await writer.end();
  fs.closeSync(fd);
}

main().catch((e) => {
  console.error(`write_ros2_mcap: ${e.message}`);
  process.exit(1);
});
