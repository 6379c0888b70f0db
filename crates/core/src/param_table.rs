//! Scenario parameters declared once (issue #21): [`param_table!`](crate::param_table!)
//! declares one scenario section, and every key's name, type, default, unit, accepted range
//! and meaning is written in that one place.
//!
//! From one declaration the macro makes
//! - the struct, with the doc comments (plus a generated line with the unit, default and
//!   range) and `#[serde(default, deny_unknown_fields)]`;
//! - `impl Default` from the declared defaults;
//! - `check_ranges`, which tests every key against its declared range in declaration order
//!   (sub-tables recursively) and names the first key outside it ([`OutOfRange`]);
//! - `SECTION` (the dotted scenario section, e.g. `robot`, `vision.capture`) and `PARAMS`,
//!   the [`ParamSpec`] of every key: what `helinav scenarios --defaults` prints beside each
//!   key, and what any other reader of the key table (documentation, `--set`) reads.
//!
//! A crate's own `validate()` then keeps only the checks that involve several keys.
//!
//! ```
//! helinav_core::param_table! {
//!     /// Example section (`[example]`).
//!     #[derive(Debug, Clone, PartialEq)]
//!     pub struct Example in "example" {
//!         /// Body length.
//!         pub length_um: f64 = 75.0, "µm", range(x > 0.0);
//!         /// Tolerance, as a fraction.
//!         pub tol: f64 = 0.4, "fraction", range(0.0 < x <= 1.0);
//!         /// Frames to wait.
//!         pub frames: u32 = 3, "frames", range(1 <= x <= 30);
//!         /// On or off.
//!         pub enabled: bool = true, "";
//!     }
//! }
//! let d = Example::default();
//! assert_eq!(d.length_um, 75.0);
//! assert!(d.check_ranges().is_ok());
//! let bad = Example { tol: 0.0, ..d };
//! let e = bad.check_ranges().unwrap_err();
//! assert_eq!(e.key, "example.tol");
//! assert_eq!(e.message, "must be a finite number in (0, 1], got 0");
//! assert_eq!(Example::PARAMS[2].name(), "frames");
//! ```
//!
//! The field grammar: `/// meaning` doc lines, then optional `#[serde(...)]` attributes of the
//! field (e.g. `skip_serializing_if` for an optional key), then `pub NAME: TYPE = DEFAULT, UNIT` where
//! UNIT is a string (`""`: no unit) or the word `table` (a sub-table declared by its own
//! `param_table!`), then optional `, range(R)` and `, choices(NAMES)` (the accepted names of
//! an enum key, e.g. a [`named_kinds!`](crate::named_kinds!) enum's `NAMES`), then `;`.
//! R is one of `finite`, `x > A`, `x >= A`, `x < B`, `x <= B`, `A < x < B`, `A < x <= B`,
//! `A <= x < B`, `A <= x <= B` (A a literal, B any constant expression).

use crate::params::ParamError;
use std::fmt;

/// The values a numeric key accepts: an interval of the real line, each side open or closed
/// (±∞ for no bound). A floating-point value must also be finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Lower bound (−∞: none).
    pub lo: f64,
    /// The lower bound itself is excluded.
    pub lo_open: bool,
    /// Upper bound (+∞: none).
    pub hi: f64,
    /// The upper bound itself is excluded.
    pub hi_open: bool,
}

impl Range {
    /// Every finite number.
    pub const FINITE: Range = Range::new(f64::NEG_INFINITY, false, f64::INFINITY, false);

    /// The interval from `lo` to `hi`, each side open or closed.
    pub const fn new(lo: f64, lo_open: bool, hi: f64, hi_open: bool) -> Range {
        Range {
            lo,
            lo_open,
            hi,
            hi_open,
        }
    }

    /// Whether `v` lies in the interval (NaN never does).
    pub fn contains(&self, v: f64) -> bool {
        let above = if self.lo_open {
            v > self.lo
        } else {
            v >= self.lo
        };
        let below = if self.hi_open {
            v < self.hi
        } else {
            v <= self.hi
        };
        above && below
    }
}

