//! `helinav-ros rig` and `helinav-ros navigate` as two processes on the loopback interface only,
//! completing scenarios/popup.toml like the in-process run, and an independent decoder
//! (Python `rosbags`, Jazzy types) reading the pose topic's bytes captured from the wire
//! (docs/ros.md, "Tests").
//!
//! Isolation: as root with `unshare` and `ip`, the test runs itself again inside a new network
//! namespace whose only interface is `lo`; otherwise every participant is restricted to
//! 127.0.0.1 (RustDDS `with_only_networks`) on a domain id drawn from the process id. Both
//! nodes run with `--localhost-only` either way.

use helinav_harness::{RunOptions, run_scenario};
use helinav_ros::node::type_name;
use helinav_rosmsg::{PoseStamped, RosMessage};
use helinav_scenario::Scenario;
use rustdds::{
    DomainParticipantBuilder, QosPolicyBuilder, RepresentationIdentifier, TopicKind,
    no_key::{Decode, DefaultDecoder, DeserializerAdapter},
    policy,
};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

const INNER: &str = "HELINAV_ROS_TEST_INNER";

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// One sample as it came off the wire: the encapsulation and the CDR body.
#[derive(Debug, Clone)]
struct Raw {
    encoding: RepresentationIdentifier,
    body: Vec<u8>,
}

impl Raw {
    /// The serialized payload with its 4-byte encapsulation header, as a ROS 2 bag stores it.
    fn with_header(&self) -> Vec<u8> {
        let id: [u8; 2] = if self.encoding == RepresentationIdentifier::CDR_LE {
            [0x00, 0x01]
        } else {
            [0x00, 0x00]
        };
        let mut v = vec![id[0], id[1], 0, 0];
        v.extend_from_slice(&self.body);
        v
    }
}

/// A DDS deserializer adapter that keeps the bytes.
struct RawAdapter;

#[derive(Clone)]
struct RawDecoder;

impl<'de> Decode<'de, Raw> for RawDecoder {
    type Error = std::io::Error;
    fn decode_bytes(
        self,
        input_bytes: &'de [u8],
        encoding: RepresentationIdentifier,
    ) -> Result<Raw, Self::Error> {
        Ok(Raw {
            encoding,
            body: input_bytes.to_vec(),
        })
    }
}

impl DeserializerAdapter<Raw> for RawAdapter {
    type Error = std::io::Error;
    type Decoded = Raw;
    fn supported_encodings() -> &'static [RepresentationIdentifier] {
        &[
            RepresentationIdentifier::CDR_LE,
            RepresentationIdentifier::CDR_BE,
        ]
    }
    fn transform_decoded(decoded: Raw) -> Raw {
        decoded
    }
}

impl DefaultDecoder<Raw> for RawAdapter {
    type Decoder = RawDecoder;
    const DECODER: RawDecoder = RawDecoder;
}

