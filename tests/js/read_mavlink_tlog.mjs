// read_mavlink_tlog.mjs TLOG REFERENCE.json MAX_THRUST START_TIME [SYSID COMPID TSYS TCOMP]
//
// The independent reader of `omnitraj export --format mavlink`: checks every record of TLOG
// against the reference values (tests/tools/export_reference, NED/FRD) and exits 1 on any
// difference.
//
// Decoder: node-mavlink (with mavlink-mappings' common.xml), not the `mavlink` package. The
// `mavlink` package (1.0.1) speaks MAVLink 1 only: its parser waits for the 0xFE start byte,
// never 0xFD, and its bundled common.xml predates messages 82 and 84 and the extension fields,
// so it cannot decode a single frame of this file. node-mavlink splits MAVLink 2 frames,
// checks each checksum with the message's CRC_EXTRA (refusing a frame that fails), pads
// truncated payloads and deserialises the fields, the thrust_body extension included.
//
// What this script does itself: walks the .tlog records (an 8-byte big-endian microsecond stamp,
// then one frame whose length is in its second byte) to check the stamps exactly and to know
// where each frame is; node-mavlink's own MavLinkTLogPacketSplitter is also run over the whole
// file and must find the same frames with the same stamps (it reports milliseconds). Every frame
// is CRC-checked and decoded only by node-mavlink.
//
// Float32 fields: a decoded value must be the reference rounded to float32 (Math.fround(ref)),
// or, when the reference lies within a hair of a tie between two floats (the writer's double,
// converted by quaternion products, and the reference's, converted by matrices, differ by
// ~1e-16), its neighbour: |decoded - ref| <= ulp32(ref) / 2 * (1 + 1e-6) + 1e-12. How many are
// exactly Math.fround(ref) is printed.
import { readFileSync } from 'node:fs';
import { Readable } from 'node:stream';
import {
  MavLinkPacketSplitter,
  MavLinkPacketParser,
  MavLinkTLogPacketSplitter,
  MSG_ID_MAGIC_NUMBER,
  common,
} from 'node-mavlink';

const [tlogPath, referencePath, maxThrustArg, startTimeArg, ...ids] = process.argv.slice(2);
if (!tlogPath || !referencePath || maxThrustArg === undefined || startTimeArg === undefined) {
  console.error('usage: read_mavlink_tlog.mjs TLOG REFERENCE.json MAX_THRUST START_TIME ' +
                '[SYSID COMPID TARGET_SYSTEM TARGET_COMPONENT]');
  process.exit(2);
}
const maxThrust = Number(maxThrustArg);
const startTime = Number(startTimeArg);
const [sysid, compid, targetSystem, targetComponent] =
  (ids.length ? ids : ['255', '190', '1', '1']).map(Number);

const MSG_POSITION = common.SetPositionTargetLocalNed;  // #84
const MSG_ATTITUDE = common.SetAttitudeTarget;          // #82
const POSITION_TYPE_MASK = 1024 | 2048;                 // yaw, yaw rate ignored
const ATTITUDE_TYPE_MASK = 32;                          // THRUST_BODY_SET
const MAV_FRAME_LOCAL_NED = 1;

let failures = 0;
function fail(message) {
  if (failures < 20) console.error('read_mavlink_tlog: ' + message);
  ++failures;
}

const f32 = new Float32Array(1);
const u32 = new Uint32Array(f32.buffer);
function ulp32(x) {
  f32[0] = Math.abs(x);
  const a = f32[0];
  u32[0] += 1;
  return f32[0] - a;
}
let floatsChecked = 0, floatsExact = 0;
function checkFloat(what, decoded, ref) {
  ++floatsChecked;
  if (decoded === Math.fround(ref)) { ++floatsExact; return; }
  const tolerance = ulp32(ref) / 2 * (1 + 1e-6) + 1e-12;
  if (!(Math.abs(decoded - ref) <= tolerance))
    fail(`${what}: decoded ${decoded}, reference ${ref} (float32 ${Math.fround(ref)})`);
}
function checkEqual(what, decoded, expected) {
  if (decoded !== expected) fail(`${what}: got ${decoded}, expected ${expected}`);
}

async function collect(stream) {
  const out = [];
  for await (const item of stream) out.push(item);
  return out;
}