/// `> 0`, `≥ 0`, `≤ 30`, `in (0, 1]`, `in [1, 300]`; empty for [`Range::FINITE`].
impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (lo, hi) = (self.lo > f64::NEG_INFINITY, self.hi < f64::INFINITY);
        match (lo, hi) {
            (false, false) => Ok(()),
            (true, false) => write!(f, "{} {}", if self.lo_open { ">" } else { "≥" }, self.lo),
            (false, true) => write!(f, "{} {}", if self.hi_open { "<" } else { "≤" }, self.hi),
            (true, true) => write!(
                f,
                "in {}{}, {}{}",
                if self.lo_open { '(' } else { '[' },
                self.lo,
                self.hi,
                if self.hi_open { ')' } else { ']' }
            ),
        }
    }
}

/// A value whose range can be checked: the numbers a scenario key holds.
pub trait RangeCheck {
    /// `Err(what is wrong)` when the value lies outside `range` (or is not finite).
    fn check_range(&self, range: &Range) -> Result<(), String>;
}

/// " > 0" (with its leading space), or nothing for [`Range::FINITE`].
fn spaced(range: &Range) -> String {
    let text = range.to_string();
    if text.is_empty() {
        text
    } else {
        format!(" {text}")
    }
}

impl RangeCheck for f64 {
    fn check_range(&self, range: &Range) -> Result<(), String> {
        if self.is_finite() && range.contains(*self) {
            Ok(())
        } else {
            Err(format!(
                "must be a finite number{}, got {self}",
                spaced(range)
            ))
        }
    }
}

macro_rules! integer_range_check {
    ($($t:ty),*) => {
        $(
            impl RangeCheck for $t {
                fn check_range(&self, range: &Range) -> Result<(), String> {
                    // Exact for every value below 2⁵³; larger ones stay larger than every
                    // bound a key declares.
                    if range.contains(*self as f64) {
                        Ok(())
                    } else {
                        Err(format!("must be {range}, got {self}"))
                    }
                }
            }
        )*
    };
}
integer_range_check!(u8, u32, u64, usize);

/// `None` is always accepted; `Some(v)` is checked like `v`.
impl<T: RangeCheck> RangeCheck for Option<T> {
    fn check_range(&self, range: &Range) -> Result<(), String> {
        self.as_ref().map_or(Ok(()), |v| v.check_range(range))
    }
}

/// Every element is checked like an `f64`.
impl<const N: usize> RangeCheck for [f64; N] {
    fn check_range(&self, range: &Range) -> Result<(), String> {
        if self.iter().all(|v| v.check_range(range).is_ok()) {
            Ok(())
        } else {
            Err(format!(
                "every element must be a finite number{}, got {self:?}",
                spaced(range)
            ))
        }
    }
}

/// One scenario key as its section declares it.
#[derive(Debug, Clone, Copy)]
pub struct ParamSpec {
    /// The dotted scenario key, e.g. `robot.length_um`, `vision.capture.scan_binning`.
    pub key: &'static str,
    /// Its unit (empty: none).
    pub unit: &'static str,
    /// Its meaning: the field's doc comment, one line per doc line.
    pub doc: &'static str,
    /// Its default, as the declaration writes it (`None`: the key has no default value and
    /// is absent from the printed defaults).
    pub default: &'static str,
    /// Its accepted range (`None`: any value of its type).
    pub range: Option<Range>,
    /// The names it accepts, for a key that names one of several kinds (else empty).
    pub choices: &'static [&'static str],
    /// The keys of the sub-table it is (else `None`).
    pub table: Option<&'static [ParamSpec]>,
    /// The key of another section whose value a scenario gives this key when the file does
    /// not write it (e.g. `camera.latency_frames` for `controller.latency_frames`), else
    /// `None`.
    pub default_from: Option<&'static str>,
}

