//! `run.mcap` of `doublet run` on the bundled scenario, read back with the mcap crate: every
//! topic and schema, one message per topic per output time step, increasing log times, values
//! equal to timeseries.csv, the summary, statistics, metadata and attachments.

use std::collections::{BTreeMap, HashMap};
use std::sync::atomic::AtomicBool;

use doublet::input;
use doublet::log::channels::{AERO_STATES, CONTROL, EVENTS, GUST, LOADS, STRUCTURE, field_name};
use doublet::log::mcap::{TF, WING};
use doublet::output::run::write_files;
use doublet::progress::Silent;

use crate::common;
use crate::common::Scenario;

/// The topic a timeseries.csv column belongs to in the bundled section scenario.
fn expected_topic(column: &str) -> &'static str {
    if column.starts_with("gust.") {
        GUST
    } else if column.starts_with("command.") || column.starts_with("flap.") {
        CONTROL
    } else if [
        "lift",
        "pitching_moment",
        "root_bending_moment",
        "root_shear",
    ]
    .contains(&column)
        || column.starts_with("hinge_moment")
    {
        LOADS
    } else {
        STRUCTURE
    }
}

#[test]
fn run_mcap_matches_timeseries() {
    let s = input::load(std::path::Path::new("scenarios/bact_section_gust.toml")).unwrap();
    let result = s.simulate(None, &Silent, &AtomicBool::new(false)).unwrap();
    let dir = common::temp_dir("mcap", "bact");
    write_files(&dir, &s, &result).unwrap();
    let bytes = std::fs::read(dir.join("run.mcap")).unwrap();
    let (header, rows) = common::read_csv(&dir.join("timeseries.csv"));
    let (state_header, state_rows) = common::read_csv(&dir.join("states.csv"));
    let n = rows.len();
    assert_eq!(n, result.times.len());
    assert_eq!(state_rows.len(), n);
    let lag_columns: Vec<(usize, &String)> = state_header
        .iter()
        .enumerate()
        .filter(|(_, h)| h.starts_with("lag."))
        .collect();
    assert_eq!(lag_columns.len(), 16, "4 lags for each of 4 GAF columns");
    // 1.5 s at 30 frames/s: every round(1/(30 * 0.0005)) = 67 steps from 0.
    let n_frames = (n - 1) / 67 + 1;

    // Summary, statistics, chunk indexes (seekable), schemas and channels.
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("a summary section");
    let stats = summary.stats.as_ref().expect("statistics");
    assert!(!summary.chunk_indexes.is_empty(), "chunk indexes");
    for c in &summary.chunk_indexes {
        assert_eq!(c.compression, "zstd");
        assert!(!c.message_index_offsets.is_empty(), "message indexes");
    }
    let topics: HashMap<String, u16> = summary
        .channels
        .values()
        .map(|c| (c.topic.clone(), c.id))
        .collect();
    for t in [
        STRUCTURE,
        LOADS,
        GUST,
        CONTROL,
        AERO_STATES,
        EVENTS,
        WING,
        TF,
    ] {
        let ch = &summary.channels[&topics[t]];
        assert_eq!(ch.message_encoding, "json", "{t}");
        let schema = ch.schema.as_ref().expect("a schema");
        assert_eq!(schema.encoding, "jsonschema", "{t}");
        let js: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
        match t {
            EVENTS => assert_eq!(schema.name, "foxglove.Log"),
            WING => assert_eq!(schema.name, "foxglove.SceneUpdate"),
            TF => assert_eq!(schema.name, "foxglove.FrameTransform"),
            _ => assert!(!js["properties"].as_object().unwrap().is_empty(), "{t}"),
        }
        assert_eq!(js["title"], schema.name.as_str(), "{t}");
    }
    assert_eq!(stats.channel_count, 8);
    for t in [STRUCTURE, LOADS, GUST, CONTROL, AERO_STATES] {
        assert_eq!(stats.channel_message_counts[&topics[t]], n as u64, "{t}");
    }
    for t in [WING, TF] {
        assert_eq!(
            stats.channel_message_counts[&topics[t]], n_frames as u64,
            "{t}"
        );
    }
    let n_events = stats.channel_message_counts[&topics[EVENTS]];
    assert!(n_events >= 2, "gust onset and peak root bending moment");
    assert_eq!(
        stats.message_count,
        5 * n as u64 + 2 * n_frames as u64 + n_events
    );
    assert_eq!(stats.metadata_count, 2);
    assert_eq!(stats.attachment_count, 2);
    assert_eq!(summary.metadata_indexes.len(), 2);
    assert_eq!(summary.attachment_indexes.len(), 2);
    let names: Vec<&str> = summary
        .attachment_indexes
        .iter()
        .map(|a| a.name.as_str())
        .collect();
    assert!(names.contains(&"bact_section_gust.toml") && names.contains(&"model.json"));
    for m in &summary.metadata_indexes {
        let meta = mcap::read::metadata(&bytes, m).unwrap();
        match meta.name.as_str() {
            "flight_condition" => {
                assert_eq!(meta.metadata["airspeed"].parse::<f64>().unwrap(), 98.6);
                assert!(meta.metadata.contains_key("mach"));
                assert!(meta.metadata.contains_key("density"));
            }
            "run_settings" => {
                assert_eq!(meta.metadata["time_step"].parse::<f64>().unwrap(), 0.0005);
                assert_eq!(meta.metadata["duration"].parse::<f64>().unwrap(), 1.5);
            }
            other => panic!("unexpected metadata {other}"),
        }
    }

    // Every message, in file order: increasing log times, publish = log, values = CSV.
    let mut per_topic: BTreeMap<String, usize> = BTreeMap::new();
    let mut last = 0u64;
    let mut events = Vec::new();
    let mut checked = 0usize;
    let mut checked_states = 0usize;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        assert!(m.log_time >= last, "log times in order");
        last = m.log_time;
        assert_eq!(m.publish_time, m.log_time);
        let topic = m.channel.topic.clone();
        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        if topic == EVENTS {
            let lvl = v["level"].as_u64().unwrap();
            assert!((1..=5).contains(&lvl));
            let ns = v["timestamp"]["sec"].as_u64().unwrap() * 1_000_000_000
                + v["timestamp"]["nsec"].as_u64().unwrap();
            assert_eq!(ns, m.log_time);
            events.push(v["message"].as_str().unwrap().to_string());
            continue;
        }
        if topic == WING || topic == TF {
            let k = per_topic.entry(topic.clone()).or_default();
            assert_eq!(
                m.log_time,
                (rows[67 * *k][0] * 1e9).round() as u64,
                "{topic} {k}"
            );
            if topic == WING {
                let entity = &v["entities"][0];
                assert_eq!(entity["frame_id"], "wing");
                let tri = &entity["triangles"][0];
                let points = tri["points"].as_array().unwrap().len();
                assert_eq!(points, 4 * s.model.mesh.elements.len());
                assert_eq!(tri["colors"].as_array().unwrap().len(), points);
                assert_eq!(tri["indices"].as_array().unwrap().len(), 6 * points / 4);
                for key in [
                    "arrows",
                    "cubes",
                    "spheres",
                    "cylinders",
                    "lines",
                    "texts",
                    "models",
                ] {
                    assert!(entity[key].as_array().unwrap().is_empty(), "{key}");
                }
            } else {
                assert_eq!(v["parent_frame_id"], "world");
                assert_eq!(v["child_frame_id"], "wing");
                assert_eq!(v["rotation"]["w"], 1.0);
            }
            *k += 1;
            continue;
        }
        if topic == AERO_STATES {
            let k = per_topic.entry(topic.clone()).or_default();
            let row = &state_rows[*k];
            assert_eq!(m.log_time, (row[0] * 1e9).round() as u64);
            let obj = v.as_object().unwrap();
            assert_eq!(obj.len(), lag_columns.len());
            for (c, name) in &lag_columns {
                assert_eq!(
                    obj[&field_name(name)].as_f64().unwrap(),
                    row[*c],
                    "{name} {k}"
                );
                checked_states += 1;
            }
            *k += 1;
            continue;
        }
        let k = per_topic.entry(topic.clone()).or_default();
        let row = &rows[*k];
        assert_eq!(
            m.log_time,
            (row[0] * 1e9).round() as u64,
            "{topic} step {k}"
        );
        let obj = v.as_object().unwrap();
        for (c, name) in header.iter().enumerate().skip(1) {
            if expected_topic(name) != topic {
                continue;
            }
            let got = obj[&field_name(name)].as_f64().unwrap();
            let want = row[c];
            // Both are shortest round-trip decimal forms of the same f64.
            assert_eq!(got, want, "{topic}.{name} at step {k}");
            checked += 1;
        }
        *k += 1;
    }
    for t in [STRUCTURE, LOADS, GUST, CONTROL, AERO_STATES] {
        assert_eq!(per_topic[t], n, "{t}");
    }
    assert_eq!((per_topic[WING], per_topic[TF]), (n_frames, n_frames));
    assert_eq!(checked_states, n * lag_columns.len());
    assert_eq!(
        checked,
        n * (header.len() - 1),
        "every CSV value in some topic"
    );
    assert!(events.iter().any(|e| e.starts_with("gust onset")));
    assert!(
        events
            .iter()
            .any(|e| e.starts_with("peak root_bending_moment"))
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// An interrupted run (Ctrl-C before the first step) still leaves a finished, readable file
/// holding the time simulated.
#[test]
fn interrupted_run_leaves_finished_mcap() {
    let s = input::load(std::path::Path::new("scenarios/bact_section_gust.toml")).unwrap();
    let result = s.simulate(None, &Silent, &AtomicBool::new(true)).unwrap();
    assert!(result.interrupted);
    let dir = common::temp_dir("mcap", "interrupted");
    write_files(&dir, &s, &result).unwrap();
    let bytes = std::fs::read(dir.join("run.mcap")).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("a summary section");
    let stats = summary.stats.unwrap();
    let n = result.times.len() as u64;
    for c in summary.channels.values() {
        if c.topic != EVENTS {
            assert_eq!(stats.channel_message_counts[&c.id], n, "{}", c.topic);
        }
    }
    assert_eq!(
        mcap::MessageStream::new(&bytes).unwrap().count() as u64,
        stats.message_count
    );
    // No temporary file is left behind.
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Above the flutter speed the log carries one `flutter warning` event (WARNING, at t = 0),
/// and the run's instability warning is not repeated as a plain warning.
#[test]
fn unstable_flight_logs_a_flutter_warning() {
    let text = Scenario::bundled("bact_section_gust")
        .set("flight.airspeed", 260.0)
        .set("simulation.duration", 0.2)
        .text();
    let s = doublet::input::parse(&text, std::path::Path::new("scenarios/fast.toml")).unwrap();
    let result = s.simulate(None, &Silent, &AtomicBool::new(false)).unwrap();
    assert!(
        result.max_real_eigenvalue > 0.0,
        "260 m/s is beyond this section's flutter speed"
    );
    let events = doublet::log::channels::events(&s, &result);
    let flutter: Vec<_> = events
        .iter()
        .filter(|e| e.message.starts_with("flutter warning"))
        .collect();
    assert_eq!(flutter.len(), 1);
    assert_eq!((flutter[0].level, flutter[0].time), (3, 0));
    assert!(!events.iter().any(|e| {
        e.message
            .starts_with("warning: the aeroelastic model is unstable")
    }));
    let stable = doublet::log::channels::events(
        &input::load(std::path::Path::new("scenarios/bact_section_gust.toml")).unwrap(),
        &input::load(std::path::Path::new("scenarios/bact_section_gust.toml"))
            .unwrap()
            .simulate(None, &Silent, &AtomicBool::new(false))
            .unwrap(),
    );
    assert!(
        !stable
            .iter()
            .any(|e| e.message.starts_with("flutter warning"))
    );
}