// Runs bytes through a node-mavlink splitter (CRC checked) and parser.
async function decode(bytes, Splitter, magicNumbers = MSG_ID_MAGIC_NUMBER) {
  let crcErrors = 0;
  const splitter = new Splitter({}, { magicNumbers, onCrcError: () => { ++crcErrors; } });
  const packets = await collect(Readable.from([bytes]).pipe(splitter)
                                .pipe(new MavLinkPacketParser()));
  return { packets, crcErrors, invalid: splitter.invalidPackages,
           unknown: splitter.unknownPackagesCount };
}

function stampOf(t) {
  return BigInt(Math.round(startTime * 1e6)) + BigInt(Math.round(t * 1e6));
}

const reference = JSON.parse(readFileSync(referencePath, 'utf8'));
const tlog = readFileSync(tlogPath);
if (reference.frame !== 'ned') fail(`the reference is in ${reference.frame}, not ned`);
const setpoints = reference.setpoints;

// The records, walked by hand: stamp, then the frame (10-byte header, payload, 2-byte CRC).
const records = [];
for (let offset = 0; offset < tlog.length;) {
  if (offset + 8 + 12 > tlog.length) { fail(`a truncated record at byte ${offset}`); break; }
  const stamp = tlog.readBigUInt64BE(offset);
  const length = 10 + tlog[offset + 9] + 2;
  if (tlog[offset + 8] !== 0xFD) { fail(`no MAVLink 2 frame at byte ${offset + 8}`); break; }
  if (offset + 8 + length > tlog.length) { fail(`a truncated frame at ${offset + 8}`); break; }
  records.push({ stamp, frame: tlog.subarray(offset + 8, offset + 8 + length) });
  offset += 8 + length;
}
checkEqual('records', records.length, 2 * setpoints.length);

// Every frame through node-mavlink: all must pass the CRC check, none may be unknown.
const frames = await decode(Buffer.concat(records.map(r => r.frame)), MavLinkPacketSplitter);
checkEqual('frames decoded', frames.packets.length, records.length);
checkEqual('frames refused (CRC)', frames.invalid, 0);
checkEqual('frames of unknown messages', frames.unknown, 0);

// node-mavlink's own .tlog splitter on the file finds the same frames, stamped in ms.
const whole = await decode(tlog, MavLinkTLogPacketSplitter);
checkEqual('tlog splitter: frames', whole.packets.length, records.length);
checkEqual('tlog splitter: refused', whole.invalid, 0);
whole.packets.forEach((p, k) => {
  if (k >= records.length) return;
  if (!p.buffer.equals(records[k].frame)) fail(`tlog splitter: frame ${k} differs`);
  if (p.header.timestamp === null) fail(`tlog splitter: frame ${k} has no stamp`);
  else checkEqual(`tlog splitter: stamp ${k} (ms)`, p.header.timestamp, records[k].stamp / 1000n);
});

