// Reads an `omnitraj export --format mcap` file with Foxglove's own readers, independent of
// omnitraj's hand-written container and libfastcdr: the container with @mcap/core (both the
// indexed reader, through the summary, and the stream reader, record by record, with every CRC
// checked), each schema with @foxglove/rosmsg (ros2msg) and each message with
// @foxglove/rosmsg2-serialization. Checks every topic, every count and every value against the
// reference values of tests/tools/export_reference (JSON) to 1e-9.
//
// usage: node read_mcap.mjs FILE.mcap REFERENCE.json [--start-time S] [--world-frame map]
//        [--body-frame base_link]
// Exits 0 when everything matches, 1 with the first mismatches listed otherwise (a corrupt or
// unreadable file included), 2 on bad use.
import { readFileSync } from "node:fs";
import { crc32 } from "@foxglove/crc";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

const TOL = 1e-9;
const MAX_REPORTED = 20;

function usage(message) {
  console.error(`read_mcap: ${message}`);
  console.error(
    "usage: node read_mcap.mjs FILE.mcap REFERENCE.json [--start-time S] " +
      "[--world-frame map] [--body-frame base_link]",
  );
  process.exit(2);
}

function parseArgs(argv) {
  const a = { startTime: 0, worldFrame: "map", bodyFrame: "base_link", files: [] };
  for (let i = 0; i < argv.length; ++i) {
    const v = argv[i];
    const next = () => {
      if (i + 1 >= argv.length) usage(`${v} needs a value`);
      return argv[++i];
    };
    if (v === "--start-time") a.startTime = Number(next());
    else if (v === "--world-frame") a.worldFrame = next();
    else if (v === "--body-frame") a.bodyFrame = next();
    else if (v.startsWith("--")) usage(`unknown option ${v}`);
    else a.files.push(v);
  }
  if (a.files.length !== 2) usage("needs FILE.mcap and REFERENCE.json");
  if (!Number.isFinite(a.startTime) || a.startTime < 0) usage("bad --start-time");
  return a;
}

class Checker {
  errors = [];
  fail(where, what) {
    this.errors.push(`${where}: ${what}`);
  }
  true(cond, where, what) {
    if (!cond) this.fail(where, what);
    return cond;
  }
  equal(got, want, where) {
    const same = typeof want === "object" ? JSON.stringify(got) === JSON.stringify(want) : got === want;
    return this.true(same, where, `got ${fmt(got)}, expected ${fmt(want)}`);
  }
  close(got, want, where) {
    if (!(typeof got === "number" && Math.abs(got - want) <= TOL * Math.max(1, Math.abs(want))))
      this.fail(where, `got ${got}, expected ${want} (difference ${(got - want).toPrecision(3)})`);
  }
  vector(got, want, where) {
    const g = Array.from(got);
    if (this.equal(g.length, want.length, `${where} length`))
      g.forEach((x, i) => this.close(x, want[i], `${where}[${i}]`));
  }
  // [w, x, y, z]; q and -q are the same attitude.
  quaternion(got, want, where) {
    const plus = Math.max(...got.map((g, i) => Math.abs(g - want[i])));
    const minus = Math.max(...got.map((g, i) => Math.abs(g + want[i])));
    if (!(Math.min(plus, minus) <= TOL)) this.fail(where, `got [${got}], expected [${want}] up to sign`);
  }
}

const fmt = (v) => (typeof v === "bigint" ? `${v}n` : JSON.stringify(v));
const xyz = (v) => [v.x, v.y, v.z];
const wxyz = (q) => [q.w, q.x, q.y, q.z];

