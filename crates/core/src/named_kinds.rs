//! Named kinds declared once (issue #21): [`named_kinds!`](crate::named_kinds!) declares an
//! enum whose variants a scenario file and the command line name by a string (controller
//! kinds, planner kinds, ...), and every name is written once, beside its variant.
//!
//! From one declaration the macro makes the enum (serde (de)serialises each variant as its
//! name), `ALL` (every variant, in declaration order), `NAMES` (their names, for help texts and
//! the scenario key table: a [`param_table!`](crate::param_table!) key's `choices`),
//! `as_str`, `Display`, and `FromStr`, whose error names the scenario key and lists the names.
//!
//! ```
//! helinav_core::named_kinds! {
//!     /// A choice of fruit (scenario `basket.fruit`).
//!     #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
//!     pub enum Fruit for "basket.fruit", "fruit" {
//!         /// An apple.
//!         #[default]
//!         Apple = "apple",
//!         /// A blood orange.
//!         BloodOrange = "blood-orange",
//!     }
//! }
//! assert_eq!(Fruit::NAMES, ["apple", "blood-orange"]);
//! assert_eq!("blood-orange".parse::<Fruit>().unwrap(), Fruit::BloodOrange);
//! let e = "kiwi".parse::<Fruit>().unwrap_err();
//! assert_eq!(e.key, "basket.fruit");
//! assert_eq!(e.message, "unknown fruit `kiwi`; expected one of apple, blood-orange");
//! ```

/// Declares a named-kinds enum once; see the [module docs](mod@crate::named_kinds).
#[macro_export]
macro_rules! named_kinds {
    (
        $(#[$attr:meta])*
        $vis:vis enum $name:ident for $key:literal, $what:literal {
            $(
                $(#[$vattr:meta])*
                $variant:ident = $text:literal
            ),+ $(,)?
        }
    ) => {
        $(#[$attr])*
        #[derive(serde::Serialize, serde::Deserialize)]
        $vis enum $name {
            $(
                $(#[$vattr])*
                #[serde(rename = $text)]
                $variant,
            )+
        }

        impl $name {
            /// Every kind, in declaration order.
            pub const ALL: [$name; $crate::__count!($($variant)+)] = [$($name::$variant),+];

            /// The name of every kind, in declaration order (as [`Self::ALL`]).
            pub const NAMES: [&'static str; $crate::__count!($($variant)+)] = [$($text),+];

            /// The name a scenario file and the command line use.
            pub fn as_str(&self) -> &'static str {
                match self {
                    $($name::$variant => $text,)+
                }
            }
        }

        impl ::core::fmt::Display for $name {
            fn fmt(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                f.write_str(self.as_str())
            }
        }

        impl ::core::str::FromStr for $name {
            type Err = $crate::params::ParamError;
            fn from_str(s: &str) -> ::core::result::Result<Self, Self::Err> {
                $name::ALL
                    .into_iter()
                    .find(|k| k.as_str() == s)
                    .ok_or_else(|| {
                        $crate::params::ParamError::new(
                            $key,
                            format!(
                                concat!("unknown ", $what, " `{}`; expected one of {}"),
                                s,
                                $name::NAMES.join(", ")
                            ),
                        )
                    })
            }
        }
    };
}

/// The number of token trees given (internal to [`named_kinds!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __count {
    () => { 0usize };
    ($head:tt $($tail:tt)*) => { 1usize + $crate::__count!($($tail)*) };
}

#[cfg(test)]
mod tests {
    crate::named_kinds! {
        /// Kinds for the tests.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
        pub enum Kind for "section.kind", "kind" {
            /// First.
            First = "first",
            /// Second, the default.
            #[default]
            SecondOne = "second-one",
        }
    }

    #[test]
    fn names_parse_print_and_serialise_alike() {
        assert_eq!(Kind::ALL, [Kind::First, Kind::SecondOne]);
        assert_eq!(Kind::default(), Kind::SecondOne);
        for (k, n) in Kind::ALL.into_iter().zip(Kind::NAMES) {
            assert_eq!(k.as_str(), n);
            assert_eq!(k.to_string(), n);
            assert_eq!(n.parse::<Kind>().unwrap(), k);
            #[derive(serde::Serialize, serde::Deserialize, PartialEq, Debug)]
            struct Doc {
                kind: Kind,
            }
            let text = toml::to_string(&Doc { kind: k }).unwrap();
            assert_eq!(text.trim(), format!("kind = \"{n}\""));
            assert_eq!(toml::from_str::<Doc>(&text).unwrap(), Doc { kind: k });
        }
        let e = "third".parse::<Kind>().unwrap_err();
        assert_eq!(e.key, "section.kind");
        assert_eq!(
            e.message,
            "unknown kind `third`; expected one of first, second-one"
        );
    }
}
