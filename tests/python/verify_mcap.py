#!/usr/bin/env python3
"""Checks a doublet run.mcap with the official `mcap` package (pip install mcap).

Usage: verify_mcap.py RUN_MCAP TIMESERIES_CSV STATES_CSV

Checks the chunk and data-section CRCs, the topics and their schemas, one message per data
topic per output time step, increasing log times (publish_time = log_time), every value
against timeseries.csv (the /aero_states lag states against states.csv), the 3-D wing
(/wing foxglove.SceneUpdate with one TriangleListPrimitive, /tf foxglove.FrameTransform, one
of each per wing frame), the statistics, the metadata and the attachments. Exits non-zero
with a message on the first failure.
"""

import csv
import json
import sys

from mcap.reader import make_reader
from mcap.stream_reader import StreamReader

DATA_TOPICS = ["/structure", "/loads", "/gust", "/control"]
LOADS = {"lift", "pitching_moment", "root_bending_moment", "root_shear"}


def fail(msg):
    print(f"verify_mcap: FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def topic_of(column, surfaces):
    if column.startswith("gust.") or column.startswith("turbulence."):
        return "/gust"
    if column.startswith("command.") or any(column.startswith(s + ".") for s in surfaces):
        return "/control"
    if column in LOADS or column.startswith("hinge_moment"):
        return "/loads"
    return "/structure"


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(v) for v in r] for r in rows[1:] if r]


def check_wing(data, ns, n_points_seen):
    """One /wing SceneUpdate: the wing entity with one indexed, per-vertex-coloured triangle list."""
    if data["deletions"] != [] or len(data["entities"]) != 1:
        fail("/wing: one entity, no deletions expected")
    e = data["entities"][0]
    for key in ["timestamp", "frame_id", "id", "lifetime", "frame_locked", "metadata", "arrows",
                "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"]:
        if key not in e:
            fail(f"/wing entity lacks {key}")
    if e["timestamp"]["sec"] * 1_000_000_000 + e["timestamp"]["nsec"] != ns:
        fail("/wing timestamp != log_time")
    if e["frame_id"] != "wing" or len(e["triangles"]) != 1:
        fail("/wing: frame_id wing with one triangle list")
    t = e["triangles"][0]
    points, colors, indices = t["points"], t["colors"], t["indices"]
    if len(points) != len(colors) or len(indices) % 3 or not points:
        fail(f"/wing: {len(points)} points, {len(colors)} colors, {len(indices)} indices")
    if min(indices) < 0 or max(indices) >= len(points):
        fail("/wing: index out of range")
    if any(not 0.0 <= c[k] <= 1.0 for c in colors for k in "rgba"):
        fail("/wing: colour channel outside [0, 1]")
    if n_points_seen is not None and n_points_seen != len(points):
        fail("/wing: the mesh changed size between frames")
    return len(points)


