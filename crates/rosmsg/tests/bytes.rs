//! Whole messages against byte strings computed by hand from the CDR rules (header
//! `00 01 00 00`, alignment from the first byte after it), the messages read back from their
//! bytes (what a subscriber does), and the `ros2msg` schema texts.

use helinav_rosmsg::message::SEPARATOR;
use helinav_rosmsg::*;

fn le32(v: u32) -> [u8; 4] {
    v.to_le_bytes()
}

#[test]
fn pose_stamped_bytes() {
    let m = PoseStamped {
        header: Header::new(1.5, "world"),
        pose: Pose {
            position: Point {
                x: 1.0,
                y: 2.0,
                z: 3.0,
            },
            orientation: Quaternion {
                x: 0.0,
                y: 0.0,
                z: 0.5,
                w: -0.25,
            },
        },
    };
    let mut want = vec![0, 1, 0, 0];
    want.extend([1, 0, 0, 0]); // sec 1
    want.extend([0x00, 0x65, 0xCD, 0x1D]); // nanosec 500 000 000 = 0x1DCD6500
    want.extend([6, 0, 0, 0]); // "world" + NUL
    want.extend(b"world\0");
    want.extend([0; 6]); // body offset 18 → 24 for the first float64
    for v in [1.0f64, 2.0, 3.0, 0.0, 0.0, 0.5, -0.25] {
        want.extend(v.to_le_bytes());
    }
    assert_eq!(m.to_cdr(), want);
    assert_eq!(want.len(), 4 + 24 + 56);
}

#[test]
fn float64_multi_array_bytes() {
    let m = Float64MultiArray::vector("coil", vec![1.0, -2.0]);
    let mut want = vec![0, 1, 0, 0];
    want.extend(le32(1)); // one dimension
    want.extend(le32(5)); // "coil" + NUL
    want.extend(b"coil\0");
    want.extend([0; 3]); // 13 → 16
    want.extend(le32(2)); // size
    want.extend(le32(2)); // stride
    want.extend(le32(0)); // data_offset
    want.extend(le32(2)); // two values, at 32 (already aligned)
    want.extend(1.0f64.to_le_bytes());
    want.extend((-2.0f64).to_le_bytes());
    assert_eq!(m.to_cdr(), want);
}

#[test]
fn image_bytes() {
    let m = Image {
        header: Header::new(0.0, "cam"),
        height: 1,
        width: 2,
        encoding: "mono8".into(),
        is_bigendian: 0,
        step: 2,
        data: vec![10, 20],
    };
    let mut want = vec![0, 1, 0, 0];
    want.extend(le32(0));
    want.extend(le32(0));
    want.extend(le32(4));
    want.extend(b"cam\0");
    want.extend(le32(1)); // height at 16
    want.extend(le32(2)); // width
    want.extend(le32(6)); // "mono8" + NUL at 24
    want.extend(b"mono8\0");
    want.push(0); // is_bigendian at 34
    want.push(0); // pad 35 → 36
    want.extend(le32(2)); // step
    want.extend(le32(2)); // two bytes of data
    want.extend([10, 20]);
    assert_eq!(m.to_cdr(), want);
}

#[test]
fn occupancy_grid_bytes() {
    let m = OccupancyGrid {
        header: Header::new(2.000000001, "w"),
        info: MapMetaData {
            map_load_time: Time { sec: 0, nanosec: 7 },
            resolution: 0.5,
            width: 3,
            height: 1,
            origin: Pose::default(),
        },
        data: vec![0, 100, -1],
    };
    let mut want = vec![0, 1, 0, 0];
    want.extend(le32(2));
    want.extend(le32(1)); // 2.000000001 s → 1 ns
    want.extend(le32(2));
    want.extend(b"w\0");
    want.extend([0, 0]); // 14 → 16
    want.extend(le32(0));
    want.extend(le32(7)); // map_load_time
    want.extend(0.5f32.to_le_bytes()); // 24
    want.extend(le32(3)); // width at 28
    want.extend(le32(1)); // height at 32
    want.extend([0; 4]); // 36 → 40 for the origin's first float64
    for v in [0.0f64, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0] {
        want.extend(v.to_le_bytes());
    }
    want.extend(le32(3)); // 96
    want.extend([0, 100, 0xFF]);
    assert_eq!(m.to_cdr(), want);
}