impl ParamSpec {
    /// The key within its section: the last part of [`ParamSpec::key`].
    pub fn name(&self) -> &'static str {
        self.key.rsplit('.').next().unwrap_or(self.key)
    }

    /// The meaning on one line: the doc lines joined by spaces.
    pub fn meaning(&self) -> String {
        self.doc.split_whitespace().collect::<Vec<_>>().join(" ")
    }

    /// `checked` for every key of `specs` (sub-tables expanded in place, not listed
    /// themselves), in declaration order.
    pub fn for_each_key(specs: &'static [ParamSpec], checked: &mut impl FnMut(&'static ParamSpec)) {
        for s in specs {
            match s.table {
                Some(sub) => ParamSpec::for_each_key(sub, checked),
                None => checked(s),
            }
        }
    }
}

/// A section declared with [`param_table!`](crate::param_table!), for code over several
/// sections (the key table, tests); the same items are inherent on each section's struct.
pub trait ParamSection: Default {
    /// The dotted scenario section, e.g. `robot`, `vision.capture`.
    const SECTION: &'static str;
    /// Every key of the section, in declaration order.
    const PARAMS: &'static [ParamSpec];
    /// Checks every key against its declared range, naming the first one outside it.
    fn check_ranges(&self) -> Result<(), OutOfRange>;
}

/// A key whose value lies outside its declared range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {message}")]
pub struct OutOfRange {
    /// The dotted scenario key.
    pub key: &'static str,
    /// What is wrong with its value.
    pub message: String,
}

impl OutOfRange {
    /// The key after `section.` (the key as a crate that adds its section itself reports it);
    /// the whole key when it is not in `section`.
    pub fn key_in(&self, section: &str) -> &'static str {
        let key: &'static str = self.key;
        key.strip_prefix(section)
            .and_then(|k| k.strip_prefix('.'))
            .unwrap_or(key)
    }
}

impl From<OutOfRange> for ParamError {
    fn from(e: OutOfRange) -> Self {
        ParamError::new(e.key, e.message)
    }
}

/// Checks `value` of `key` against `range`: the [`param_table!`](crate::param_table!)
/// `check_ranges` of one key.
pub fn check_key<T: RangeCheck + ?Sized>(
    key: &'static str,
    value: &T,
    range: &Range,
) -> Result<(), OutOfRange> {
    value
        .check_range(range)
        .map_err(|message| OutOfRange { key, message })
}