/// Captures every sample on `rt/helinav/pose` until `stop`.
fn capture_pose(domain: u16, stop: Arc<AtomicBool>) -> std::thread::JoinHandle<Vec<Raw>> {
    std::thread::spawn(move || {
        let dp = DomainParticipantBuilder::new(domain)
            .with_only_networks([std::net::IpAddr::V4(std::net::Ipv4Addr::LOCALHOST)])
            .build()
            .expect("participant");
        let qos = QosPolicyBuilder::new()
            .reliability(policy::Reliability::Reliable {
                max_blocking_time: rustdds::Duration::from_millis(100),
            })
            .history(policy::History::KeepAll)
            .durability(policy::Durability::Volatile)
            .build();
        let type_name = type_name::<PoseStamped>().dds_msg_type();
        assert_eq!(type_name, "geometry_msgs::msg::dds_::PoseStamped_");
        let topic = dp
            .create_topic("rt/helinav/pose".into(), type_name, &qos, TopicKind::NoKey)
            .expect("topic");
        let sub = dp.create_subscriber(&qos).expect("subscriber");
        let mut reader = sub
            .create_datareader_no_key::<Raw, RawAdapter>(&topic, None)
            .expect("reader");
        let mut out = Vec::new();
        loop {
            let done = stop.load(Ordering::SeqCst);
            while let Ok(Some(s)) = reader.take_next_sample() {
                out.push(s.into_value());
            }
            if done {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        out
    })
}

fn venv_python() -> Option<PathBuf> {
    let p = root().join("target/ros-venv/bin/python");
    let ok = Command::new(&p)
        .args(["-c", "import rosbags"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    ok.then_some(p)
}

/// Can this process make a network namespace with only `lo` (root, `unshare`, `ip`)?
fn netns_available() -> bool {
    Command::new("unshare")
        .args(["-n", "ip", "link", "set", "lo", "up"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// Runs the test `name` again inside a network namespace with only `lo` up, when this process
/// can make one and is not already that run: returns true when it did (and it passed).
fn ran_in_netns(name: &str) -> bool {
    if std::env::var_os(INNER).is_some() || !netns_available() {
        return false;
    }
    let exe = std::env::current_exe().unwrap();
    let cmd = format!(
        "ip link set lo up && exec '{}' --exact {name} --nocapture --test-threads=1",
        exe.display()
    );
    let st = Command::new("unshare")
        .args(["-n", "sh", "-c", &cmd])
        .env(INNER, "netns")
        .status()
        .expect("unshare");
    assert!(st.success(), "{name} inside the network namespace failed");
    true
}

#[test]
fn rig_and_navigate_complete_popup_over_loopback_and_rosbags_decodes_the_pose() {
    if ran_in_netns("rig_and_navigate_complete_popup_over_loopback_and_rosbags_decodes_the_pose") {
        return;
    }
    let isolation = std::env::var(INNER).unwrap_or_else(|_| "localhost-only".into());
    eprintln!("ros loopback test: isolation = {isolation}");
    let python = venv_python();
    if python.is_none() {
        let msg = "the Python venv with `rosbags` is missing (run .ci/setup-ros.sh)";
        assert!(std::env::var("CI").as_deref() != Ok("true"), "{msg}");
        eprintln!("\n\n*** SKIPPING the rosbags check: {msg} ***\n\n");
    }
    let scenario = root().join("scenarios/popup.toml");
    // The in-process run: the reference.
    let sc = Scenario::load(&scenario).unwrap();
    let local = run_scenario(&sc, &RunOptions::default()).unwrap();
    let lm = &local.outcome.metrics;
    assert!(
        lm.reached_goal && lm.collisions == 0,
        "in-process run: {lm:?}"
    );

    let domain = (1 + std::process::id() % 200) as u16;
    let dom = domain.to_string();
    let bin = env!("CARGO_BIN_EXE_helinav-ros");
    let mut rig = Command::new(bin)
        .args(["rig", scenario.to_str().unwrap(), "--localhost-only"])
        .args(["--domain", &dom, "--idle-exit", "60"])
        .stdout(Stdio::null())
        .spawn()
        .expect("rig");
    let stop = Arc::new(AtomicBool::new(false));
    let capture = capture_pose(domain, stop.clone());
    let nav = Command::new(bin)
        .args(["navigate", scenario.to_str().unwrap(), "--localhost-only"])
        .args(["--domain", &dom, "--json"])
        .stderr(Stdio::inherit())
        .output()
        .expect("navigate");
    // Let the last samples arrive, then stop the capture and the rig.
    std::thread::sleep(std::time::Duration::from_millis(500));
    stop.store(true, Ordering::SeqCst);
    let raw = capture.join().unwrap();
    let _ = rig.kill();
    let _ = rig.wait();
    assert!(nav.status.success(), "navigate: {:?}", nav.status);
    let m: serde_json::Value = serde_json::from_slice(&nav.stdout).expect("metrics JSON");
    assert_eq!(m["reached_goal"], true, "{m}");
    assert_eq!(m["collisions"], 0, "{m}");
    let mean = m["mean_error_um"].as_f64().unwrap();
    let rel = (mean - lm.mean_error_um).abs() / lm.mean_error_um;
    eprintln!(
        "ros loopback test: mean error over ROS {mean:.6} µm, in process {:.6} µm (rel. diff \
         {rel:.2e}); frames {} vs {}; time {} vs {} s; {} pose samples captured",
        lm.mean_error_um,
        m["frames"],
        lm.frames,
        m["time_s"],
        lm.time_s,
        raw.len()
    );
    assert!(rel <= 0.10, "mean error {mean} vs {}", lm.mean_error_um);

    // The pose topic, decoded independently.
    assert!(raw.len() > 100, "{} pose samples", raw.len());
    let Some(python) = python else { return };
    let dir = std::env::temp_dir().join(format!("helinav_ros_pose_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let hex_file = dir.join("pose.hex");
    let text: String = raw
        .iter()
        .map(|r| {
            let h: String = r.with_header().iter().map(|b| format!("{b:02x}")).collect();
            h + "\n"
        })
        .collect();
    std::fs::write(&hex_file, text).unwrap();
    let py = Command::new(python)
        .arg(root().join("crates/ros/tests/decode_pose.py"))
        .arg(&hex_file)
        .output()
        .expect("python");
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(
        py.status.success(),
        "rosbags: {}",
        String::from_utf8_lossy(&py.stderr)
    );
    let lines: Vec<serde_json::Value> = String::from_utf8(py.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), raw.len());
    let [w, h] = sc.workspace_um();
    let goal = sc.task.goal.unwrap();
    let mut last_t = -1.0;
    let mut last_p = [0.0; 2];
    for (r, d) in raw.iter().zip(&lines) {
        // Our own decoder of the same bytes agrees with rosbags bit for bit.
        let ours: PoseStamped =
            rustdds::CDRDeserializerAdapter::<PoseStamped>::from_bytes(&r.body, r.encoding)
                .unwrap();
        let bits: Vec<f64> = d["bits"]
            .as_array()
            .unwrap()
            .iter()
            .map(|b| f64::from_bits(u64::from_str_radix(b.as_str().unwrap(), 16).unwrap()))
            .collect();
        // The run log's encoder (helinav-rosmsg's `to_cdr`, what run.mcap stores) gives the
        // bytes ros2-client put on the wire.
        assert_eq!(ours.to_cdr(), r.with_header());
        let (p, q) = (ours.pose.position, ours.pose.orientation);
        assert_eq!(
            [p.x, p.y, p.z, q.x, q.y, q.z, q.w]
                .map(f64::to_bits)
                .to_vec(),
            bits.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
        assert_eq!(d["frame_id"], "world");
        assert_eq!(d["sec"].as_i64().unwrap(), ours.header.stamp.sec as i64);
        assert_eq!(
            d["nanosec"].as_u64().unwrap(),
            ours.header.stamp.nanosec as u64
        );
        // Independent sense: metres inside the workspace, a unit yaw quaternion, sim time
        // increasing.
        let t = d["sec"].as_f64().unwrap() + d["nanosec"].as_f64().unwrap() * 1e-9;
        assert!(t > last_t, "stamps {last_t} then {t}");
        last_t = t;
        assert!(bits[0] >= 0.0 && bits[0] <= w * 1e-6 && bits[1] >= 0.0 && bits[1] <= h * 1e-6);
        assert_eq!((bits[2], bits[3], bits[4]), (0.0, 0.0, 0.0));
        assert!((bits[5] * bits[5] + bits[6] * bits[6] - 1.0).abs() < 1e-12);
        last_p = [bits[0], bits[1]];
    }
    // The last estimate is at the goal (metres vs µm: a unit error would miss by 10⁶).
    let d_goal = (last_p[0] * 1e6 - goal[0]).hypot(last_p[1] * 1e6 - goal[1]);
    assert!(
        d_goal <= sc.supervisor.arrive_tolerance_um,
        "last pose {d_goal} µm from the goal"
    );
}

#[test]
fn a_goal_on_the_goal_topic_starts_the_run_and_a_stop_ends_the_node() {
    use helinav_ros::node::{make_node, publisher, send, state_qos, subscription, topics};
    use helinav_rosmsg::{DiagnosticArray, Empty};
    if ran_in_netns("a_goal_on_the_goal_topic_starts_the_run_and_a_stop_ends_the_node") {
        return;
    }
    let scenario = root().join("scenarios/popup.toml");
    let sc = Scenario::load(&scenario).unwrap();
    let goal = sc.task.goal.unwrap();
    let domain = (1 + (std::process::id() + 100) % 200) as u16;
    let dom = domain.to_string();
    let bin = env!("CARGO_BIN_EXE_helinav-ros");
    let mut rig = Command::new(bin)
        .args(["rig", scenario.to_str().unwrap(), "--localhost-only"])
        .args(["--domain", &dom, "--idle-exit", "60"])
        .spawn()
        .expect("rig");
    let mut nav = Command::new(bin)
        .args(["navigate", scenario.to_str().unwrap(), "--localhost-only"])
        .args([
            "--domain",
            &dom,
            "--json",
            "--wait-goal",
            "300",
            "--serve-goals",
        ])
        .stdout(Stdio::piped())
        .spawn()
        .expect("navigate");
    let net = helinav_ros::NetOptions {
        domain_id: domain,
        localhost_only: true,
    };
    let mut node = make_node("test", net).unwrap();
    let q = state_qos();
    let goal_pub = publisher::<PoseStamped>(&mut node, topics::GOAL, &q).unwrap();
    let stop_pub = publisher::<Empty>(&mut node, topics::STOP, &q).unwrap();
    let diag = subscription::<DiagnosticArray>(&mut node, topics::DIAGNOSTICS, &q).unwrap();
    // The goal (the scenario's, in metres), until the navigator reports its first frame.
    let mut errs = Vec::new();
    let mut started = false;
    let mut arrived = None;
    // A hang guard, not a timing claim: 20 minutes of wall clock.
    for _ in 0..(20 * 60 * 20) {
        if !started {
            let g = helinav_rosmsg::convert::pose_stamped(0.0, goal, 0.0);
            send(&goal_pub, g, topics::GOAL).unwrap();
        }
        for d in helinav_ros::node::drain(&diag, &mut errs) {
            started = true;
            let st = &d.status[0];
            if st.values.iter().any(|kv| kv.key == "reached_goal") {
                arrived = Some(st.clone());
            }
        }
        if arrived.is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let arrived = arrived.expect("the end-of-run status on /helinav/diagnostics");
    assert_eq!(arrived.message, "arrived", "{arrived:?}");
    assert_eq!(arrived.level, 0);
    // Stop until the navigator exits.
    let status = loop {
        send(&stop_pub, Empty::default(), topics::STOP).unwrap();
        if let Some(st) = nav.try_wait().unwrap() {
            break st;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    };
    let _ = rig.kill();
    let _ = rig.wait();
    assert!(status.success(), "navigate: {status:?}");
    let mut out = String::new();
    std::io::Read::read_to_string(nav.stdout.as_mut().unwrap(), &mut out).unwrap();
    let m: serde_json::Value = serde_json::from_str(&out).expect("metrics JSON");
    assert_eq!(m["reached_goal"], true, "{m}");
    assert_eq!(m["collisions"], 0, "{m}");
}
