//! Moving AI Lab benchmark files (Sturtevant 2012): `.map` grids and `.map.scen` problem lists,
//! read from the directory of docs/design.md §7 (`HELINAV_MOVINGAI_DIR`).
//!
//! `.map`: four header lines `type octile`, `height H`, `width W`, `map`, then `H` rows of exactly
//! `W` characters; `.`, `G`, `S` are passable, `@`, `O`, `T`, `W` blocked. A trailing `\r` is
//! stripped from every line (the street maps use CRLF). Row 0 of the file is the grid's row 0,
//! the top edge of the world (docs/design.md §2).

use crate::error::GridError;
use crate::grid::OccupancyGrid;
use std::path::Path;

/// One benchmark problem of a `.map.scen` file.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The problem's index: its line number counted from 0 after the `version` line (so the
    /// file line is `index + 2`).
    pub index: usize,
    /// Length bucket (grouping only).
    pub bucket: u32,
    /// Map name as written in the file (not a path in this repository).
    pub map: String,
    /// Map width the file states, cells.
    pub width: u32,
    /// Map height the file states, cells.
    pub height: u32,
    /// Start (x = column, y = row).
    pub start: (u32, u32),
    /// Goal (x = column, y = row).
    pub goal: (u32, u32),
    /// Optimal path cost in cells (orthogonal 1, diagonal √2, no corner cutting).
    pub optimal_length: f64,
}

impl Scenario {
    /// The benchmark's tolerance on `optimal_length`: max(1e-4, 5e-6·length) (the files print 6
    /// significant digits or 8 decimals).
    pub fn tolerance(&self) -> f64 {
        (5e-6 * self.optimal_length).max(1e-4)
    }

    /// True when `cost` matches the file's optimal length within [`Self::tolerance`].
    pub fn is_optimal(&self, cost: f64) -> bool {
        (cost - self.optimal_length).abs() <= self.tolerance()
    }
}

fn read_text(path: &Path) -> Result<String, GridError> {
    let bytes = helinav_core::regular_file::read_regular(path).map_err(|source| GridError::Io {
        file: path.display().to_string(),
        source,
    })?;
    String::from_utf8(bytes).map_err(|e| GridError::Parse {
        file: path.display().to_string(),
        line: 0,
        msg: format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
    })
}

/// Reads a Moving AI `.map` file into a grid with cells of `cell_um` µm.
pub fn read_movingai_map(path: impl AsRef<Path>, cell_um: f64) -> Result<OccupancyGrid, GridError> {
    let path = path.as_ref();
    let text = read_text(path)?;
    parse_movingai_map_named(&text, cell_um, &path.display().to_string())
}

/// Parses the text of a Moving AI `.map` file (errors name `<text>` as the file).
pub fn parse_movingai_map(text: &str, cell_um: f64) -> Result<OccupancyGrid, GridError> {
    parse_movingai_map_named(text, cell_um, "<text>")
}

fn header_number(
    file: &str,
    lineno: usize,
    line: Option<&str>,
    key: &str,
) -> Result<u32, GridError> {
    let line =
        line.ok_or_else(|| GridError::parse(file, lineno, format!("missing `{key} N` line")))?;
    let mut it = line.split_whitespace();
    match (it.next(), it.next(), it.next()) {
        (Some(k), Some(v), None) if k == key => v.parse::<u32>().map_err(|_| {
            GridError::parse(
                file,
                lineno,
                format!("`{key}` must be a positive integer, got `{v}`"),
            )
        }),
        _ => Err(GridError::parse(
            file,
            lineno,
            format!("expected `{key} N`, got `{line}`"),
        )),
    }
}

