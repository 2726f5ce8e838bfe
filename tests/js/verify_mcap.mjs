#!/usr/bin/env node
// Checks a doublet run.mcap with npm's `@mcap/core` (McapIndexedReader), zstd chunks
// decompressed by `fzstd` (pure JS, no native or wasm build).
//
// Usage: node verify_mcap.mjs RUN_MCAP TIMESERIES_CSV
//
// The packages are loaded from $DOUBLET_NODE_MODULES (a node_modules folder made by
// `npm ci` from tests/js/package-lock.json, anywhere) when it is set, else from the
// node_modules beside this file. Checks: the header library, the summary (summary CRC, chunk
// indexes, zstd chunks, statistics consistent with the channels and the messages read), the
// data-section CRC and every chunk's CRC, the topics and schemas (/events foxglove.Log,
// /wing foxglove.SceneUpdate, /tf foxglove.FrameTransform), one message per data topic per
// row of timeseries.csv, /wing count = /tf count >= 2, log times non-decreasing with
// publishTime = logTime, and every value of /structure /loads /gust /control equal to its
// timeseries.csv column (field = column with '.' -> '_'). Both sides are parsed as JS numbers
// (IEEE doubles): the CSV holds Rust's shortest round-trip `{:e}` form and the JSON the
// shortest round-trip form too, so each parses back to the very double written and the
// comparison is exact (===), with no tolerance. Exits 1 with a message on the first failure.

import { createRequire } from "node:module";
import { open, readFile } from "node:fs/promises";
import path from "node:path";
import zlib from "node:zlib";

const DATA_TOPICS = ["/structure", "/loads", "/gust", "/control"];
const LOADS = new Set(["lift", "pitching_moment", "root_bending_moment", "root_shear"]);

function fail(msg) {
  process.stderr.write(`verify_mcap.mjs: FAIL: ${msg}\n`);
  process.exit(1);
}

// CommonJS entries of both packages, from an absolute folder (ESM ignores NODE_PATH).
const nodeModules = process.env.DOUBLET_NODE_MODULES;
const require = createRequire(import.meta.url);
function load(name) {
  try {
    return nodeModules ? require(path.join(path.resolve(nodeModules), name)) : require(name);
  } catch (e) {
    fail(`cannot load ${name} from ${nodeModules ?? "tests/js/node_modules"}: ${e.message}`);
  }
}
const { McapIndexedReader } = load("@mcap/core");
const { decompress } = load("fzstd");

// As topic_of in tests/python/verify_mcap.py.
function topicOf(column, surfaces) {
  if (column.startsWith("gust.") || column.startsWith("turbulence.")) return "/gust";
  if (column.startsWith("command.") || surfaces.some((s) => column.startsWith(s + ".")))
    return "/control";
  if (LOADS.has(column) || column.startsWith("hinge_moment")) return "/loads";
  return "/structure";
}

// Rust's `{}` / `{:e}` of an f64, as a JS number (Number() is correctly rounded).
function parseValue(s, where) {
  if (s === "NaN") return NaN;
  if (s === "inf") return Infinity;
  if (s === "-inf") return -Infinity;
  const v = Number(s);
  if (s.trim() === "" || Number.isNaN(v)) fail(`${where}: not a number: ${JSON.stringify(s)}`);
  return v;
}

async function readCsv(file) {
  const lines = (await readFile(file, "utf8")).split("\n").filter((l) => l !== "");
  if (lines.length < 2) fail(`${file}: no data rows`);
  const header = lines[0].split(",");
  const rows = lines.slice(1).map((line, k) => {
    const cells = line.split(",");
    if (cells.length !== header.length) fail(`${file} row ${k}: ${cells.length} cells`);
    return cells.map((c, i) => parseValue(c, `${file} row ${k} ${header[i]}`));
  });
  return { header, rows };
}

function fileReadable(handle) {
  return {
    async size() {
      return BigInt((await handle.stat()).size);
    },
    async read(offset, size) {
      const buf = new Uint8Array(Number(size));
      const { bytesRead } = await handle.read(buf, 0, buf.length, Number(offset));
      if (bytesRead !== buf.length) throw new Error(`short read at ${offset}`);
      return buf;
    },
  };
}

const decompressHandlers = {
  zstd: (buffer, decompressedSize) => {
    const out = decompress(buffer);
    if (BigInt(out.length) !== decompressedSize)
      throw new Error(`zstd chunk: ${out.length} bytes, expected ${decompressedSize}`);
    return out;
  },
};

