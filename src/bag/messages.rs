//! The ROS 2 messages a bag holds for the suite, as serde structs, their CDR encoding and their
//! `ros2msg` schema texts (docs/deployment.md §1).
//!
//! A ROS 2 message in MCAP (`message_encoding = "cdr"`) is OMG CDR version 1 ("XCDR1", what the
//! ROS 2 middlewares write): a 4-byte encapsulation header (`00 01 00 00` little endian,
//! `00 00 00 00` big endian), then the fields in definition order, each primitive aligned to
//! its own size (float64 to 8) counted from the byte after the header; a string is a uint32
//! length that counts its terminating NUL, the bytes and the NUL; a sequence `T[]` is a uint32
//! count and the elements. `builtin_interfaces/Time` is int32 `sec` + uint32 `nanosec`.
//!
//! Writing goes through the `cdr` crate (serde). Reading goes through [`Cdr`], a small checked
//! decoder for the few layouts the import needs: every length is checked against the bytes
//! left before anything is allocated (a corrupt length is an error naming the field, not a
//! 4 GiB allocation), and a field that runs past the end says which field and how many bytes
//! it needed. The unit tests decode what `cdr` encodes, field for field.

use serde::{Deserialize, Serialize};

/// `builtin_interfaces/msg/Time`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Time {
    pub sec: i32,
    pub nanosec: u32,
}

impl Time {
    /// From nanoseconds since the epoch (0 ≤ ns < 2³¹ s).
    pub fn from_ns(ns: i64) -> Time {
        Time { sec: ns.div_euclid(1_000_000_000) as i32, nanosec: ns.rem_euclid(1_000_000_000) as u32 }
    }

    /// Nanoseconds since the epoch.
    pub fn ns(self) -> i64 {
        self.sec as i64 * 1_000_000_000 + self.nanosec as i64
    }
}

/// `std_msgs/msg/Header`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Header {
    pub stamp: Time,
    pub frame_id: String,
}

/// `sensor_msgs/msg/JointState`: all arrays as long as `name`, or empty.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct JointState {
    pub header: Header,
    pub name: Vec<String>,
    pub position: Vec<f64>,
    pub velocity: Vec<f64>,
    pub effort: Vec<f64>,
}

/// `geometry_msgs/msg/Vector3`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Vector3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// `geometry_msgs/msg/Wrench`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Wrench {
    pub force: Vector3,
    pub torque: Vector3,
}

/// `geometry_msgs/msg/WrenchStamped`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct WrenchStamped {
    pub header: Header,
    pub wrench: Wrench,
}

/// `std_msgs/msg/MultiArrayDimension`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MultiArrayDimension {
    pub label: String,
    pub size: u32,
    pub stride: u32,
}

/// `std_msgs/msg/MultiArrayLayout`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MultiArrayLayout {
    pub dim: Vec<MultiArrayDimension>,
    pub data_offset: u32,
}

/// `std_msgs/msg/Float64MultiArray` (also read: `Float32MultiArray`, widened to f64).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Float64MultiArray {
    pub layout: MultiArrayLayout,
    pub data: Vec<f64>,
}

/// `std_msgs/msg/Bool`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Bool {
    pub data: bool,
}

/// Schema names (the MCAP schema record's `name`, ROS 2's `pkg/msg/Type`).
pub mod names {
    pub const JOINT_STATE: &str = "sensor_msgs/msg/JointState";
    pub const WRENCH_STAMPED: &str = "geometry_msgs/msg/WrenchStamped";
    pub const FLOAT64_MULTI_ARRAY: &str = "std_msgs/msg/Float64MultiArray";
    pub const FLOAT32_MULTI_ARRAY: &str = "std_msgs/msg/Float32MultiArray";
    pub const BOOL: &str = "std_msgs/msg/Bool";
}

/// `pkg/Type` → `pkg/msg/Type` (some writers drop the `msg/`); anything else unchanged.
pub fn normalise_type(name: &str) -> String {
    let parts: Vec<&str> = name.split('/').collect();
    if parts.len() == 2 { format!("{}/msg/{}", parts[0], parts[1]) } else { name.to_string() }
}

const SEPARATOR: &str = "================================================================================";

fn with_deps(main: &str, deps: &[(&str, &str)]) -> String {
    let mut s = main.to_string();
    for (name, text) in deps {
        s += &format!("\n{SEPARATOR}\nMSG: {name}\n{text}");
    }
    s
}

const TIME_MSG: &str = "int32 sec\nuint32 nanosec\n";
const HEADER_MSG: &str = "builtin_interfaces/Time stamp\nstring frame_id\n";
const VECTOR3_MSG: &str = "float64 x\nfloat64 y\nfloat64 z\n";
const WRENCH_MSG: &str = "Vector3  force\nVector3  torque\n";

