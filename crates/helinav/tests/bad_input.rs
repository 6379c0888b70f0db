//! Bad input, table-driven (docs/design.md §6): every reader and command of the `helinav`
//! binary, given one malformed, absurd or hostile input, exits with code 2, says on stderr
//! which file / line / key / option is wrong and what is wrong, never panics, and leaves
//! nothing behind (the working folder of the case holds exactly the files the case made).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A case's input: a file (name, bytes) written into its working folder first.
type File = (&'static str, Vec<u8>);

/// One bad input.
struct Case {
    /// What is bad (also names the case's working folder).
    name: &'static str,
    /// Files the case writes before running (relative to its working folder).
    files: Vec<File>,
    /// Folders the case makes before running (relative to its working folder).
    dirs: Vec<&'static str>,
    /// The command line after `helinav` (`@MAP` is maps/dish.map, absolute).
    args: Vec<String>,
    /// Every one of these must appear in stderr.
    expect: Vec<&'static str>,
}

fn case(name: &'static str, files: Vec<File>, args: &[&str], expect: &[&'static str]) -> Case {
    Case {
        name,
        files,
        dirs: Vec::new(),
        args: args.iter().map(|s| s.to_string()).collect(),
        expect: expect.to_vec(),
    }
}

/// A valid follow scenario with `extra` appended (TOML tables later in the text win only
/// where they do not repeat a key, so cases append whole new tables or keys).
fn scenario(top: &str, extra: &str) -> Vec<u8> {
    format!(
        "name = \"t\"\nduration_s = 5.0\n{top}\n[task]\nstart = [200.0, 630.0]\n\
         reference = {{ polyline = [[200.0, 660.0], [1600.0, 660.0]] }}\n{extra}\n"
    )
    .into_bytes()
}

fn sim(file: &'static str, text: Vec<u8>, expect: &[&'static str], name: &'static str) -> Case {
    case(
        name,
        vec![(file, text)],
        &["simulate", file, "--out", "out"],
        expect,
    )
}

/// A small gray PNG.
fn png(w: u32, h: u32) -> Vec<u8> {
    let img = image::GrayImage::from_fn(w, h, |x, y| image::Luma([((x * 7 + y * 3) % 256) as u8]));
    let mut buf = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut buf), image::ImageFormat::Png)
        .unwrap();
    buf
}

/// A PNG whose header declares `w × h` (CRC fixed) over a tiny image's data: a decompression
/// bomb's header.
fn png_declaring(w: u32, h: u32) -> Vec<u8> {
    let mut b = png(4, 4);
    // Signature (8), IHDR length (4), "IHDR" (4), then width and height.
    b[16..20].copy_from_slice(&w.to_be_bytes());
    b[20..24].copy_from_slice(&h.to_be_bytes());
    let crc = crc32fast::hash(&b[12..29]);
    b[29..33].copy_from_slice(&crc.to_be_bytes());
    b
}

const MAP_OK: &str = "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n";

fn plan_map(
    name: &'static str,
    file: &'static str,
    bytes: Vec<u8>,
    expect: &[&'static str],
) -> Case {
    case(
        name,
        vec![(file, bytes)],
        &[
            "plan",
            "--map",
            file,
            "--cell-um",
            "100",
            "--start",
            "50,50",
            "--goal",
            "350,250",
        ],
        expect,
    )
}

fn scen_line(map: &str, w: u32, h: u32) -> String {
    format!("0\t{map}\t{w}\t{h}\t0\t0\t3\t2\t3.82842712\n")
}

fn gridbench(name: &'static str, scen: String, expect: &[&'static str]) -> Case {
    case(
        name,
        vec![("a.map", MAP_OK.into()), ("a.map.scen", scen.into_bytes())],
        &["gridbench", "a.map", "a.map.scen"],
        expect,
    )
}

fn plan_args(name: &'static str, extra: &[&str], expect: &[&'static str]) -> Case {
    let mut args = vec![
        "plan",
        "--map",
        "@MAP",
        "--cell-um",
        "10",
        "--start",
        "150,150",
        "--goal",
        "1600,1150",
    ];
    args.extend_from_slice(extra);
    case(name, Vec::new(), &args, expect)
}