#[test]
fn path_and_string_bytes() {
    let p = Path {
        header: Header::new(0.0, ""),
        poses: vec![PoseStamped {
            header: Header::new(0.0, ""),
            pose: Pose {
                position: Point {
                    x: 0.25,
                    y: 0.0,
                    z: 0.0,
                },
                orientation: Quaternion::default(),
            },
        }],
    };
    let mut want = vec![0, 1, 0, 0];
    want.extend(le32(0));
    want.extend(le32(0));
    want.extend(le32(1));
    want.push(0); // "" is one NUL
    want.extend([0, 0, 0]); // 13 → 16
    want.extend(le32(1)); // one pose
    want.extend(le32(0));
    want.extend(le32(0));
    want.extend(le32(1));
    want.push(0); // offset 33
    want.extend([0; 7]); // 33 → 40
    for v in [0.25f64, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0] {
        want.extend(v.to_le_bytes());
    }
    assert_eq!(p.to_cdr(), want);
    let s = StringMsg {
        data: "track".into(),
    };
    let mut want = vec![0, 1, 0, 0, 6, 0, 0, 0];
    want.extend(b"track\0");
    assert_eq!(s.to_cdr(), want);
}

#[test]
fn camera_info_size() {
    // header(8 + 4 + 2 "c\0") = 14 → 16; height, width → 24; "" → 29; d: pad 32, count → 36;
    // k: pad 40, 72 bytes → 112; r → 184; p (96) → 280; binning → 288; roi 4×4 + bool → 305.
    let m = CameraInfo {
        header: Header::new(0.0, "c"),
        ..Default::default()
    };
    assert_eq!(m.to_cdr().len(), 4 + 305);
}

#[test]
fn empty_clock_and_diagnostics_bytes() {
    // std_msgs/Empty: the one dummy byte of ROS 2's IDL.
    assert_eq!(Empty::default().to_cdr(), vec![0, 1, 0, 0, 0]);
    let c = Clock {
        clock: Time { sec: 3, nanosec: 9 },
    };
    assert_eq!(c.to_cdr(), [&[0, 1, 0, 0][..], &le32(3), &le32(9)].concat());
    let d = DiagnosticArray {
        header: Header::new(0.0, ""),
        status: vec![DiagnosticStatus {
            level: 2,
            name: "n".into(),
            message: String::new(),
            hardware_id: "h".into(),
            values: vec![KeyValue {
                key: "k".into(),
                value: "v".into(),
            }],
        }],
    };
    let mut want = vec![0, 1, 0, 0];
    want.extend(le32(0));
    want.extend(le32(0));
    want.extend(le32(1));
    want.push(0); // "" at 12
    want.extend([0, 0, 0]); // 13 → 16
    want.extend(le32(1)); // one status
    want.push(2); // level at 20
    want.extend([0, 0, 0]); // 21 → 24
    want.extend(le32(2));
    want.extend(b"n\0"); // 28..30
    want.extend([0, 0]); // → 32
    want.extend(le32(1));
    want.push(0); // "" at 36
    want.extend([0, 0, 0]); // → 40
    want.extend(le32(2));
    want.extend(b"h\0"); // → 46
    want.extend([0, 0]); // → 48
    want.extend(le32(1)); // one key/value
    want.extend(le32(2));
    want.extend(b"k\0");
    want.extend([0, 0]); // → 60
    want.extend(le32(2));
    want.extend(b"v\0");
    assert_eq!(d.to_cdr(), want);
}

/// `m` read back from its CDR bytes (after the encapsulation header), as a subscriber does.
fn read_back<M: RosMessage>(m: &M) -> M {
    let b = m.to_cdr();
    assert_eq!(&b[..4], &CDR_LE_HEADER);
    let (back, n) = cdr_encoding::from_bytes::<M, byteorder::LittleEndian>(&b[4..]).unwrap();
    assert_eq!(n, b.len() - 4, "every byte read");
    back
}