function checkWing(data, ns, nPoints) {
  if (data.deletions?.length !== 0 || data.entities?.length !== 1)
    fail("/wing: one entity, no deletions expected");
  const e = data.entities[0];
  const stamp = BigInt(e.timestamp.sec) * 1_000_000_000n + BigInt(e.timestamp.nsec);
  if (stamp !== ns) fail(`/wing timestamp ${stamp} != log time ${ns}`);
  if (e.frame_id !== "wing" || e.triangles?.length !== 1)
    fail("/wing: frame_id wing with one triangle list");
  const { points, colors, indices } = e.triangles[0];
  if (!points.length || points.length !== colors.length || indices.length % 3)
    fail(`/wing: ${points.length} points, ${colors.length} colors, ${indices.length} indices`);
  if (indices.some((i) => !Number.isInteger(i) || i < 0 || i >= points.length))
    fail("/wing: index out of range");
  if (nPoints !== undefined && nPoints !== points.length)
    fail("/wing: the mesh changed size between frames");
  return points.length;
}

async function main() {
  if (process.argv.length !== 4) fail("usage: verify_mcap.mjs RUN_MCAP TIMESERIES_CSV");
  const [mcapPath, csvPath] = process.argv.slice(2);
  const { header, rows } = await readCsv(csvPath);
  const n = rows.length;
  const surfaces = header.filter((c) => c.startsWith("command.")).map((c) => c.slice(8));
  const columns = DATA_TOPICS.map((t) => [
    t,
    header
      .map((name, c) => ({ name, c, field: name.replaceAll(".", "_") }))
      .filter(({ name, c }) => c > 0 && topicOf(name, surfaces) === t),
  ]);
  const columnsOf = new Map(columns);

  const handle = await open(mcapPath, "r");
  try {
    const readable = fileReadable(handle);
    let reader;
    try {
      reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    } catch (e) {
      fail(`McapIndexedReader.Initialize: ${e.message}`);
    }
    if (!reader.header.library.startsWith("doublet "))
      fail(`library ${JSON.stringify(reader.header.library)}`);
    const stats = reader.statistics;
    if (!stats) fail("no statistics in the summary");
    if (!reader.chunkIndexes.length) fail("no chunk indexes");
    for (const c of reader.chunkIndexes)
      if (c.compression !== "zstd") fail(`chunk compression ${JSON.stringify(c.compression)}`);
    if (stats.chunkCount !== reader.chunkIndexes.length)
      fail(`statistics: ${stats.chunkCount} chunks, ${reader.chunkIndexes.length} indexed`);
    if (stats.channelCount !== reader.channelsById.size || stats.schemaCount !== reader.schemasById.size)
      fail(`statistics: ${stats.channelCount} channels / ${stats.schemaCount} schemas`);

    // Data-section CRC (the reader checks the summary's and each chunk's, not this one).
    if (reader.dataSectionCrc !== undefined && typeof zlib.crc32 === "function") {
      const data = await readable.read(0n, reader.dataEndOffset);
      if (zlib.crc32(data) !== reader.dataSectionCrc) fail("data section CRC mismatch");
    }

    const topics = new Map([...reader.channelsById.values()].map((ch) => [ch.topic, ch]));
    const schemaOf = (t) => reader.schemasById.get(topics.get(t).schemaId);
    for (const t of [...DATA_TOPICS, "/aero_states", "/events", "/wing", "/tf"]) {
      if (!topics.has(t)) fail(`topic ${t} missing`);
      const ch = topics.get(t);
      const schema = schemaOf(t);
      if (!schema) fail(`${t}: schema ${ch.schemaId} missing`);
      if (ch.messageEncoding !== "json" || schema.encoding !== "jsonschema")
        fail(`${t}: encodings ${ch.messageEncoding} / ${schema.encoding}`);
      try {
        JSON.parse(new TextDecoder().decode(schema.data));
      } catch (e) {
        fail(`${t}: schema ${schema.name} is not JSON: ${e.message}`);
      }
    }
    for (const [t, name] of [
      ["/events", "foxglove.Log"],
      ["/wing", "foxglove.SceneUpdate"],
      ["/tf", "foxglove.FrameTransform"],
    ])
      if (schemaOf(t).name !== name) fail(`${t}: schema ${schemaOf(t).name}, expected ${name}`);
    const count = (t) => Number(stats.channelMessageCounts.get(topics.get(t).id) ?? 0n);
    for (const t of [...DATA_TOPICS, "/aero_states"])
      if (count(t) !== n) fail(`${t}: ${count(t)} messages in the statistics, ${n} CSV rows`);
    const frames = count("/wing");
    if (frames < 2 || count("/tf") !== frames)
      fail(`/wing ${frames} and /tf ${count("/tf")} messages`);

    const topicById = new Map([...reader.channelsById.values()].map((ch) => [ch.id, ch.topic]));
    const seen = new Map([...DATA_TOPICS, "/aero_states", "/wing", "/tf", "/events"].map((t) => [t, 0]));
    const decoder = new TextDecoder();
    let last = -1n;
    let total = 0;
    let values = 0;
    let nPoints;
    const events = [];
    try {
      for await (const m of reader.readMessages({ validateCrcs: true })) {
        total += 1;
        const topic = topicById.get(m.channelId);
        if (topic === undefined) fail(`message on unknown channel ${m.channelId}`);
        if (m.logTime < last) fail(`${topic}: log time ${m.logTime} after ${last}`);
        last = m.logTime;
        if (m.publishTime !== m.logTime) fail(`${topic}: publishTime ${m.publishTime} != logTime ${m.logTime}`);
        const k = seen.get(topic) ?? 0;
        seen.set(topic, k + 1);
        const data = JSON.parse(decoder.decode(m.data));
        if (topic === "/events") {
          if (![1, 2, 3, 4, 5].includes(data.level)) fail(`event level ${data.level}`);
          events.push(data.message);
          continue;
        }
        if (topic === "/wing") {
          nPoints = checkWing(data, m.logTime, nPoints);
          continue;
        }
        if (topic === "/tf") {
          if (data.parent_frame_id !== "world" || data.child_frame_id !== "wing")
            fail(`/tf ${data.parent_frame_id} -> ${data.child_frame_id}`);
          continue;
        }
        if (k >= n) fail(`${topic}: more than ${n} messages`);
        const row = rows[k];
        if (m.logTime !== BigInt(Math.round(row[0] * 1e9)))
          fail(`${topic} step ${k}: log time ${m.logTime}, time ${row[0]}`);
        if (topic === "/aero_states") continue;
        const cols = columnsOf.get(topic);
        if (cols === undefined) fail(`unexpected topic ${topic}`);
        if (Object.keys(data).length !== cols.length)
          fail(`${topic} step ${k}: ${Object.keys(data).length} fields, ${cols.length} CSV columns`);
        for (const { name, c, field } of cols) {
          const got = data[field];
          if (typeof got !== "number" || got !== row[c])
            fail(`${topic}.${field} step ${k}: ${JSON.stringify(got)} !== ${row[c]} (timeseries.csv ${name})`);
          values += 1;
        }
      }
    } catch (e) {
      fail(`readMessages: ${e.message}`);
    }
    if (BigInt(total) !== stats.messageCount)
      fail(`${total} messages read, statistics say ${stats.messageCount}`);
    for (const [t, k] of seen)
      if (k !== Number(stats.channelMessageCounts.get(topics.get(t).id) ?? 0n))
        fail(`${t}: ${k} messages read, statistics say ${stats.channelMessageCounts.get(topics.get(t).id)}`);
    if (values !== n * (header.length - 1))
      fail(`${values} values checked, timeseries.csv has ${n * (header.length - 1)}`);
    const gust = header.flatMap((name, c) => (name === "gust.w" || name === "turbulence.noise" ? [c] : []));
    if (rows.some((r) => gust.some((c) => r[c] !== 0)) && !events.some((e) => e.startsWith("gust onset")))
      fail("no gust onset event");
    if (!events.some((e) => e.startsWith("peak "))) fail("no peak event");

    const meta = new Map();
    for await (const md of reader.readMetadata()) meta.set(md.name, md.metadata);
    for (const [name, keys] of [
      ["flight_condition", ["airspeed", "density", "mach"]],
      ["run_settings", ["time_step", "duration"]],
    ])
      if (!meta.has(name) || keys.some((key) => !meta.get(name).has(key))) fail(`metadata ${name}`);
    const attachments = [];
    for await (const a of reader.readAttachments({ validateCrcs: true })) attachments.push(a.name);
    if (!attachments.includes("model.json") || !attachments.some((a) => a.endsWith(".toml")))
      fail(`attachments ${attachments}`);

    console.log(
      `verify_mcap.mjs: OK: @mcap/core read ${total} messages in ${reader.chunkIndexes.length} zstd chunks ` +
        `(CRCs valid), ${n} steps x ${DATA_TOPICS.length + 1} topics, ${frames} wing frames of ${nPoints} vertices, ` +
        `${events.length} events, ${values} values exactly equal to timeseries.csv`,
    );
  } finally {
    await handle.close();
  }
}

await main();