fn cases() -> Vec<Case> {
    let mut v = vec![
        // ---- scenario TOML ----
        sim("s.toml", b"name = \"t\"\n[robot\nlength_um = 1\n".to_vec(), &["s.toml:2"], "toml syntax"),
        sim(
            "s.toml",
            scenario("", "[camera]\nlatency_frame = 2\n"),
            &["s.toml:8", "latency_frame", "did you mean `camera.latency_frames`"],
            "unknown key with suggestion",
        ),
        sim(
            "s.toml",
            scenario("", "[robot]\nlength_um = \"long\"\n"),
            &["s.toml:8", "robot.length_um"],
            "wrong type",
        ),
        sim(
            "s.toml",
            scenario("", "[robot]\nwidth_um = nan\n"),
            &["s.toml:8", "robot.width_um", "finite"],
            "nan",
        ),
        sim(
            "s.toml",
            String::from_utf8(scenario("", "")).unwrap().replace("duration_s = 5.0", "duration_s = inf").into_bytes(),
            &["s.toml:2", "duration_s", "finite"],
            "infinite duration",
        ),
        sim(
            "s.toml",
            scenario("", "[robot]\nlength_um = -31.0\n"),
            &["s.toml:8", "robot.length_um"],
            "negative size",
        ),
        sim(
            "s.toml",
            scenario("", "[actuation]\nfield_mt = 40.0\n"),
            &["s.toml:8", "actuation.field_mt", "more than actuation.max_current_a = 5 A"],
            "field beyond the coils",
        ),
        sim(
            "s.toml",
            scenario("", "[robot]\nstep_out_hz = 1e30\n"),
            &["s.toml:8", "robot.step_out_hz", "more than the limit of 100 Hz"],
            "huge step-out frequency",
        ),
        sim(
            "s.toml",
            scenario("", "[robot]\nmax_yaw_rate_rad_s = 1e30\n"),
            &["s.toml:8", "robot.max_yaw_rate_rad_s", "1000"],
            "absurd yaw rate",
        ),
        sim(
            "s.toml",
            scenario("", "[robot]\nadvance_per_rev_um = 100.0\n"),
            &["s.toml:8", "robot.advance_per_rev_um", "one pitch per turn"],
            "helix advancing more than its length per turn",
        ),
        sim(
            "s.toml",
            b"name = \"t\"\nmode = \"navigate\"\n[task]\nstart = [100.0, 100.0]\ngoal = [800.0, 600.0]\n[replanner]\ninfluence_um = 1e30\n".to_vec(),
            &["s.toml:7", "replanner.influence_um", "4096 cells"],
            "repulsion reach beyond the world model",
        ),
        sim(
            "s.toml",
            scenario("", "[camera]\nbackground_level = 0.0\n"),
            &["camera.robot_level", "cannot see it"],
            "robot not darker than the background",
        ),
        sim(
            "s.toml",
            scenario("", "[robot]\nwidth_um = 1e-30\n"),
            &["robot.width_um", "speck"],
            "robot smaller than a pixel",
        ),
        sim(
            "s.toml",
            scenario("", "[vision]\nrobot_length_um = 1e30\n"),
            &["s.toml:8", "vision.robot_length_um", "every frame would be rejected"],
            "vision expects another robot",
        ),
        sim(
            "s.toml",
            scenario("", "[world]\nwidth_um = 0.0\n"),
            &["s.toml:8", "world.width_um"],
            "zero size",
        ),
        sim(
            "s.toml",
            b"name = \"t\"\n[task]\nstart = [200.0, 630.0, 7.0]\nreference = { polyline = [[200.0, 660.0], [1600.0, 660.0]] }\n".to_vec(),
            &["s.toml:3", "task.start", "3 elements, expected 2"],
            "extra array element",
        ),
        sim(
            "s.toml",
            b"name = \"t\"\n[task]\nstart = [200.0, 630.0]\nreference = { polyline = [[200.0, 660.0], [1600.0, 660.0, 1.0]] }\n".to_vec(),
            &["s.toml:4", "task.reference.polyline[1]", "3 elements"],
            "extra element in a nested array",
        ),
        sim(
            "s.toml",
            String::from_utf8(scenario("", "")).unwrap().replace("name = \"t\"", "name = \"..\"").into_bytes(),
            &["s.toml:1", "name", "not a folder name"],
            "name dot dot",
        ),
        sim(
            "s.toml",
            String::from_utf8(scenario("", "")).unwrap().replace("name = \"t\"", "name = \"a/b\"").into_bytes(),
            &["s.toml:1", "name", "path separators"],
            "name with slash",
        ),
        sim(
            "s.toml",
            String::from_utf8(scenario("", "")).unwrap().replace("start = [200.0, 630.0]", "start = [-5.0, 630.0]").into_bytes(),
            &["s.toml:5", "task.start[0]"],
            "start off the workspace",
        ),
        sim(
            "s.toml",
            b"name = \"t\"\nmode = \"navigate\"\n[world]\nobstacles = [ { circle = { center = [800.0, 600.0], radius = 100.0 } } ]\n[task]\nstart = [100.0, 100.0]\ngoal = [800.0, 600.0]\n".to_vec(),
            &["s.toml:7", "task.goal", "inside"],
            "goal inside an obstacle",
        ),
        sim(
            "s.toml",
            b"name = \"t\"\n[task]\nstart = [200.0, 630.0]\nreference = { polyline = [[200.0, 660.0]] }\n".to_vec(),
            &["s.toml:4", "task.reference.polyline", "at least 2 points"],
            "one-point reference",
        ),
        sim(
            "s.toml",
            b"name = \"t\"\n[task]\nstart = [200.0, 630.0]\nreference = { polyline = [[200.0, 660.0], [200.0, 660.0]] }\n".to_vec(),
            &["s.toml:4", "task.reference.polyline[1]", "repeats"],
            "repeated reference point",
        ),
        sim(
            "s.toml",
            b"name = \"t\"\n[task]\nstart = [200.0, 630.0]\nreference = { sine = { from = [150.0, 660.0], to = [1550.0, 660.0], amplitude_um = 10.0, periods = 1e12 } }\n".to_vec(),
            &["s.toml:4", "task.reference.sine.periods"],
            "sine with absurd periods",
        ),
        sim(
            "s.toml",
            scenario("", "[camera]\nlatency_frames = 1000\n"),
            &["s.toml:8", "camera.latency_frames"],
            "latency frames out of range",
        ),
        sim(
            "s.toml",
            String::from_utf8(scenario("", "")).unwrap().replace("duration_s = 5.0", "duration_s = 86000.0").into_bytes().into_iter().chain(b"[camera]\nfps = 5000.0\n".iter().copied()).collect(),
            &["s.toml:2", "duration_s", "frames"],
            "log too long",
        ),
        sim(
            "s.toml",
            scenario("", "[world]\nmap = { file = \"missing.map\", cell_um = 10.0 }\n"),
            &["missing.map"],
            "scenario map missing",
        ),
        sim(
            "s.toml",
            scenario("", "[world]\nobstacles = [ { circle = { center = [230.0, 630.0], radius = 20.0 } } ]\n"),
            &["task.start", "overlaps world.obstacles[0]"],
            "follow start on an obstacle",
        ),
        sim(
            "s.toml",
            scenario("mode = \"navigate\"", "goal = [1600.0, 1150.0]\n[world]\nobstacles = [ { rect = { min = [1550.0, 1100.0], max = [1650.0, 1200.0] } } ]\n"),
            &["task.goal", "inside world.obstacles[0]"],
            "navigate goal inside an obstacle",
        ),
        case(
            "navigate start on a map obstacle",
            vec![(
                "s.toml",
                format!(
                    "name = \"t\"\nmode = \"navigate\"\nduration_s = 5.0\n[world]\nmap = {{ file = \"{}\", cell_um = 10.0 }}\n[task]\nstart = [375.0, 1015.0]\ngoal = [1600.0, 1150.0]\n",
                    repo().join("maps/dish.map").display()
                )
                .into_bytes(),
            )],
            &["simulate", "s.toml", "--out", "out"],
            &["task.start", "overlaps map cell"],
        ),
        case("scenario missing", Vec::new(), &["simulate", "nothere.toml", "--out", "out"], &["nothere.toml", "cannot read"]),
        sim("s.toml", vec![0xff, 0xfe, 0x00, b'a'], &["s.toml"], "scenario not utf-8"),
        sim("s.toml", Vec::new(), &["s.toml", "task.reference"], "empty scenario"),
        // ---- Moving AI .map ----
        plan_map("map bad first line", "m.map", b"type hex\nheight 1\nwidth 1\nmap\n.\n".to_vec(), &["m.map:1", "type octile"]),
        plan_map(
            "map header bomb",
            "m.map",
            b"type octile\nheight 4000000\nwidth 4000000\nmap\n....\n".to_vec(),
            &["m.map:2", "exceeds the limit"],
        ),
        plan_map(
            "map header larger than the file",
            "m.map",
            b"type octile\nheight 2000\nwidth 2000\nmap\n....\n".to_vec(),
            &["m.map:2", "only"],
        ),
        plan_map("map short", "m.map", b"type octile\nheight 3\nwidth 4\nmap\n....\n....\n".to_vec(), &["m.map:7", "row 2"]),
        plan_map("map bad terrain", "m.map", b"type octile\nheight 1\nwidth 4\nmap\n..x.\n".to_vec(), &["m.map:5", "column 3"]),
        plan_map("map zero width", "m.map", b"type octile\nheight 1\nwidth 0\nmap\n\n".to_vec(), &["m.map:3", "at least 1"]),
        plan_map("map not utf-8", "m.map", vec![0xff, 0xfe, b'\n'], &["m.map", "UTF-8"]),
        plan_map("map empty", "m.map", Vec::new(), &["m.map:1"]),
        plan_map("map extra rows", "m.map", format!("{MAP_OK}@@@@\n").into_bytes(), &["m.map:8", "unexpected text"]),
        // ---- Moving AI .scen ----
        gridbench("scen version", format!("version 2\n{}", scen_line("a.map", 4, 3)), &["a.map.scen:1", "version"]),
        gridbench("scen empty", "version 1\n".into(), &["a.map.scen", "no scenario"]),
        gridbench("scen for another map", format!("version 1\n{}", scen_line("maps/b.map", 4, 3)), &["a.map.scen:2", "b.map"]),
        gridbench("scen wrong size", format!("version 1\n{}", scen_line("a.map", 5, 3)), &["a.map.scen:2", "5 × 3"]),
        gridbench("scen 8 fields", "version 1\n0\ta.map\t4\t3\t0\t0\t3\t2\n".into(), &["a.map.scen:2", "9 tab-separated fields"]),
        gridbench("scen start outside", "version 1\n0\ta.map\t4\t3\t9\t0\t3\t2\t3.8\n".into(), &["a.map.scen:2", "outside"]),
        gridbench("scen nan length", "version 1\n0\ta.map\t4\t3\t0\t0\t3\t2\tnan\n".into(), &["a.map.scen:2", "optimal_length"]),
        // ---- PNG / PGM maps ----
        plan_map("png bomb header", "m.png", png_declaring(1 << 20, 1 << 20), &["m.png", "exceeds the limit"]),
        plan_map("png truncated", "m.png", png(40, 30)[..60].to_vec(), &["m.png", "PNG"]),
        plan_map("pgm truncated", "m.pgm", b"P5 40 30 255\n\x00\x00\x00".to_vec(), &["m.pgm", "PGM"]),
        plan_map("pgm header bomb", "m.pgm", b"P2 60000 60000 255\n0 0 0\n".to_vec(), &["m.pgm", "exceeds the limit"]),
        plan_map("pgm declares more than it holds", "m.pgm", b"P2 4000 4000 255\n0 0 0\n".to_vec(), &["m.pgm", "only"]),
        plan_map("png that is text", "m.png", b"hello".to_vec(), &["m.png", "not a PNG"]),
        plan_map("unknown map format", "m.txt", b"hello".to_vec(), &["m.txt", "unknown map format"]),
        // ---- frame images for locate ----
        case("locate truncated png", vec![("f.png", png(64, 48)[..70].to_vec())], &["locate", "f.png"], &["f.png"]),
        case("locate empty file", vec![("f.png", Vec::new())], &["locate", "f.png"], &["f.png"]),
        case("locate png bomb", vec![("f.png", png_declaring(1 << 24, 1 << 24))], &["locate", "f.png"], &["f.png"]),
        case("locate pgm bomb", vec![("f.pgm", b"P5 100000 100000 255\n\x00".to_vec())], &["locate", "f.pgm"], &["f.pgm"]),
        case("locate negative pixel size", vec![("f.png", png(64, 48))], &["locate", "f.png", "--pixel-um", "-1"], &["--pixel-um"]),
        case("locate threshold 300", vec![("f.png", png(64, 48))], &["locate", "f.png", "--threshold", "300"], &["--threshold", "300"]),
        case("locate missing frame", Vec::new(), &["locate", "nothere.png"], &["nothere.png"]),
        // ---- command-line values ----
        plan_args("inflate 0", &["--inflate-um", "0"], &["--inflate-um", "half"]),
        plan_args("inflate negative", &["--inflate-um", "-5"], &["--inflate-um", "-5"]),
        plan_args("inflate huge", &["--inflate-um", "1e9"], &["--inflate-um"]),
        case(
            "cell negative",
            Vec::new(),
            &["plan", "--map", "@MAP", "--cell-um", "-1", "--start", "150,150", "--goal", "1600,1150"],
            &["--cell-um", "-1"],
        ),
        case(
            "cell tiny",
            Vec::new(),
            &["plan", "--map", "@MAP", "--cell-um", "1e-300", "--start", "150,150", "--goal", "1600,1150"],
            &["--cell-um", "0.01 to 1000"],
        ),
        case(
            "cell huge",
            Vec::new(),
            &["plan", "--map", "@MAP", "--cell-um", "1e20", "--start", "1.5e21,1.5e21", "--goal", "1.6e22,1.2e22"],
            &["--cell-um", "0.01 to 1000"],
        ),
        case(
            "cell nan",
            Vec::new(),
            &["plan", "--map", "@MAP", "--cell-um", "nan", "--start", "150,150", "--goal", "1600,1150"],
            &["--cell-um", "NaN"],
        ),
        sim(
            "s.toml",
            scenario("", "[world]\nmap = { file = \"m.map\", cell_um = 1e300 }\n"),
            &["s.toml", "world.map.cell_um"],
            "scenario map cell 1e300",
        ),
        sim(
            "s.toml",
            scenario("", "[world]\nmap = { file = \"m.map\", cell_um = 1e-6 }\n"),
            &["s.toml", "world.map.cell_um"],
            "scenario map cell 1e-6",
        ),
        case(
            "start three numbers",
            Vec::new(),
            &["plan", "--map", "@MAP", "--cell-um", "10", "--start", "1,2,3", "--goal", "1600,1150"],
            &["--start", "X,Y"],
        ),
        case(
            "start off map",
            Vec::new(),
            &["plan", "--map", "@MAP", "--cell-um", "10", "--start", "-150,150", "--goal", "1600,1150"],
            &["--start", "outside the map"],
        ),
        plan_args("sample dt zero", &["--sample-dt", "0"], &["--sample-dt"]),
        plan_args("sample dt tiny", &["--sample-dt", "1e-9"], &["--sample-dt", "limit"]),
        plan_args("unknown planner", &["--planner", "dijkstra"], &["--planner", "dijkstra"]),
        case(
            "compare sweep of a misspelt key",
            vec![("s.toml", scenario("", ""))],
            &["compare", "s.toml", "--seeds", "1", "--sweep", "disturbanc.scale=0,1"],
            &["--sweep", "disturbanc", "did you mean `disturbance`"],
        ),
        case("runs zero", vec![("s.toml", scenario("", ""))], &["montecarlo", "s.toml", "--runs", "0"], &["--runs"]),
        case(
            "nine bogus set keys (a 10⁹-point grid)",
            vec![("s.toml", scenario("", ""))],
            &[
                "montecarlo", "s.toml", "--runs", "1",
                "--set", "bogus0.x=0,1,2,3,4,5,6,7,8,9", "--set", "bogus1.x=0,1,2,3,4,5,6,7,8,9",
                "--set", "bogus2.x=0,1,2,3,4,5,6,7,8,9", "--set", "bogus3.x=0,1,2,3,4,5,6,7,8,9",
                "--set", "bogus4.x=0,1,2,3,4,5,6,7,8,9", "--set", "bogus5.x=0,1,2,3,4,5,6,7,8,9",
                "--set", "bogus6.x=0,1,2,3,4,5,6,7,8,9", "--set", "bogus7.x=0,1,2,3,4,5,6,7,8,9",
                "--set", "bogus8.x=0,1,2,3,4,5,6,7,8,9",
            ],
            &["bogus0", "unknown field"],
        ),
        case(
            "a 10⁹-point grid of valid keys",
            vec![("s.toml", scenario("", ""))],
            &[
                "montecarlo", "s.toml", "--runs", "1",
                "--set", "disturbance.scale=0,1,2,3,4,5,6,7,8,9", "--set", "seed=0,1,2,3,4,5,6,7,8,9",
                "--set", "robot.length_um=70,71,72,73,74,75,76,77,78,79",
                "--set", "robot.width_um=30,31,32,33,34,35,36,37,38,39",
                "--set", "duration_s=1,2,3,4,5,6,7,8,9,10",
                "--set", "camera.fps=20,21,22,23,24,25,26,27,28,29",
                "--set", "disturbance.drift_tau_s=1,2,3,4,5,6,7,8,9,10",
                "--set", "controller.kind=\"plos\",\"pid\",\"plos-pid\"",
                "--set", "camera.sensor=\"ideal\",\"vision\"",
            ],
            &["more than 10000 points"],
        ),
        case("figures runs 10^8", Vec::new(), &["figures", "--runs", "100000000", "--out", "o"], &["--runs", "100000"]),
        case("figures out a file", vec![("f.txt", b"x".to_vec())], &["figures", "--out", "f.txt", "--only", "line-errors"], &["f.txt", "not a folder"]),
        case("scenarios defaults and show", Vec::new(), &["scenarios", "--defaults", "--show", "curve"], &["--defaults", "--show"]),
        case("seeds repeated", vec![("s.toml", scenario("", ""))], &["compare", "s.toml", "--seeds", "1,1,1"], &["--seeds", "twice"]),
        case("seeds 2^64", vec![("s.toml", scenario("", ""))], &["compare", "s.toml", "--seeds", "1..=18446744073709551615"], &["--seeds", "at most"]),
        case("seeds 4e9", vec![("s.toml", scenario("", ""))], &["compare", "s.toml", "--seeds", "1..=4000000000"], &["--seeds", "at most"]),
        case("shard 10^12", vec![("s.toml", scenario("", ""))], &["montecarlo", "s.toml", "--runs", "2", "--shard", "1/1000000000000", "--out", "o"], &["--shard", "at most"]),
        case(
            "runs huge",
            vec![("s.toml", scenario("", ""))],
            &["montecarlo", "s.toml", "--runs", "18446744073709551615"],
            &["--runs"],
        ),
        case(
            "disturbance negative",
            vec![("s.toml", scenario("", ""))],
            &["simulate", "s.toml", "--disturbance-scale", "-1", "--out", "out"],
            &["--disturbance-scale", "-1"],
        ),
        case(
            "unknown controller",
            vec![("s.toml", scenario("", ""))],
            &["simulate", "s.toml", "--controller", "bangbang", "--out", "out"],
            &["--controller", "bangbang"],
        ),
        // ---- output paths ----
        case(
            "out is a file",
            vec![("s.toml", scenario("", "")), ("out", b"a file".to_vec())],
            &["simulate", "s.toml", "--out", "out"],
            &["out", "not a folder"],
        ),
        case(
            "out under a file",
            vec![("blocker", b"a file".to_vec())],
            &["plan", "--map", "@MAP", "--cell-um", "10", "--start", "150,150", "--goal", "1600,1150", "--out", "blocker/plot"],
            &["blocker"],
        ),
        case(
            "out is the working folder",
            vec![("s.toml", scenario("", ""))],
            &["simulate", "s.toml", "--out", "."],
            &["output folder"],
        ),
    ];
    let mut foreign = case(
        "out is a foreign folder",
        vec![
            ("s.toml", scenario("", "")),
            ("mine/notes.txt", b"keep me".to_vec()),
        ],
        &["simulate", "s.toml", "--out", "mine"],
        &["mine", "not written by helinav"],
    );
    foreign.dirs.push("mine");
    v.push(foreign);
    v
}

