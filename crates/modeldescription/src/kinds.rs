//! The enumerated attributes of a `ScalarVariable` (FMI 2.0 section 2.2.7) as types: one
//! definition, used by the runtime's generated tables, build.rs, the master and the `vifs`
//! command. Each reads and writes the XML's spelling; any other value is refused by name.

/// An enum whose variants are spelled in the XML as given, with `FromStr` refusing any other
/// spelling and `Display` writing the XML's.
macro_rules! xml_enum {
    ($(#[$meta:meta])* $name:ident, $what:literal { $($(#[$vmeta:meta])* $variant:ident = $xml:literal),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $name {
            $($(#[$vmeta])* $variant),+
        }

        impl $name {
            /// The spelling in the XML.
            pub const fn as_str(self) -> &'static str {
                match self {
                    $($name::$variant => $xml),+
                }
            }
        }

        impl std::str::FromStr for $name {
            type Err = String;
            fn from_str(text: &str) -> Result<Self, String> {
                match text {
                    $($xml => Ok($name::$variant),)+
                    other => Err(format!(
                        "unknown {} {other:?} (FMI 2.0 knows {})",
                        $what,
                        [$($xml),+].join(", ")
                    )),
                }
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}

xml_enum! {
    /// The base type of a variable: the element inside its `ScalarVariable`.
    VarType, "type element" {
        Real = "Real",
        Integer = "Integer",
        Boolean = "Boolean",
        String = "String",
    }
}

xml_enum! {
    Causality, "causality" {
        Parameter = "parameter",
        CalculatedParameter = "calculatedParameter",
        Input = "input",
        Output = "output",
        Local = "local",
        Independent = "independent",
    }
}

xml_enum! {
    Variability, "variability" {
        Constant = "constant",
        Fixed = "fixed",
        Tunable = "tunable",
        Discrete = "discrete",
        Continuous = "continuous",
    }
}

xml_enum! {
    Initial, "initial" {
        Exact = "exact",
        Approx = "approx",
        Calculated = "calculated",
    }
}

impl Initial {
    /// `exact` or `approx`: the variable has a start value, which may be set before
    /// initialization.
    pub fn has_start(self) -> bool {
        matches!(self, Initial::Exact | Initial::Approx)
    }

    /// `approx` or `calculated`: the unit computes the value in initialization mode (an
    /// initial unknown, where the variable is an output, a state or a derivative).
    pub fn is_computed(self) -> bool {
        matches!(self, Initial::Approx | Initial::Calculated)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_value_reads_back_from_its_spelling_and_another_is_named() {
        for c in [
            Causality::Parameter,
            Causality::CalculatedParameter,
            Causality::Independent,
        ] {
            assert_eq!(c.as_str().parse::<Causality>(), Ok(c));
        }
        assert_eq!("Boolean".parse::<VarType>(), Ok(VarType::Boolean));
        let refused = "outptu".parse::<Causality>().unwrap_err();
        assert!(
            refused.contains("unknown causality \"outptu\""),
            "{refused}"
        );
        assert!(
            "Continuous".parse::<Variability>().is_err(),
            "the XML's case only"
        );
    }
}