/// Parses `.map` text, naming `file` in errors.
pub fn parse_movingai_map_named(
    text: &str,
    cell_um: f64,
    file: &str,
) -> Result<OccupancyGrid, GridError> {
    let mut lines = text.split('\n').map(|l| l.strip_suffix('\r').unwrap_or(l));
    let l1 = lines.next().unwrap_or("");
    if l1.trim() != "type octile" {
        return Err(GridError::parse(
            file,
            1,
            format!("expected `type octile`, got `{l1}`"),
        ));
    }
    let height = header_number(file, 2, lines.next(), "height")?;
    let width = header_number(file, 3, lines.next(), "width")?;
    match lines.next() {
        Some(l) if l.trim() == "map" => {}
        Some(l) => {
            return Err(GridError::parse(
                file,
                4,
                format!("expected `map`, got `{l}`"),
            ));
        }
        None => return Err(GridError::parse(file, 4, "missing `map` line")),
    }
    if width == 0 || height == 0 {
        return Err(GridError::parse(
            file,
            if height == 0 { 2 } else { 3 },
            "map width and height must be at least 1",
        ));
    }
    // The header may declare anything: the size limit and the text's length are checked
    // before the grid is allocated (each row is `width` characters and a line break).
    crate::image_map::check_map_size(width, height).map_err(|m| GridError::parse(file, 2, m))?;
    if (text.len() as u64) < width as u64 * height as u64 {
        return Err(GridError::parse(
            file,
            2,
            format!(
                "the header declares {height} rows of {width} cells, but the file has only {} bytes",
                text.len()
            ),
        ));
    }
    let mut grid = OccupancyGrid::new(width, height, cell_um).map_err(|e| match e {
        GridError::BadArgument(m) => GridError::parse(file, 0, m),
        e => e,
    })?;
    for r in 0..height {
        let lineno = 5 + r as usize;
        let row = lines.next().ok_or_else(|| {
            GridError::parse(file, lineno, format!("map ends after {r} of {height} rows"))
        })?;
        let bytes = row.as_bytes();
        if bytes.len() != width as usize {
            return Err(GridError::parse(
                file,
                lineno,
                format!(
                    "row {r} has {} characters, expected width {width}",
                    row.chars().count()
                ),
            ));
        }
        for (c, &ch) in bytes.iter().enumerate() {
            let blocked = match ch {
                b'.' | b'G' | b'S' => false,
                b'@' | b'O' | b'T' | b'W' => true,
                _ => {
                    return Err(GridError::parse(
                        file,
                        lineno,
                        format!(
                            "column {}: unknown terrain character `{}` (expected one of . G S @ O T W)",
                            c + 1,
                            row[c..].chars().next().unwrap_or('?')
                        ),
                    ));
                }
            };
            if blocked {
                grid.set_blocked(c as u32, r, true);
            }
        }
    }
    for (k, rest) in lines.enumerate() {
        if !rest.trim().is_empty() {
            return Err(GridError::parse(
                file,
                5 + height as usize + k,
                format!("unexpected text after the {height} map rows"),
            ));
        }
    }
    Ok(grid)
}

/// Reads a Moving AI `.map.scen` file (`version 1`, then 9 tab-separated fields per line).
pub fn read_movingai_scen(path: impl AsRef<Path>) -> Result<Vec<Scenario>, GridError> {
    let path = path.as_ref();
    let text = read_text(path)?;
    parse_movingai_scen_named(&text, &path.display().to_string())
}

/// Parses the text of a `.map.scen` file (errors name `<text>` as the file).
pub fn parse_movingai_scen(text: &str) -> Result<Vec<Scenario>, GridError> {
    parse_movingai_scen_named(text, "<text>")
}