/// Every file and folder under `dir`, relative.
fn listing(dir: &Path) -> BTreeSet<PathBuf> {
    let mut out = BTreeSet::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            out.insert(p.strip_prefix(dir).unwrap().to_path_buf());
            if p.is_dir() {
                stack.push(p);
            }
        }
    }
    out
}

#[test]
fn every_bad_input_exits_2_names_the_problem_and_leaves_nothing() {
    let cases = cases();
    let names: BTreeSet<&str> = cases.iter().map(|c| c.name).collect();
    assert_eq!(names.len(), cases.len(), "case names are distinct");
    assert!(cases.len() >= 40, "{} cases", cases.len());
    eprintln!("{} bad inputs", cases.len());
    let root = std::env::temp_dir().join(format!("helinav-bad-input-{}", std::process::id()));
    let map = repo().join("maps/dish.map").canonicalize().unwrap();
    let mut failures = Vec::new();
    for (k, c) in cases.iter().enumerate() {
        let dir = root.join(format!("case{k:02}"));
        std::fs::create_dir_all(&dir).unwrap();
        for d in &c.dirs {
            std::fs::create_dir_all(dir.join(d)).unwrap();
        }
        for (name, bytes) in &c.files {
            std::fs::write(dir.join(name), bytes).unwrap();
        }
        let before = listing(&dir);
        let args: Vec<String> = c
            .args
            .iter()
            .map(|a| a.replace("@MAP", map.to_str().unwrap()))
            .collect();
        let o = Command::new(env!("CARGO_BIN_EXE_helinav"))
            .args(&args)
            .current_dir(&dir)
            .output()
            .expect("the helinav binary runs");
        let err = String::from_utf8_lossy(&o.stderr);
        let mut why = Vec::new();
        if o.status.code() != Some(2) {
            why.push(format!("exit {:?}, expected 2", o.status.code()));
        }
        if err.contains("panicked") {
            why.push("panicked".to_string());
        }
        for e in &c.expect {
            if !err.contains(e) {
                why.push(format!("stderr lacks `{e}`"));
            }
        }
        let after = listing(&dir);
        if after != before {
            let new: Vec<_> = after.difference(&before).collect();
            why.push(format!("left behind {new:?}"));
        }
        if !why.is_empty() {
            failures.push(format!(
                "[{}] {}: {}\n    stderr: {}",
                c.name,
                args.join(" "),
                why.join("; "),
                err.trim()
            ));
        }
    }
    let _ = std::fs::remove_dir_all(&root);
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

/// A FIFO (or a folder) where an input file is expected is refused at once (exit 2, naming the
/// path), never opened: opening a FIFO for reading waits for a writer that never comes.
#[cfg(unix)]
#[test]
fn fifos_and_folders_as_input_files_are_refused_without_waiting() {
    use std::time::{Duration, Instant};
    let dir = std::env::temp_dir().join(format!("helinav-fifo-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("folder.toml")).unwrap();
    for name in ["in.map", "in.png", "in.toml"] {
        let made = std::process::Command::new("mkfifo")
            .arg(dir.join(name))
            .status()
            .is_ok_and(|s| s.success());
        assert!(made, "mkfifo");
    }
    let shards = dir.join("shards");
    std::fs::create_dir_all(&shards).unwrap();
    let shard_fifo = shards.join("shard-1-of-1.json");
    assert!(
        std::process::Command::new("mkfifo")
            .arg(&shard_fifo)
            .status()
            .is_ok_and(|s| s.success())
    );
    let cases: Vec<Vec<String>> = vec![
        vec![
            "plan",
            "--map",
            "in.map",
            "--cell-um",
            "5",
            "--start",
            "150,150",
            "--goal",
            "1600,1150",
        ],
        vec![
            "plan",
            "--map",
            "in.png",
            "--cell-um",
            "5",
            "--start",
            "150,150",
            "--goal",
            "1600,1150",
        ],
        vec!["simulate", "in.toml", "--out", "o"],
        vec!["montecarlo", "in.toml", "--runs", "2"],
        vec!["compare", "in.toml", "--seeds", "1,2"],
        vec![
            "compare",
            "in.toml",
            "--seeds",
            "1,2",
            "--sweep",
            "disturbance.scale=0,1",
        ],
        vec!["locate", "in.png"],
        vec!["merge", shards.to_str().unwrap()],
        vec![
            "simulate",
            dir.join("folder.toml").to_str().unwrap(),
            "--out",
            "o",
        ],
    ]
    .into_iter()
    .map(|v| v.into_iter().map(String::from).collect())
    .collect();
    for args in cases {
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_helinav"))
            .args(&args)
            .current_dir(&dir)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let t0 = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            if t0.elapsed() > Duration::from_secs(30) {
                let _ = child.kill();
                panic!("{args:?}: still waiting after 30 s");
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        let mut err = String::new();
        std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
        assert_eq!(status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("FIFO") || err.contains("folder"),
            "{args:?}: {err}"
        );
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
