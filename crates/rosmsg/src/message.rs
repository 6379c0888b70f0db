//! What makes a Rust struct a ROS 2 message: its type name, its `.msg` definition (with the
//! definitions it depends on, as rosbag2 stores them in an MCAP schema of encoding
//! `ros2msg`) and its CDR encoding. The CDR is serde's: the struct's fields in declaration
//! order (the `.msg` order), each primitive aligned to its own size (1, 2, 4 or 8 bytes)
//! from the first byte after the 4-byte encapsulation header; strings as a `u32` length that
//! counts the terminating NUL, the bytes and the NUL; sequences (`Vec`) as a `u32` element
//! count and the elements; fixed-size arrays as the elements alone. ros2-client (through
//! RustDDS, with the same `cdr-encoding` crate) sends the live nodes' messages the same way.

use serde::Serialize;
use serde::de::DeserializeOwned;

/// The encapsulation header of a little-endian plain-CDR payload (`CDR_LE`).
pub const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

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
        let (pkg, ty) = self.package_and_type();
        format!("{pkg}/msg/{ty}")
    }

    /// The package and the type, e.g. (`std_msgs`, `Header`) (the DDS type name is
    /// `package::msg::dds_::Type_`).
    ///
    /// # Panics
    /// When [`MsgDef::name`] has no `/` (every definition of this crate has one).
    pub fn package_and_type(&self) -> (&'static str, &'static str) {
        self.name
            .split_once('/')
            .expect("a message name is package/Type")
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

/// A ROS 2 message (a plain value: cloned, printed): its definition and, through serde, its
/// CDR encoding.
pub trait RosMessage: Serialize + DeserializeOwned + Clone + std::fmt::Debug {
    /// The definition.
    const DEF: &'static MsgDef;

    /// The serialized message: the little-endian encapsulation header and the fields.
    fn to_cdr(&self) -> Vec<u8> {
        let mut out = CDR_LE_HEADER.to_vec();
        // Alignment counts from the first byte the serializer writes, after the header.
        cdr_encoding::to_writer::<_, byteorder::LittleEndian, _>(&mut out, self)
            .expect("CDR into a Vec cannot fail (every sequence has a known length)");
        out
    }
}
