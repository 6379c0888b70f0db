//! What makes a Rust struct a ROS 2 message: its type name, its `.msg` definition (with the
//! definitions it depends on, as rosbag2 stores them in an MCAP schema of encoding
//! `ros2msg`) and its CDR encoding.

use crate::cdr::CdrWriter;

/// The `.msg` definition of one ROS 2 type.
#[derive(Debug, Clone, Copy)]
pub struct MsgDef {
    /// `package/Type`, e.g. `std_msgs/Header` (the name a `.msg` file uses for a field type).
    pub name: &'static str,
    /// The `.msg` text (fields with package-qualified types, no comments).
    pub text: &'static str,
    /// The types its fields use (directly).
    pub deps: &'static [&'static MsgDef],
}

/// The line that separates the dependent definitions in a `ros2msg` schema (80 `=`).
pub const SEPARATOR: &str =
    "================================================================================";

impl MsgDef {
    /// The ROS 2 type name an MCAP schema carries: `package/msg/Type`.
    pub fn schema_name(&self) -> String {
        match self.name.split_once('/') {
            Some((pkg, ty)) => format!("{pkg}/msg/{ty}"),
            None => self.name.to_string(),
        }
    }

    /// The full definition as rosbag2 writes it: this type's text, then every type it uses
    /// (transitively, each once, depth first), each after a [`SEPARATOR`] line and a
    /// `MSG: package/Type` line.
    pub fn full_text(&self) -> String {
        let mut seen: Vec<&'static str> = vec![self.name];
        let mut order: Vec<&'static MsgDef> = Vec::new();
        fn visit(
            d: &'static MsgDef,
            seen: &mut Vec<&'static str>,
            order: &mut Vec<&'static MsgDef>,
        ) {
            if seen.contains(&d.name) {
                return;
            }
            seen.push(d.name);
            order.push(d);
            for dep in d.deps {
                visit(dep, seen, order);
            }
        }
        for dep in self.deps {
            visit(dep, &mut seen, &mut order);
        }
        let mut out = self.text.trim_end().to_string();
        out.push('\n');
        for d in order {
            out.push_str(SEPARATOR);
            out.push('\n');
            out.push_str("MSG: ");
            out.push_str(d.name);
            out.push('\n');
            out.push_str(d.text.trim_end());
            out.push('\n');
        }
        out
    }
}

/// A ROS 2 message: its definition and its CDR encoding.
pub trait RosMessage {
    /// The definition.
    const DEF: &'static MsgDef;

    /// Writes the fields (no encapsulation header) into `w`.
    fn encode(&self, w: &mut CdrWriter);

    /// The serialized message: encapsulation header and fields.
    fn to_cdr(&self) -> Vec<u8> {
        let mut w = CdrWriter::new();
        self.encode(&mut w);
        w.finish()
    }
}