const n = Math.min(setpoints.length, Math.floor(frames.packets.length / 2));
for (let k = 0; k < 2 * n; ++k) {
  const packet = frames.packets[k];
  const h = packet.header;
  const s = setpoints[k >> 1];
  const at = `frame ${k} (t = ${s.t})`;
  if (!packet.buffer.equals(records[k].frame)) fail(`${at}: not the frame of record ${k}`);
  checkEqual(`${at}: magic`, h.magic, 0xFD);
  checkEqual(`${at}: incompat flags`, h.incompatibilityFlags, 0);
  checkEqual(`${at}: compat flags`, h.compatibilityFlags, 0);
  checkEqual(`${at}: seq`, h.seq, k & 255);
  checkEqual(`${at}: sysid`, h.sysid, sysid);
  checkEqual(`${at}: compid`, h.compid, compid);
  checkEqual(`${at}: stamp`, records[k].stamp, stampOf(s.t));
  // MAVLink 2 truncation: the last payload byte sent is not zero (unless it is the only one).
  const payload = packet.buffer.subarray(10, 10 + h.payloadLength);
  if (h.payloadLength > 1 && payload[payload.length - 1] === 0)
    fail(`${at}: the payload keeps a trailing zero byte`);
  const Msg = k % 2 === 0 ? MSG_POSITION : MSG_ATTITUDE;
  checkEqual(`${at}: msgid`, h.msgid, Msg.MSG_ID);
  if (h.msgid !== Msg.MSG_ID) continue;
  if (h.payloadLength > Msg.PAYLOAD_LENGTH) fail(`${at}: payload longer than the message's`);
  const m = packet.protocol.data(packet.payload, Msg);
  checkEqual(`${at}: time_boot_ms`, m.timeBootMs, Math.round(s.t * 1000));
  checkEqual(`${at}: target_system`, m.targetSystem, targetSystem);
  checkEqual(`${at}: target_component`, m.targetComponent, targetComponent);
  if (Msg === MSG_POSITION) {
    checkEqual(`${at}: coordinate_frame`, m.coordinateFrame, MAV_FRAME_LOCAL_NED);
    checkEqual(`${at}: type_mask`, m.typeMask, POSITION_TYPE_MASK);
    ['x', 'y', 'z'].forEach((f, i) => checkFloat(`${at}: ${f}`, m[f], s.position[i]));
    ['vx', 'vy', 'vz'].forEach((f, i) => checkFloat(`${at}: ${f}`, m[f], s.velocity[i]));
    ['afx', 'afy', 'afz'].forEach((f, i) => checkFloat(`${at}: ${f}`, m[f], s.acceleration[i]));
    checkEqual(`${at}: yaw (ignored)`, m.yaw, 0);
    checkEqual(`${at}: yaw_rate (ignored)`, m.yawRate, 0);
  } else {
    checkEqual(`${at}: type_mask`, m.typeMask, ATTITUDE_TYPE_MASK);
    // q and -q are the same attitude: compare with the reference's sign that is nearer.
    const dot = s.attitude.reduce((sum, r, i) => sum + r * m.q[i], 0);
    const sign = dot < 0 ? -1 : 1;
    s.attitude.forEach((r, i) => checkFloat(`${at}: q[${i}]`, m.q[i], sign * r));
    ['bodyRollRate', 'bodyPitchRate', 'bodyYawRate'].forEach(
      (f, i) => checkFloat(`${at}: ${f}`, m[f], s.angular_velocity_body[i]));
    const T = s.thrust_body;
    checkFloat(`${at}: thrust`, m.thrust, Math.hypot(...T) / maxThrust);
    checkEqual(`${at}: thrust_body length`, m.thrustBody.length, 3);
    T.forEach((r, i) => checkFloat(`${at}: thrust_body[${i}]`, m.thrustBody[i], r / maxThrust));
  }
}

// Negative checks, so this test can fail: node-mavlink must refuse a frame that was corrupted.
// Each is fed alone (stamp and frame): after a refused frame a splitter resynchronises on any
// later 0xFD or 0xFE byte, which in a whole file can swallow good frames that follow.
if (records.length >= 2) {
  const record = (k, flip) => {
    const bytes = Buffer.concat([Buffer.alloc(8), records[k].frame]);
    bytes.writeBigUInt64BE(records[k].stamp);
    if (flip !== undefined) bytes[8 + flip] ^= 0x01;
    return bytes;
  };
  const check = async (what, bytes, magicNumbers, accepted) => {
    const r = await decode(bytes, MavLinkTLogPacketSplitter, magicNumbers);
    if (r.packets.length !== accepted || (accepted === 0 && r.crcErrors === 0))
      fail(`negative check (${what}): ${r.packets.length} frames accepted (expected ` +
           `${accepted}), ${r.crcErrors} CRC errors`);
  };
  const last = records[1].frame.length - 1;
  await check('the good frames', Buffer.concat([record(0), record(1)]), MSG_ID_MAGIC_NUMBER, 2);
  await check('a flipped payload byte (#84)', record(0, 10 + 5), MSG_ID_MAGIC_NUMBER, 0);
  await check('a flipped payload byte (#82)', record(1, 10 + 20), MSG_ID_MAGIC_NUMBER, 0);
  await check('a flipped checksum byte', record(1, last), MSG_ID_MAGIC_NUMBER, 0);
  await check('a flipped sequence byte', record(1, 4), MSG_ID_MAGIC_NUMBER, 0);
  // The checksums include the CRC_EXTRA, and ours are the decoder's: a wrong one for #84
  // refuses that frame and no other.
  const wrong = { ...MSG_ID_MAGIC_NUMBER, 84: 142 };
  await check('a wrong CRC_EXTRA for #84', record(0), wrong, 0);
  await check('a wrong CRC_EXTRA for #84, frame #82', record(1), wrong, 1);
}

if (failures > 0) {
  console.error(`read_mavlink_tlog: ${failures} failures in ${tlogPath}`);
  process.exit(1);
}
console.log(`read_mavlink_tlog: ${tlogPath}: ${records.length} frames (${setpoints.length} ` +
            `setpoints), CRCs, seq, type masks, stamps and ${floatsChecked} float32 fields ` +
            `agree (${floatsExact} exactly Math.fround(ref)); corrupted copies refused`);