/// Declares one scenario section once; see the [module docs](mod@crate::param_table).
#[macro_export]
macro_rules! param_table {
    (
        $(#[$attr:meta])*
        $vis:vis struct $name:ident in $section:literal {
            $(
                $(#[doc = $doc:literal])*
                $(#[serde($($serde:tt)*)])*
                $fvis:vis $field:ident : $ty:ty = $default:expr , $unit:tt
                $( , $opt:ident ( $($arg:tt)* ) )* ;
            )*
        }
    ) => {
        $(#[$attr])*
        #[derive(serde::Serialize, serde::Deserialize)]
        #[serde(default, deny_unknown_fields)]
        $vis struct $name {
            $(
                $(#[doc = $doc])*
                #[doc = ""]
                #[doc = $crate::__param_doc_line!($unit, $default; $($opt($($arg)*))*)]
                $(#[serde($($serde)*)])*
                $fvis $field: $ty,
            )*
        }

        impl ::core::default::Default for $name {
            fn default() -> Self {
                $name {
                    $($field: $default,)*
                }
            }
        }

        impl $name {
            /// The dotted scenario section these keys are in.
            pub const SECTION: &'static str = $section;

            /// Every key of the section, in declaration order.
            pub const PARAMS: &'static [$crate::param_table::ParamSpec] = &[
                $(
                    $crate::param_table::ParamSpec {
                        key: concat!($section, ".", stringify!($field)),
                        unit: $crate::__param_unit!($unit),
                        doc: concat!($($doc, "\n",)*),
                        default: stringify!($default),
                        range: $crate::__param_range!(@find $($opt($($arg)*))*),
                        choices: $crate::__param_choices!(@find $($opt($($arg)*))*),
                        table: $crate::__param_table!($unit, $ty),
                        default_from: $crate::__param_default_from!(@find $($opt($($arg)*))*),
                    },
                )*
            ];

            /// Checks every key against its declared range, in declaration order (sub-tables
            /// recursively), and names the first one outside it.
            pub fn check_ranges(
                &self,
            ) -> ::core::result::Result<(), $crate::param_table::OutOfRange> {
                $(
                    $crate::__param_check!(
                        self.$field, concat!($section, ".", stringify!($field)), $unit;
                        $($opt($($arg)*))*
                    );
                )*
                Ok(())
            }
        }

        impl $crate::param_table::ParamSection for $name {
            const SECTION: &'static str = $section;
            const PARAMS: &'static [$crate::param_table::ParamSpec] = <$name>::PARAMS;
            fn check_ranges(&self) -> ::core::result::Result<(), $crate::param_table::OutOfRange> {
                <$name>::check_ranges(self)
            }
        }
    };
}

/// The range of a `range(...)` option as a [`Range`] (internal to [`param_table!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __param_range {
    (@find) => { None };
    (@find range ($($r:tt)*) $($rest:tt)*) => { Some($crate::__param_range!($($r)*)) };
    (@find $other:ident ($($a:tt)*) $($rest:tt)*) => { $crate::__param_range!(@find $($rest)*) };
    (finite) => { $crate::param_table::Range::FINITE };
    (x > $lo:expr) => {
        $crate::param_table::Range::new(($lo) as f64, true, f64::INFINITY, false)
    };
    (x >= $lo:expr) => {
        $crate::param_table::Range::new(($lo) as f64, false, f64::INFINITY, false)
    };
    (x < $hi:expr) => {
        $crate::param_table::Range::new(f64::NEG_INFINITY, false, ($hi) as f64, true)
    };
    (x <= $hi:expr) => {
        $crate::param_table::Range::new(f64::NEG_INFINITY, false, ($hi) as f64, false)
    };
    ($lo:literal < x < $hi:expr) => {
        $crate::param_table::Range::new(($lo) as f64, true, ($hi) as f64, true)
    };
    ($lo:literal < x <= $hi:expr) => {
        $crate::param_table::Range::new(($lo) as f64, true, ($hi) as f64, false)
    };
    ($lo:literal <= x < $hi:expr) => {
        $crate::param_table::Range::new(($lo) as f64, false, ($hi) as f64, true)
    };
    ($lo:literal <= x <= $hi:expr) => {
        $crate::param_table::Range::new(($lo) as f64, false, ($hi) as f64, false)
    };
}

/// The key of a `default_from(...)` option (internal to [`param_table!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __param_default_from {
    (@find) => { None };
    (@find default_from ($key:literal) $($rest:tt)*) => { Some($key) };
    (@find $other:ident ($($a:tt)*) $($rest:tt)*) => {
        $crate::__param_default_from!(@find $($rest)*)
    };
}

/// The names of a `choices(...)` option (internal to [`param_table!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __param_choices {
    (@find) => { &[] };
    (@find choices ($names:expr) $($rest:tt)*) => { &$names };
    (@find $other:ident ($($a:tt)*) $($rest:tt)*) => { $crate::__param_choices!(@find $($rest)*) };
}

/// A field's unit: its string, or none for a sub-table (internal to [`param_table!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __param_unit {
    (table) => {
        ""
    };
    ($unit:literal) => {
        $unit
    };
}

/// A sub-table's keys, or `None` (internal to [`param_table!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __param_table {
    (table, $ty:ty) => {
        Some(<$ty>::PARAMS)
    };
    ($unit:literal, $ty:ty) => {
        None
    };
}

/// The generated doc line: unit, default and range (internal to [`param_table!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __param_doc_line {
    (table, $default:expr; $($opts:tt)*) => { "A sub-table (see its type)." };
    ("", $default:expr; $($opts:tt)*) => {
        concat!(
            "No unit. Default: `", stringify!($default), "`.",
            $crate::__param_doc_range!($($opts)*)
        )
    };
    ($unit:literal, $default:expr; $($opts:tt)*) => {
        concat!(
            "Unit: ", $unit, ". Default: `", stringify!($default), "`.",
            $crate::__param_doc_range!($($opts)*)
        )
    };
}

