//! `run.mcap`: the run as a ROS 2 log (MCAP profile `ros2`: schema encoding `ros2msg`,
//! message encoding `cdr`) that Foxglove and Rerun open, with the obstacles and corridors as
//! Foxglove scene entities (`foxglove.SceneUpdate`, JSON). The topics, units and frames are in
//! docs/commands.md ("run.mcap"): positions in metres (µm × 10⁻⁶) in frame `world`, headings
//! as rotations about +z, log time = simulated time in ns.

mod messages;
mod scene;

use crate::error::CliError;
use helinav_harness::RunResult;
use helinav_rosmsg::{MsgDef, secs_to_nanos};
use std::collections::BTreeMap;
use std::path::Path;

/// One message before it is written: topic index, log time (ns), payload.
pub(crate) struct Pending {
    topic: usize,
    t_ns: u64,
    data: Vec<u8>,
}

/// A topic: name, schema name, schema encoding, schema text, message encoding.
pub(crate) struct Topic {
    name: &'static str,
    schema_name: String,
    schema_encoding: &'static str,
    schema: Vec<u8>,
    message_encoding: &'static str,
}

impl Topic {
    fn ros(name: &'static str, def: &MsgDef) -> Self {
        Topic {
            name,
            schema_name: def.schema_name(),
            schema_encoding: "ros2msg",
            schema: def.full_text().into_bytes(),
            message_encoding: "cdr",
        }
    }
}

/// What `write_mcap` wrote.
#[derive(Debug, Clone, Default)]
pub struct McapSummary {
    /// Messages per topic.
    pub per_topic: BTreeMap<String, u64>,
    /// File size, bytes.
    pub bytes: u64,
}

/// Collects messages per topic, then writes them in log-time order.
pub(crate) struct Collector {
    topics: Vec<Topic>,
    pending: Vec<Pending>,
}

impl Collector {
    fn new() -> Self {
        Collector {
            topics: Vec::new(),
            pending: Vec::new(),
        }
    }

    /// Registers a topic (once) and returns its index.
    pub(crate) fn topic(&mut self, t: Topic) -> usize {
        if let Some(i) = self.topics.iter().position(|x| x.name == t.name) {
            return i;
        }
        self.topics.push(t);
        self.topics.len() - 1
    }

    /// Queues one message on topic `topic` at `t_s` seconds.
    pub(crate) fn push(&mut self, topic: usize, t_s: f64, data: Vec<u8>) {
        self.pending.push(Pending {
            topic,
            t_ns: secs_to_nanos(t_s),
            data,
        });
    }
}

/// Writes `run.mcap` of one run into `dir` (the caller creates `dir`).
pub fn write_mcap(dir: &Path, r: &RunResult) -> Result<McapSummary, CliError> {
    let path = dir.join("run.mcap");
    let fail = |e: &dyn std::fmt::Display| {
        CliError::failed(format!("{}: cannot write: {e}", path.display()))
    };
    let mut c = Collector::new();
    messages::collect(&mut c, r);
    scene::collect(&mut c, r);
    // Log-time order (stable: same-time messages keep their topic order).
    let mut pending = std::mem::take(&mut c.pending);
    pending.sort_by_key(|p| p.t_ns);
    let file = std::fs::File::create(&path).map_err(|e| fail(&e))?;
    let mut w = mcap::WriteOptions::new()
        .profile("ros2")
        .library(format!("helinav {}", env!("CARGO_PKG_VERSION")))
        .compression(Some(mcap::Compression::Zstd))
        .create(std::io::BufWriter::new(file))
        .map_err(|e| fail(&e))?;
    let mut channels = Vec::with_capacity(c.topics.len());
    for t in &c.topics {
        let schema = w
            .add_schema(&t.schema_name, t.schema_encoding, &t.schema)
            .map_err(|e| fail(&e))?;
        let ch = w
            .add_channel(schema, t.name, t.message_encoding, &BTreeMap::new())
            .map_err(|e| fail(&e))?;
        channels.push(ch);
    }
    let mut summary = McapSummary::default();
    let mut seq = vec![0u32; c.topics.len()];
    for p in &pending {
        let header = mcap::records::MessageHeader {
            channel_id: channels[p.topic],
            sequence: seq[p.topic],
            log_time: p.t_ns,
            publish_time: p.t_ns,
        };
        seq[p.topic] += 1;
        w.write_to_known_channel(&header, &p.data)
            .map_err(|e| fail(&e))?;
    }
    let mut meta = BTreeMap::new();
    let m = &r.outcome.metrics;
    meta.insert("scenario".to_string(), m.scenario.clone());
    meta.insert("controller".to_string(), m.controller.clone());
    meta.insert("seed".to_string(), m.seed.to_string());
    meta.insert("units".to_string(), "positions m (µm × 1e-6), headings rad about +z, E_d µm, E_θ rad, currents A; log time = simulated time, ns".to_string());
    w.write_metadata(&mcap::records::Metadata {
        name: "helinav".to_string(),
        metadata: meta,
    })
    .map_err(|e| fail(&e))?;
    w.finish().map_err(|e| fail(&e))?;
    drop(w);
    for (t, n) in c.topics.iter().zip(&seq) {
        summary.per_topic.insert(t.name.to_string(), u64::from(*n));
    }
    summary.bytes = std::fs::metadata(&path).map_err(|e| fail(&e))?.len();
    Ok(summary)
}
