//! A ROS 2 node over RustDDS (no ROS installation), its topics and QoS (docs/ros.md, "Topics").
//! DDS topic names are `rt/<name>` (ros2-client maps `/helinav/pose` to `rt/helinav/pose`).

use helinav_rosmsg::RosMessage;
use ros2_client::{
    Context, MessageTypeName, Name, Node, NodeName, NodeOptions, Publisher, QosProfile,
    Subscription,
    qos::{Durability, History, WhenFull},
};
use std::net::{IpAddr, Ipv4Addr};
use std::time::Duration;

/// Topic names (absolute ROS names).
pub mod topics {
    /// The robot's estimated pose, `geometry_msgs/PoseStamped`.
    pub const POSE: &str = "/helinav/pose";
    /// The path being followed, `nav_msgs/Path`.
    pub const PLAN: &str = "/helinav/plan";
    /// The map of known obstacles, `nav_msgs/OccupancyGrid`.
    pub const MAP: &str = "/helinav/map";
    /// Mode, stop reason and errors, `diagnostic_msgs/DiagnosticArray`.
    pub const DIAGNOSTICS: &str = "/helinav/diagnostics";
    /// Commanded coil currents, `std_msgs/Float64MultiArray`.
    pub const COIL_CURRENTS: &str = "/helinav/coil_currents";
    /// Goals, `geometry_msgs/PoseStamped` (position only).
    pub const GOAL: &str = "/helinav/goal";
    /// Stop command, `std_msgs/Empty`.
    pub const STOP: &str = "/helinav/stop";
    /// Rig protocol: the field program for a step, `std_msgs/Float64MultiArray`.
    pub const RIG_PROGRAM: &str = "/helinav/rig/coil_program";
    /// Rig protocol: the capture request for a step, `std_msgs/Float64MultiArray`.
    pub const RIG_CAPTURE: &str = "/helinav/rig/capture_request";
    /// Rig: the captured window, `sensor_msgs/Image`.
    pub const RIG_IMAGE: &str = "/helinav/rig/image";
    /// Rig: sensor size, binning and window, `sensor_msgs/CameraInfo`.
    pub const RIG_CAMERA_INFO: &str = "/helinav/rig/camera_info";
    /// Rig: measured coil currents, `std_msgs/Float64MultiArray`.
    pub const RIG_CURRENTS: &str = "/helinav/rig/measured_currents";
    /// Rig: clocks and frame bookkeeping of a step, `std_msgs/Float64MultiArray`.
    pub const RIG_STATE: &str = "/helinav/rig/state";
    /// Rig (simulation only): ground truth for the metrics, `std_msgs/Float64MultiArray`.
    pub const RIG_TRUTH: &str = "/helinav/rig/truth";
    /// Sim time, `rosgraph_msgs/Clock`.
    pub const CLOCK: &str = "/clock";
}

/// QoS of the lockstep rig protocol: reliable, keep all, volatile (nothing may be dropped).
pub fn protocol_qos() -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::Wait(Duration::from_secs(5)))
        .history(History::KeepAll)
        .durability(Durability::Volatile)
}

/// QoS of the state topics (pose, plan, diagnostics, currents, goal, stop): reliable, keep
/// last 10, volatile (ROS 2's default profile).
pub fn state_qos() -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::DEFAULT)
        .history(History::KeepLast { depth: 10 })
        .durability(Durability::Volatile)
}

/// QoS of the map: reliable, keep last 1, transient local (a late subscriber gets the last
/// map, as from a ROS 2 map server).
pub fn map_qos() -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::DEFAULT)
        .history(History::KeepLast { depth: 1 })
        .durability(Durability::TransientLocal)
}

/// How a node reaches its peers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NetOptions {
    /// DDS domain (ROS_DOMAIN_ID), 0–232.
    pub domain_id: u16,
    /// Use and advertise only the loopback interface (127.0.0.1): no traffic leaves the
    /// machine (multicast joins and unicast locators on other interfaces are off).
    pub localhost_only: bool,
}

/// Why a ROS 2 entity could not be made or used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RosError {
    /// DDS or ros2-client refused (names the entity).
    #[error("ros: {0}")]
    Dds(String),
}

fn dds(what: &str, e: impl std::fmt::Debug) -> RosError {
    RosError::Dds(format!("{what}: {e:?}"))
}

/// A node named `name` in namespace `/helinav`.
pub fn make_node(name: &str, net: NetOptions) -> Result<Node, RosError> {
    if net.domain_id > 232 {
        return Err(RosError::Dds(format!(
            "domain id {} (ROS_DOMAIN_ID must be 0–232)",
            net.domain_id
        )));
    }
    let mut b = rustdds::DomainParticipantBuilder::new(net.domain_id);
    if net.localhost_only {
        b = b.with_only_networks([IpAddr::V4(Ipv4Addr::LOCALHOST)]);
    }
    let dp = b.build().map_err(|e| dds("domain participant", e))?;
    let ctx = Context::from_domain_participant(dp).map_err(|e| dds("context", e))?;
    let node_name = NodeName::new("/helinav", name).map_err(|e| dds("node name", e))?;
    ctx.new_node(node_name, NodeOptions::new().enable_rosout(false))
        .map_err(|e| dds("node", e))
}

/// The ros2-client type name of `M` (DDS type `package::msg::dds_::Type_`).
pub fn type_name<M: RosMessage>() -> MessageTypeName {
    let (package, ty) = M::DEF.package_and_type();
    MessageTypeName::new(package, ty)
}

/// A publisher of `M` on `topic` with `qos`.
pub fn publisher<M: RosMessage + 'static>(
    node: &mut Node,
    topic: &str,
    qos: &QosProfile,
) -> Result<Publisher<M>, RosError> {
    let name = Name::parse(topic).map_err(|e| dds(topic, e))?;
    let t = node
        .create_topic(&name, type_name::<M>(), qos)
        .map_err(|e| dds(topic, e))?;
    node.create_publisher::<M>(&t, Some(qos.clone()))
        .map_err(|e| dds(topic, e))
}

/// A subscription to `M` on `topic` with `qos`.
pub fn subscription<M: RosMessage + 'static>(
    node: &mut Node,
    topic: &str,
    qos: &QosProfile,
) -> Result<Subscription<M>, RosError> {
    let name = Name::parse(topic).map_err(|e| dds(topic, e))?;
    let t = node
        .create_topic(&name, type_name::<M>(), qos)
        .map_err(|e| dds(topic, e))?;
    node.create_subscription::<M>(&t, Some(qos.clone()))
        .map_err(|e| dds(topic, e))
}

/// Every message waiting on `sub` (a failed read of one sample is skipped: it names its
/// topic in `errors`).
pub fn drain<M: RosMessage + 'static>(sub: &Subscription<M>, errors: &mut Vec<String>) -> Vec<M> {
    let mut out = Vec::new();
    loop {
        match sub.take() {
            Ok(Some((m, _))) => out.push(m),
            Ok(None) => break,
            Err(e) => {
                errors.push(format!("{e:?}"));
                break;
            }
        }
    }
    out
}

/// Publishes, mapping the error.
pub fn send<M: RosMessage + 'static>(p: &Publisher<M>, m: M, topic: &str) -> Result<(), RosError> {
    p.publish(m).map_err(|e| dds(topic, e))
}