/// Parses `.map.scen` text, naming `file` in errors.
pub fn parse_movingai_scen_named(text: &str, file: &str) -> Result<Vec<Scenario>, GridError> {
    let mut lines = text.split('\n').map(|l| l.strip_suffix('\r').unwrap_or(l));
    let first = lines.next().unwrap_or("");
    let mut v = first.split_whitespace();
    match (v.next(), v.next(), v.next()) {
        (Some("version"), Some("1" | "1.0"), None) => {}
        (Some("version"), Some(v), None) => {
            return Err(GridError::parse(
                file,
                1,
                format!("unsupported scenario file version `{v}` (expected `version 1`)"),
            ));
        }
        _ => {
            return Err(GridError::parse(
                file,
                1,
                format!("expected `version N`, got `{first}`"),
            ));
        }
    }
    let mut out = Vec::new();
    for (k, line) in lines.enumerate() {
        let lineno = k + 2;
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split('\t').collect();
        if f.len() != 9 {
            return Err(GridError::parse(
                file,
                lineno,
                format!("expected 9 tab-separated fields, got {}", f.len()),
            ));
        }
        let int = |i: usize, name: &str| -> Result<u32, GridError> {
            f[i].trim().parse::<u32>().map_err(|_| {
                GridError::parse(
                    file,
                    lineno,
                    format!(
                        "field {} ({name}) must be a non-negative integer, got `{}`",
                        i + 1,
                        f[i]
                    ),
                )
            })
        };
        let bucket = int(0, "bucket")?;
        let width = int(2, "width")?;
        let height = int(3, "height")?;
        let start = (int(4, "start_x")?, int(5, "start_y")?);
        let goal = (int(6, "goal_x")?, int(7, "goal_y")?);
        let optimal_length: f64 = f[8].trim().parse().map_err(|_| {
            GridError::parse(
                file,
                lineno,
                format!("field 9 (optimal_length) must be a number, got `{}`", f[8]),
            )
        })?;
        if !(optimal_length.is_finite() && optimal_length >= 0.0) {
            return Err(GridError::parse(
                file,
                lineno,
                format!("optimal_length must be finite and ≥ 0, got {optimal_length}"),
            ));
        }
        for (name, (x, y)) in [("start", start), ("goal", goal)] {
            if x >= width || y >= height {
                return Err(GridError::parse(
                    file,
                    lineno,
                    format!("{name} ({x}, {y}) is outside the stated {width} × {height} map"),
                ));
            }
        }
        out.push(Scenario {
            index: lineno - 2,
            bucket,
            map: f[1].to_string(),
            width,
            height,
            start,
            goal,
            optimal_length,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_a_small_map_with_crlf() {
        let t = "type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n.@.\r\nT.G";
        let g = parse_movingai_map(t, 2.0).unwrap();
        assert_eq!((g.width, g.height), (3, 2));
        assert!(g.is_blocked(1, 0) && g.is_blocked(0, 1));
        assert!(!g.is_blocked(0, 0) && !g.is_blocked(2, 1));
        assert_eq!(g.count_blocked(), 2);
        assert_eq!(g.width_um(), 6.0);
    }

    #[test]
    fn errors_name_the_line() {
        let bad_row = "type octile\nheight 2\nwidth 3\nmap\n...\n..\n";
        match parse_movingai_map(bad_row, 1.0) {
            Err(GridError::Parse { line, .. }) => assert_eq!(line, 6),
            e => panic!("{e:?}"),
        }
        let bad_char = "type octile\nheight 1\nwidth 3\nmap\n.x.\n";
        match parse_movingai_map(bad_char, 1.0) {
            Err(GridError::Parse { line, msg, .. }) => {
                assert_eq!(line, 5);
                assert!(msg.contains("column 2"), "{msg}");
            }
            e => panic!("{e:?}"),
        }
        let swapped = "type octile\nwidth 3\nheight 1\nmap\n...\n";
        assert!(matches!(
            parse_movingai_map(swapped, 1.0),
            Err(GridError::Parse { line: 2, .. })
        ));
        let short = "type octile\nheight 3\nwidth 3\nmap\n...\n";
        assert!(matches!(
            parse_movingai_map(short, 1.0),
            Err(GridError::Parse { line: 6, .. })
        ));
        assert!(parse_movingai_map("", 1.0).is_err());
        assert!(parse_movingai_map("type octile\nheight 1\nwidth 1\nmap\n.\n", f64::NAN).is_err());
    }

    #[test]
    fn parses_scenarios_and_rejects_bad_lines() {
        let t = "version 1\n0\tmaps/a.map\t3\t2\t0\t0\t2\t1\t2.41421356\n";
        let s = parse_movingai_scen(t).unwrap();
        assert_eq!(s.len(), 1);
        assert_eq!(s[0].start, (0, 0));
        assert_eq!(s[0].goal, (2, 1));
        assert!(s[0].is_optimal(1.0 + 2f64.sqrt()));
        let bad = "version 1\n0\tm\t3\t2\t0\t0\t2\t1\t2.4\n0\tm\t3\t2\t0\t0\t2\tx\t1\n";
        assert!(matches!(
            parse_movingai_scen(bad),
            Err(GridError::Parse { line: 3, .. })
        ));
        let outside = "version 1\n0\tm\t3\t2\t0\t0\t3\t1\t2.4\n";
        assert!(matches!(
            parse_movingai_scen(outside),
            Err(GridError::Parse { line: 2, .. })
        ));
        assert!(parse_movingai_scen("0\tm\n").is_err());
    }
}