#[test]
fn messages_read_back_from_their_bytes() {
    let header = Header::new(12.345678901, "world");
    let pose = PoseStamped {
        header: header.clone(),
        pose: Pose {
            position: Point {
                x: 1e-3,
                y: -2.5e-4,
                z: 0.0,
            },
            orientation: Quaternion::from_yaw(0.7),
        },
    };
    assert_eq!(read_back(&pose), pose);
    let path = Path {
        header: header.clone(),
        poses: vec![pose.clone(), pose.clone()],
    };
    assert_eq!(read_back(&path), path);
    let grid = OccupancyGrid {
        header: header.clone(),
        info: MapMetaData {
            map_load_time: header.stamp,
            resolution: 1e-5,
            width: 2,
            height: 2,
            origin: Pose::default(),
        },
        data: vec![0, 50, 100, -1],
    };
    assert_eq!(read_back(&grid), grid);
    let image = Image {
        header: header.clone(),
        height: 2,
        width: 3,
        encoding: "mono8".into(),
        is_bigendian: 0,
        step: 3,
        data: vec![1, 2, 3, 4, 5, 6],
    };
    assert_eq!(read_back(&image), image);
    let info = CameraInfo {
        header: header.clone(),
        height: 480,
        width: 640,
        d: vec![0.1, -0.2],
        k: std::array::from_fn(|i| i as f64),
        p: std::array::from_fn(|i| -(i as f64)),
        binning_x: 2,
        binning_y: 2,
        roi: RegionOfInterest {
            x_offset: 4,
            y_offset: 6,
            height: 8,
            width: 10,
            do_rectify: true,
        },
        ..Default::default()
    };
    assert_eq!(read_back(&info), info);
    let v = Float64MultiArray::vector("a,b", vec![1.0 / 3.0, f64::MIN_POSITIVE, -0.0]);
    let back = read_back(&v);
    assert_eq!(back, v);
    assert_eq!(back.data[2].to_bits(), (-0.0f64).to_bits());
    let s = StringMsg {
        data: "safe stop".into(),
    };
    assert_eq!(read_back(&s), s);
    let d = DiagnosticArray {
        header,
        status: vec![DiagnosticStatus {
            level: 1,
            name: "helinav/navigate".into(),
            values: vec![KeyValue {
                key: "mode".into(),
                value: "track".into(),
            }],
            ..Default::default()
        }],
    };
    assert_eq!(read_back(&d), d);
    assert_eq!(read_back(&Empty::default()), Empty::default());
}

#[test]
fn yaw_quaternion() {
    let q = Quaternion::from_yaw(std::f64::consts::FRAC_PI_2);
    let h = std::f64::consts::FRAC_PI_4;
    assert_eq!((q.x, q.y, q.z, q.w), (0.0, 0.0, h.sin(), h.cos()));
}

#[test]
fn time_rounding() {
    assert_eq!(
        Time::from_secs(3.25),
        Time {
            sec: 3,
            nanosec: 250_000_000
        }
    );
    assert_eq!(Time::from_secs(-1.0), Time::default());
    assert_eq!(Time::from_secs(f64::NAN), Time::default());
    assert_eq!(secs_to_nanos(0.0333), 33_300_000);
}

#[test]
fn schema_text_lists_each_dependency_once_depth_first() {
    let got = PoseStamped::DEF.full_text();
    let want = format!(
        "std_msgs/Header header\ngeometry_msgs/Pose pose\n\
         {SEPARATOR}\nMSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n\
         {SEPARATOR}\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n\
         {SEPARATOR}\nMSG: geometry_msgs/Pose\ngeometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n\
         {SEPARATOR}\nMSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n\
         {SEPARATOR}\nMSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"
    );
    assert_eq!(got, want);
    assert_eq!(SEPARATOR.len(), 80);
    // Path uses Header twice (directly and through PoseStamped): listed once.
    let path = Path::DEF.full_text();
    assert_eq!(path.matches("MSG: std_msgs/Header\n").count(), 1);
    assert_eq!(path.matches("MSG: ").count(), 6);
    assert_eq!(
        OccupancyGrid::DEF.schema_name(),
        "nav_msgs/msg/OccupancyGrid"
    );
    // DiagnosticArray: Header, Time, DiagnosticStatus, KeyValue.
    let diag = DiagnosticArray::DEF.full_text();
    assert_eq!(diag.matches("MSG: ").count(), 4);
    assert!(diag.contains("MSG: diagnostic_msgs/KeyValue\nstring key\nstring value\n"));
    assert_eq!(Clock::DEF.package_and_type(), ("rosgraph_msgs", "Clock"));
    assert_eq!(Empty::DEF.full_text(), "\n");
}