/// The `ros2msg` schema text of a message type this module writes: its `.msg` definition, then
/// each nested type's after a line of 80 `=` and `MSG: pkg/Type` (the rosbag2 MCAP layout, which
/// Foxglove and PlotJuggler parse).
pub fn schema_text(name: &str) -> Option<String> {
    Some(match name {
        names::WRENCH_STAMPED => with_deps(
            "std_msgs/Header header\nWrench wrench\n",
            &[
                ("std_msgs/Header", HEADER_MSG),
                ("builtin_interfaces/Time", TIME_MSG),
                ("geometry_msgs/Wrench", WRENCH_MSG),
                ("geometry_msgs/Vector3", VECTOR3_MSG),
            ],
        ),
        names::JOINT_STATE => with_deps(
            "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n",
            &[("std_msgs/Header", HEADER_MSG), ("builtin_interfaces/Time", TIME_MSG)],
        ),
        names::BOOL => "bool data\n".to_string(),
        names::FLOAT64_MULTI_ARRAY => with_deps(
            "MultiArrayLayout layout\nfloat64[] data\n",
            &[
                ("std_msgs/MultiArrayLayout", "MultiArrayDimension[] dim\nuint32 data_offset\n"),
                ("std_msgs/MultiArrayDimension", "string label\nuint32 size\nuint32 stride\n"),
            ],
        ),
        _ => return None,
    })
}

/// CDR little endian with its encapsulation header.
pub fn encode<T: Serialize>(msg: &T) -> Vec<u8> {
    // Serialising these plain structs into a Vec cannot fail (no size limit, no maps, no
    // unsupported types); an error here is a programming error.
    cdr::serialize::<_, _, cdr::CdrLe>(msg, cdr::Infinite).expect("CDR encoding of a ROS 2 message struct")
}

/// A checked CDR (XCDR1) reader over one message's bytes; errors are sentences naming the field.
pub struct Cdr<'a> {
    bytes: &'a [u8],
    pos: usize,
    little: bool,
}

type R<T> = std::result::Result<T, String>;

impl<'a> Cdr<'a> {
    /// Start after the 4-byte encapsulation header (plain CDR, either byte order).
    pub fn new(bytes: &'a [u8]) -> R<Cdr<'a>> {
        if bytes.len() < 4 {
            return Err(format!("the message has {} bytes; a CDR message starts with a 4-byte encapsulation header", bytes.len()));
        }
        let little = match (bytes[0], bytes[1]) {
            (0, 0) => false,
            (0, 1) => true,
            (a, b) => {
                return Err(format!(
                    "encapsulation {a:02x} {b:02x} is not plain CDR (00 00 big endian or 00 01 little endian); XCDR2 and parameter lists are not read"
                ))
            }
        };
        Ok(Cdr { bytes: &bytes[4..], pos: 0, little })
    }

    fn take(&mut self, n: usize, align: usize, field: &str) -> R<&'a [u8]> {
        let start = self.pos.div_ceil(align) * align;
        let end = start.checked_add(n).filter(|e| *e <= self.bytes.len()).ok_or_else(|| {
            format!("field `{field}` needs {n} bytes at offset {start}, but the message ends at {}", self.bytes.len())
        })?;
        self.pos = end;
        Ok(&self.bytes[start..end])
    }

    fn u32(&mut self, field: &str) -> R<u32> {
        let b: [u8; 4] = self.take(4, 4, field)?.try_into().map_err(|_| field.to_string())?;
        Ok(if self.little { u32::from_le_bytes(b) } else { u32::from_be_bytes(b) })
    }

    fn i32(&mut self, field: &str) -> R<i32> {
        self.u32(field).map(|v| v as i32)
    }

    fn f64(&mut self, field: &str) -> R<f64> {
        let b: [u8; 8] = self.take(8, 8, field)?.try_into().map_err(|_| field.to_string())?;
        Ok(if self.little { f64::from_le_bytes(b) } else { f64::from_be_bytes(b) })
    }

    fn f32(&mut self, field: &str) -> R<f32> {
        self.u32(field).map(f32::from_bits)
    }

    /// A sequence count, checked against the bytes left (each element needs at least `min_elem`).
    fn count(&mut self, field: &str, min_elem: usize) -> R<usize> {
        let n = self.u32(field)? as usize;
        let left = self.bytes.len() - self.pos;
        if n.saturating_mul(min_elem) > left {
            return Err(format!("field `{field}` claims {n} elements, but only {left} bytes are left in the message"));
        }
        Ok(n)
    }

    fn string(&mut self, field: &str) -> R<String> {
        let n = self.count(field, 1)?;
        let raw = self.take(n, 1, field)?;
        let raw = match raw.split_last() {
            Some((0, s)) => s,
            Some(_) => return Err(format!("field `{field}`: the string does not end with a NUL byte")),
            None => raw,
        };
        String::from_utf8(raw.to_vec()).map_err(|_| format!("field `{field}` is not UTF-8 text"))
    }

    fn f64s(&mut self, field: &str) -> R<Vec<f64>> {
        let n = self.count(field, 8)?;
        (0..n).map(|_| self.f64(field)).collect()
    }

    fn time(&mut self, field: &str) -> R<Time> {
        Ok(Time { sec: self.i32(&format!("{field}.sec"))?, nanosec: self.u32(&format!("{field}.nanosec"))? })
    }