def main():
    if len(sys.argv) != 4:
        fail("usage: verify_mcap.py RUN_MCAP TIMESERIES_CSV STATES_CSV")
    path, csv_path, states_path = sys.argv[1], sys.argv[2], sys.argv[3]
    header, rows = read_csv(csv_path)
    state_header, state_rows = read_csv(states_path)
    lags = [(c, name) for c, name in enumerate(state_header) if name.startswith("lag.")]
    if not lags or len(state_rows) != len(rows):
        fail(f"states.csv: {len(lags)} lag states, {len(state_rows)} rows")
    n = len(rows)
    surfaces = [c[len("command."):] for c in header if c.startswith("command.")]

    # Every record, data-section and chunk CRCs validated.
    with open(path, "rb") as f:
        records = sum(1 for _ in StreamReader(f, validate_crcs=True).records)

    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        header_rec = reader.get_header()
        if not header_rec.library.startswith("doublet "):
            fail(f"library {header_rec.library!r}")
        summary = reader.get_summary()
        if summary is None or summary.statistics is None:
            fail("no summary / statistics")
        if not summary.chunk_indexes:
            fail("no chunk indexes")
        for c in summary.chunk_indexes:
            if c.compression != "zstd":
                fail(f"chunk compression {c.compression!r}")
        topics = {ch.topic: ch for ch in summary.channels.values()}
        for t in DATA_TOPICS + ["/events"]:
            if t not in topics:
                fail(f"topic {t} missing")
            ch = topics[t]
            schema = summary.schemas[ch.schema_id]
            if ch.message_encoding != "json" or schema.encoding != "jsonschema":
                fail(f"{t}: encodings {ch.message_encoding!r} / {schema.encoding!r}")
            json.loads(schema.data)
        if summary.schemas[topics["/events"].schema_id].name != "foxglove.Log":
            fail("/events schema is not foxglove.Log")
        for t, name in [("/wing", "foxglove.SceneUpdate"), ("/tf", "foxglove.FrameTransform")]:
            if t not in topics or summary.schemas[topics[t].schema_id].name != name:
                fail(f"{t}: no {name} channel")
        counts = summary.statistics.channel_message_counts
        for t in DATA_TOPICS + ["/aero_states"]:
            if counts[topics[t].id] != n:
                fail(f"{t}: {counts[topics[t].id]} messages, {n} time steps")
        frames = counts[topics["/wing"].id]
        if frames < 2 or counts[topics["/tf"].id] != frames:
            fail(f"/wing {frames} and /tf {counts[topics['/tf'].id]} messages")

        seen = {t: 0 for t in DATA_TOPICS + ["/aero_states", "/wing", "/tf"]}
        n_points = None
        wing_times = []
        last = -1
        values = 0
        events = []
        for _schema, channel, message in reader.iter_messages(log_time_order=False):
            if message.log_time < last:
                fail("log times not increasing")
            last = message.log_time
            if message.publish_time != message.log_time:
                fail("publish_time != log_time")
            data = json.loads(message.data)
            if channel.topic == "/events":
                if data["level"] not in (1, 2, 3, 4, 5):
                    fail(f"event level {data['level']}")
                events.append(data["message"])
                continue
            if channel.topic == "/wing":
                n_points = check_wing(data, message.log_time, n_points)
                wing_times.append(message.log_time)
                seen["/wing"] += 1
                continue
            if channel.topic == "/tf":
                if (data["parent_frame_id"], data["child_frame_id"]) != ("world", "wing"):
                    fail(f"/tf {data['parent_frame_id']} -> {data['child_frame_id']}")
                seen["/tf"] += 1
                continue
            if channel.topic == "/aero_states":
                k = seen["/aero_states"]
                row = state_rows[k]
                if message.log_time != round(row[0] * 1e9) or len(data) != len(lags):
                    fail(f"/aero_states step {k}")
                for c, name in lags:
                    if data[name.replace(".", "_")] != row[c]:
                        fail(f"/aero_states.{name} step {k}: {data[name.replace('.', '_')]} != {row[c]}")
                    values += 1
                seen["/aero_states"] = k + 1
                continue
            k = seen[channel.topic]
            row = rows[k]
            if message.log_time != round(row[0] * 1e9):
                fail(f"{channel.topic} step {k}: log_time {message.log_time}, time {row[0]}")
            for c, name in enumerate(header[1:], start=1):
                if topic_of(name, surfaces) != channel.topic:
                    continue
                got = data[name.replace(".", "_")]
                if got != row[c]:
                    fail(f"{channel.topic}.{name} step {k}: {got} != {row[c]}")
                values += 1
            seen[channel.topic] = k + 1
        if any(seen[t] != n for t in DATA_TOPICS + ["/aero_states"]):
            fail(f"messages per topic {seen}, {n} time steps")
        if seen["/wing"] != frames or wing_times != sorted(set(wing_times)) or wing_times[0] != 0:
            fail(f"/wing frames {seen['/wing']} of {frames}, from t = 0 and increasing")
        if values != n * (len(header) - 1 + len(lags)):
            fail(f"{values} values checked, the CSVs have {n * (len(header) - 1 + len(lags))}")
        gust = [c for c, name in enumerate(header) if name in ("gust.w", "turbulence.noise")]
        has_gust = any(r[c] != 0.0 for r in rows for c in gust)
        if has_gust and not any(e.startswith("gust onset") for e in events):
            fail("no gust onset event")
        if not any(e.startswith("peak ") for e in events):
            fail("no peak event")
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
        for name, keys in {
            "flight_condition": ["airspeed", "density", "mach"],
            "run_settings": ["time_step", "duration"],
        }.items():
            if name not in meta or any(k not in meta[name] for k in keys):
                fail(f"metadata {name}: {meta.get(name)}")
        attachments = [a.name for a in reader.iter_attachments()]
        if "model.json" not in attachments or not any(a.endswith(".toml") for a in attachments):
            fail(f"attachments {attachments}")
    print(
        f"verify_mcap: OK: {records} records, CRCs valid, {n} steps x {len(DATA_TOPICS) + 1} topics, "
        f"{frames} wing frames of {n_points} vertices, {len(events)} events, "
        f"{values} values equal to timeseries.csv and states.csv"
    )


if __name__ == "__main__":
    main()