/// The range and `default_from` parts of the generated doc line (internal to
/// [`param_table!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __param_doc_range {
    () => { "" };
    (range ($($r:tt)*) $($rest:tt)*) => {
        concat!(" Accepted: `", stringify!($($r)*), "`.", $crate::__param_doc_range!($($rest)*))
    };
    (default_from ($key:literal) $($rest:tt)*) => {
        concat!(
            " A scenario that does not write it takes `", $key, "`.",
            $crate::__param_doc_range!($($rest)*)
        )
    };
    ($other:ident ($($a:tt)*) $($rest:tt)*) => { $crate::__param_doc_range!($($rest)*) };
}

/// The range check of one field (internal to [`param_table!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __param_check {
    ($v:expr, $key:expr, table; $($opts:tt)*) => { $v.check_ranges()? };
    ($v:expr, $key:expr, $unit:literal;) => { () };
    ($v:expr, $key:expr, $unit:literal; range ($($r:tt)*) $($rest:tt)*) => {
        $crate::param_table::check_key($key, &$v, &$crate::__param_range!($($r)*))?
    };
    ($v:expr, $key:expr, $unit:literal; $other:ident ($($a:tt)*) $($rest:tt)*) => {
        $crate::__param_check!($v, $key, $unit; $($rest)*)
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const MAX_FRAMES: u32 = 30;

    crate::param_table! {
        /// A sub-table for the tests.
        #[derive(Debug, Clone, PartialEq)]
        pub struct Inner in "outer.inner" {
            /// Count of things.
            pub count: usize = 2, "things", range(2 <= x <= 1000);
        }
    }

    crate::param_table! {
        /// A section for the tests.
        #[derive(Debug, Clone, PartialEq)]
        pub struct Outer in "outer" {
            /// A length.
            /// Second doc line.
            pub length_um: f64 = 75.0, "µm", range(x > 0.0);
            /// A tolerance.
            pub tol: f64 = 0.5, "fraction", range(0.0 <= x < 1.0);
            /// An angle.
            pub pitch_deg: f64 = 0.0, "deg", range(-89.0 <= x <= 89.0);
            /// Frames.
            pub frames: u32 = 1, "frames", range(0 <= x <= MAX_FRAMES);
            /// A cap.
            pub cap_hz: Option<f64> = None, "Hz", range(x > 0.0);
            /// A point.
            pub origin_um: [f64; 2] = [0.0, 0.0], "µm", range(finite);
            /// A switch.
            pub on: bool = true, "", choices(["on", "off"]), default_from("other.on");
            /// The sub-table.
            pub inner: Inner = Inner::default(), table;
            /// An optional key, absent from the serialised defaults.
            #[serde(skip_serializing_if = "Option::is_none")]
            pub extra: Option<u32> = None, "";
        }
    }

    #[test]
    fn defaults_table_and_serde_agree() {
        let d = Outer::default();
        assert_eq!(d.length_um, 75.0);
        assert_eq!(d.inner.count, 2);
        d.check_ranges().unwrap();
        assert_eq!(Outer::SECTION, "outer");
        assert_eq!(Inner::SECTION, "outer.inner");
        let names: Vec<&str> = Outer::PARAMS.iter().map(|p| p.name()).collect();
        assert_eq!(
            names,
            [
                "length_um",
                "tol",
                "pitch_deg",
                "frames",
                "cap_hz",
                "origin_um",
                "on",
                "inner",
                "extra"
            ]
        );
        assert_eq!(Outer::PARAMS[0].key, "outer.length_um");
        assert_eq!(Outer::PARAMS[0].unit, "µm");
        assert_eq!(Outer::PARAMS[0].meaning(), "A length. Second doc line.");
        assert_eq!(Outer::PARAMS[6].choices, ["on", "off"]);
        assert_eq!(Outer::PARAMS[6].default_from, Some("other.on"));
        assert_eq!(Outer::PARAMS[5].default_from, None);
        assert_eq!(Outer::PARAMS[7].table.unwrap()[0].key, "outer.inner.count");
        let mut keys = Vec::new();
        ParamSpec::for_each_key(Outer::PARAMS, &mut |p| keys.push(p.key));
        assert_eq!(keys.len(), 9);
        assert_eq!(keys[7], "outer.inner.count");
        assert_eq!(Outer::PARAMS[8].default, "None");
        // Missing keys take the defaults; unknown keys are an error.
        let p: Outer = toml::from_str("tol = 0.25\ninner = { count = 5 }").unwrap();
        assert_eq!(
            p,
            Outer {
                tol: 0.25,
                inner: Inner { count: 5 },
                ..d.clone()
            }
        );
        assert!(toml::from_str::<Outer>("tool = 0.25").is_err());
        assert!(toml::from_str::<Outer>("inner = { cont = 5 }").is_err());
        // The optional key (with its own serde attribute) reads when written.
        let p: Outer = toml::from_str("extra = 4").unwrap();
        assert_eq!(p.extra, Some(4));
    }

    #[test]
    fn ranges_print_as_intervals() {
        assert_eq!(
            Range::new(0.0, true, f64::INFINITY, false).to_string(),
            "> 0"
        );
        assert_eq!(
            Range::new(0.0, false, f64::INFINITY, false).to_string(),
            "≥ 0"
        );
        assert_eq!(
            Range::new(f64::NEG_INFINITY, false, 16.0, false).to_string(),
            "≤ 16"
        );
        assert_eq!(Range::new(0.0, true, 1.0, false).to_string(), "in (0, 1]");
        assert_eq!(
            Range::new(1.0, false, 300.0, true).to_string(),
            "in [1, 300)"
        );
        assert_eq!(Range::FINITE.to_string(), "");
    }

    #[test]
    fn the_first_key_out_of_range_is_named() {
        let bad = Outer {
            tol: 1.0,
            frames: 31,
            ..Outer::default()
        };
        let e = bad.check_ranges().unwrap_err();
        assert_eq!(e.key, "outer.tol");
        assert_eq!(e.message, "must be a finite number in [0, 1), got 1");
        assert_eq!(e.key_in("outer"), "tol");
        assert_eq!(e.key_in("other"), "outer.tol");
        let p: ParamError = e.into();
        assert_eq!(
            p.to_string(),
            "outer.tol: must be a finite number in [0, 1), got 1"
        );
        let e = Outer {
            frames: 31,
            ..Outer::default()
        }
        .check_ranges()
        .unwrap_err();
        assert_eq!(e.to_string(), "outer.frames: must be in [0, 30], got 31");
        let e = Outer {
            cap_hz: Some(0.0),
            ..Outer::default()
        }
        .check_ranges()
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "outer.cap_hz: must be a finite number > 0, got 0"
        );
        let e = Outer {
            origin_um: [1.0, f64::NAN],
            ..Outer::default()
        }
        .check_ranges()
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "outer.origin_um: every element must be a finite number, got [1.0, NaN]"
        );
        let e = Outer {
            inner: Inner { count: 1 },
            ..Outer::default()
        }
        .check_ranges()
        .unwrap_err();
        assert_eq!(e.key, "outer.inner.count");
        assert_eq!(e.key_in("outer"), "inner.count");
    }

    proptest! {
        /// Each declared range accepts exactly its interval: both sides of every bound, and
        /// non-finite floats never.
        #[test]
        fn a_range_accepts_exactly_its_interval(
            lo in -1e3f64..1e3,
            width in 1e-3f64..1e3,
            lo_open: bool,
            hi_open: bool,
            v in -3e3f64..3e3,
        ) {
            let hi = lo + width;
            let r = Range::new(lo, lo_open, hi, hi_open);
            let inside = (if lo_open { v > lo } else { v >= lo })
                && (if hi_open { v < hi } else { v <= hi });
            prop_assert_eq!(v.check_range(&r).is_ok(), inside);
            prop_assert_eq!(lo.check_range(&r).is_ok(), !lo_open);
            prop_assert_eq!(hi.check_range(&r).is_ok(), !hi_open);
            prop_assert!(lo.next_down().check_range(&r).is_err());
            prop_assert!(hi.next_up().check_range(&r).is_err());
            prop_assert!(lo.next_up().check_range(&r).is_ok());
            prop_assert!(hi.next_down().check_range(&r).is_ok());
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                prop_assert!(bad.check_range(&r).is_err());
                prop_assert!(bad.check_range(&Range::FINITE).is_err());
            }
        }
    }
}