    fn header(&mut self) -> R<Header> {
        Ok(Header { stamp: self.time("header.stamp")?, frame_id: self.string("header.frame_id")? })
    }

    fn vector3(&mut self, field: &str) -> R<Vector3> {
        Ok(Vector3 { x: self.f64(&format!("{field}.x"))?, y: self.f64(&format!("{field}.y"))?, z: self.f64(&format!("{field}.z"))? })
    }

    fn layout(&mut self) -> R<MultiArrayLayout> {
        let n = self.count("layout.dim", 12)?;
        let mut dim = Vec::with_capacity(n);
        for _ in 0..n {
            dim.push(MultiArrayDimension {
                label: self.string("layout.dim.label")?,
                size: self.u32("layout.dim.size")?,
                stride: self.u32("layout.dim.stride")?,
            });
        }
        Ok(MultiArrayLayout { dim, data_offset: self.u32("layout.data_offset")? })
    }
}

/// Decode a `sensor_msgs/msg/JointState`.
pub fn joint_state(bytes: &[u8]) -> R<JointState> {
    let mut c = Cdr::new(bytes)?;
    let header = c.header()?;
    let n = c.count("name", 5)?;
    let mut name = Vec::with_capacity(n);
    for _ in 0..n {
        name.push(c.string("name")?);
    }
    Ok(JointState { header, name, position: c.f64s("position")?, velocity: c.f64s("velocity")?, effort: c.f64s("effort")? })
}

/// Decode a `geometry_msgs/msg/WrenchStamped`.
pub fn wrench_stamped(bytes: &[u8]) -> R<WrenchStamped> {
    let mut c = Cdr::new(bytes)?;
    let header = c.header()?;
    let force = c.vector3("wrench.force")?;
    let torque = c.vector3("wrench.torque")?;
    Ok(WrenchStamped { header, wrench: Wrench { force, torque } })
}

/// Decode a `std_msgs/msg/Float64MultiArray`, or with `f32` a `Float32MultiArray` (widened).
pub fn multi_array(bytes: &[u8], f32: bool) -> R<Float64MultiArray> {
    let mut c = Cdr::new(bytes)?;
    let layout = c.layout()?;
    let data = if f32 {
        let n = c.count("data", 4)?;
        (0..n).map(|_| c.f32("data").map(f64::from)).collect::<R<Vec<f64>>>()?
    } else {
        c.f64s("data")?
    };
    Ok(Float64MultiArray { layout, data })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_checked_decoder_reads_what_the_cdr_crate_writes() {
        let js = JointState {
            header: Header { stamp: Time { sec: 1_700_000_000, nanosec: 123_456_789 }, frame_id: "base".into() },
            name: vec!["FR_h1".into(), "a".into(), "HL_k".into()],
            position: vec![0.1, 0.2, 0.3],
            velocity: vec![],
            effort: vec![-1.5, 2.25, 1e-300],
        };
        let bytes = encode(&js);
        assert_eq!(&bytes[..4], &[0, 1, 0, 0]);
        assert_eq!(joint_state(&bytes).unwrap(), js);
        assert_eq!(cdr::deserialize::<JointState>(&bytes).unwrap(), js);
        let w = WrenchStamped {
            header: Header { stamp: Time { sec: 5, nanosec: 7 }, frame_id: String::new() },
            wrench: Wrench { force: Vector3 { x: 1.0, y: 2.0, z: 3.5 }, torque: Vector3::default() },
        };
        assert_eq!(wrench_stamped(&encode(&w)).unwrap(), w);
        let a = Float64MultiArray {
            layout: MultiArrayLayout { dim: vec![MultiArrayDimension { label: "leg".into(), size: 4, stride: 4 }], data_offset: 0 },
            data: vec![1.0, 2.0, 3.0, 4.0],
        };
        assert_eq!(multi_array(&encode(&a), false).unwrap(), a);
        // big endian too
        let be = cdr::serialize::<_, _, cdr::CdrBe>(&w, cdr::Infinite).unwrap();
        assert_eq!(wrench_stamped(&be).unwrap(), w);
    }

    #[test]
    fn corrupt_messages_are_sentences_not_allocations() {
        let js = JointState { name: vec!["x".into()], effort: vec![1.0], ..Default::default() };
        let mut bytes = encode(&js);
        // the name count (after header: 8 bytes stamp + 4 length + 1 NUL + pad to 4 = 16)
        bytes[4 + 16..4 + 20].copy_from_slice(&u32::MAX.to_le_bytes());
        let e = joint_state(&bytes).unwrap_err();
        assert!(e.contains("field `name` claims 4294967295 elements"), "{e}");
        let e = joint_state(&encode(&js)[..30]).unwrap_err();
        assert!(e.contains("field `") && e.contains("message ends"), "{e}");
        assert!(Cdr::new(&[0, 9, 0, 0]).is_err());
        assert_eq!(normalise_type("sensor_msgs/JointState"), names::JOINT_STATE);
        assert!(schema_text(names::WRENCH_STAMPED).unwrap().contains("MSG: geometry_msgs/Vector3\nfloat64 x"));
    }
}