// R(q) v for a unit quaternion q = [w, x, y, z] (body -> world).
function rotate([w, x, y, z], v) {
  const r = [
    [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
    [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
    [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
  ];
  return r.map((row) => row[0] * v[0] + row[1] * v[1] + row[2] * v[2]);
}

// start_time + t in integer nanoseconds, the two added exactly.
function nanoseconds(startTime, t = 0) {
  const whole = Math.floor(startTime);
  return BigInt(whole) * 1000000000n + BigInt(Math.round((startTime - whole) * 1e9)) +
    BigInt(Math.round(t * 1e9));
}

// To the nanosecond the writer rounds to (one either way for the rounding of t * 1e9).
function checkStamp(c, stamp, wantNs, where) {
  const ok = c.true(
    Number.isInteger(stamp?.sec) && Number.isInteger(stamp?.nanosec) && stamp.nanosec < 1e9,
    where, `is not a {sec, nanosec} time: ${fmt(stamp)}`);
  if (!ok) return;
  const got = BigInt(stamp.sec) * 1000000000n + BigInt(stamp.nanosec);
  const d = got - wantNs;
  if (d > 1n || d < -1n) c.fail(where, `stamp ${got} ns, expected ${wantNs} ns`);
}

const seconds = (d) => d.sec + d.nanosec * 1e-9;

// The messages as the indexed reader sees them (via the summary's chunk indexes, CRCs checked).
async function readIndexed(bytes) {
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  const messages = [];
  for await (const m of reader.readMessages({ validateCrcs: true })) messages.push(m);
  return { reader, messages };
}

// Every record in file order, as the stream reader sees them (chunk CRCs checked).
function readStream(bytes) {
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(bytes);
  const records = [];
  for (let r; (r = reader.nextRecord()); ) records.push(r);
  if (!reader.done()) throw new Error("the stream reader did not reach the end of the file");
  return records;
}

async function main() {
  const a = parseArgs(process.argv.slice(2));
  const [file, referenceFile] = a.files;
  const ref = JSON.parse(readFileSync(referenceFile, "utf8"));
  const samples = ref.setpoints;
  const rotors = "rotor_thrust" in samples[0];
  const nRotors = rotors ? samples[0].rotor_thrust.length : 0;
  const tilting = rotors && (samples[0].rotor_tilt ?? []).length > 0;
  const startNs = nanoseconds(a.startTime);
  const c = new Checker();
  const bytes = new Uint8Array(readFileSync(file));

  let indexed, records;
  try {
    indexed = await readIndexed(bytes);
    records = readStream(bytes);
  } catch (e) {
    console.error(`read_mcap: ${file}: cannot read: ${e.message}`);
    return 1;
  }
  const { reader } = indexed;

  // The container.
  c.equal(reader.header.profile, "ros2", "header.profile");
  const dataEnd = records.find((r) => r.type === "DataEnd");
  if (c.true(dataEnd !== undefined, "DataEnd", "missing")) {
    // The data section's CRC (neither reader checks it): everything before the DataEnd record,
    // which sits 13 bytes (opcode, length, crc) before the summary.
    const summaryStart = Number(reader.footer.summaryStart);
    c.true(dataEnd.dataSectionCrc !== 0, "DataEnd", "has no data section CRC");
    c.equal(crc32(bytes.subarray(0, summaryStart - 13)), dataEnd.dataSectionCrc, "data section CRC");
  }
  c.true(reader.footer.summaryCrc !== 0, "footer", "has no summary CRC");

  const expected = new Map([
    ["/omnitraj/trajectory", "trajectory_msgs/msg/MultiDOFJointTrajectory"],
    ["/omnitraj/path", "nav_msgs/msg/Path"],
  ]);
  if (rotors) expected.set("/omnitraj/rotors", "trajectory_msgs/msg/JointTrajectory");
  const channels = [...reader.channelsById.values()];
  c.equal(channels.map((ch) => ch.topic).sort(), [...expected.keys()].sort(), "topics");
  const stats = reader.statistics;
  if (c.true(stats !== undefined, "statistics", "missing")) {
    c.equal(stats.messageCount, BigInt(expected.size), "statistics.messageCount");
    c.equal(stats.schemaCount, expected.size, "statistics.schemaCount");
    c.equal(stats.channelCount, expected.size, "statistics.channelCount");
    for (const ch of channels)
      c.equal(stats.channelMessageCounts.get(ch.id), 1n, `${ch.topic} statistics count`);
  }

  // The same messages through both readers.
  const streamed = records.filter((r) => r.type === "Message");
  c.equal(streamed.length, indexed.messages.length, "messages (stream vs indexed reader)");
  indexed.messages.forEach((m, i) => {
    const s = streamed[i];
    if (s && !(s.channelId === m.channelId && Buffer.compare(s.data, m.data) === 0))
      c.fail(`message ${i}`, "differs between the stream and the indexed reader");
  });

  const decoded = new Map();
  for (const m of indexed.messages) {
    const ch = reader.channelsById.get(m.channelId);
    const schema = reader.schemasById.get(ch.schemaId);
    const where = ch.topic;
    c.equal(ch.messageEncoding, "cdr", `${where} message encoding`);
    c.true(typeof ch.metadata.get("offered_qos_profiles") === "string", where,
      "has no offered_qos_profiles");
    c.equal(schema?.encoding, "ros2msg", `${where} schema encoding`);
    c.equal(schema?.name, expected.get(ch.topic), `${where} schema name`);
    c.equal(m.logTime, startNs, `${where} log time`);
    c.equal(m.publishTime, startNs, `${where} publish time`);
    c.equal(Array.from(m.data.subarray(0, 4)), [0, 1, 0, 0], `${where} CDR encapsulation`);
    if (decoded.has(ch.topic)) c.fail(where, "more than one message");
    try {
      const definition = parse(new TextDecoder().decode(schema.data), { ros2: true });
      decoded.set(ch.topic, new MessageReader(definition).readMessage(m.data));
    } catch (e) {
      c.fail(where, `cannot decode: ${e.message}`);
    }
  }

  const traj = decoded.get("/omnitraj/trajectory");
  if (traj) {
    const w = "/omnitraj/trajectory";
    c.equal(traj.header.frame_id, a.worldFrame, `${w} header.frame_id`);
    checkStamp(c, traj.header.stamp, startNs, `${w} header.stamp`);
    c.equal(traj.joint_names, [a.bodyFrame], `${w} joint_names`);
    if (c.equal(traj.points.length, samples.length, `${w} points`))
      traj.points.forEach((pt, k) => {
        const s = samples[k];
        const at = `${w} points[${k}]`;
        if (!(c.equal(pt.transforms.length, 1, `${at} transforms`) &&
              c.equal(pt.velocities.length, 1, `${at} velocities`) &&
              c.equal(pt.accelerations.length, 1, `${at} accelerations`)))
          return;
        c.close(seconds(pt.time_from_start), s.t, `${at} time_from_start`);
        c.vector(xyz(pt.transforms[0].translation), s.position, `${at} translation`);
        c.quaternion(wxyz(pt.transforms[0].rotation), s.attitude, `${at} rotation`);
        c.vector(xyz(pt.velocities[0].linear), s.velocity, `${at} velocity.linear`);
        // The angular parts are in the world frame (mav_msgs' convention).
        c.vector(xyz(pt.velocities[0].angular), s.angular_velocity_world, `${at} velocity.angular`);
        c.vector(xyz(pt.accelerations[0].linear), s.acceleration, `${at} acceleration.linear`);
        c.vector(xyz(pt.accelerations[0].angular), rotate(s.attitude, s.angular_acceleration_body),
          `${at} acceleration.angular`);
      });
  }

  const path = decoded.get("/omnitraj/path");
  if (path) {
    const w = "/omnitraj/path";
    c.equal(path.header.frame_id, a.worldFrame, `${w} header.frame_id`);
    checkStamp(c, path.header.stamp, startNs, `${w} header.stamp`);
    if (c.equal(path.poses.length, samples.length, `${w} poses`))
      path.poses.forEach((ps, k) => {
        const s = samples[k];
        const at = `${w} poses[${k}]`;
        c.equal(ps.header.frame_id, a.worldFrame, `${at} header.frame_id`);
        checkStamp(c, ps.header.stamp, nanoseconds(a.startTime, s.t), `${at} header.stamp`);
        c.vector(xyz(ps.pose.position), s.position, `${at} position`);
        c.quaternion(wxyz(ps.pose.orientation), s.attitude, `${at} orientation`);
      });
  }

  const rot = decoded.get("/omnitraj/rotors");
  if (rot) {
    const w = "/omnitraj/rotors";
    const names = [];
    for (let i = 0; i < nRotors; ++i) names.push(`rotor_${i}_thrust`);
    if (tilting) for (let i = 0; i < nRotors; ++i) names.push(`rotor_${i}_tilt`);
    c.equal(rot.header.frame_id, a.bodyFrame, `${w} header.frame_id`);
    checkStamp(c, rot.header.stamp, startNs, `${w} header.stamp`);
    c.equal(rot.joint_names, names, `${w} joint_names`);
    if (c.equal(rot.points.length, samples.length, `${w} points`))
      rot.points.forEach((pt, k) => {
        const s = samples[k];
        const at = `${w} points[${k}]`;
        c.close(seconds(pt.time_from_start), s.t, `${at} time_from_start`);
        c.vector(pt.positions, [...s.rotor_thrust, ...(s.rotor_tilt ?? [])], `${at} positions`);
        for (const field of ["velocities", "accelerations", "effort"])
          c.equal(pt[field].length, 0, `${at} ${field} length`);
      });
  }

  if (c.errors.length > 0) {
    console.error(`read_mcap: ${file}: ${c.errors.length} mismatches against ${referenceFile}:`);
    for (const e of c.errors.slice(0, MAX_REPORTED)) console.error(`  ${e}`);
    if (c.errors.length > MAX_REPORTED)
      console.error(`  ... and ${c.errors.length - MAX_REPORTED} more`);
    return 1;
  }
  console.log(`read_mcap: ${file}: ${decoded.size} topics, ${samples.length} setpoints each, ` +
    `all values within ${TOL} of ${referenceFile}; CRCs valid`);
  return 0;
}

main().then(
  (code) => process.exit(code),
  (e) => {
    console.error(`read_mcap: ${e.stack ?? e}`);
    process.exit(1);
  },
);
