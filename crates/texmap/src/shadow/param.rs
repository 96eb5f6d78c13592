//! Shadow-map parameters as data: a flag, a doc, a typed kind and where
//! the value lives. The command line's flags and help, the viewer's
//! controls, `info --json` and the range checks are all read from here.

use crate::param_value::ParamValue;
use crate::{Error, Result};

/// What values a parameter takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShadowParamKind {
    /// On or off.
    Bool,
    /// One of these whole numbers.
    Choice(&'static [u32]),
    /// A whole number in `min..=max`.
    Whole { min: u32, max: u32 },
    /// A texture side from `min` up to the device's limit.
    Size { min: u32 },
    /// A finite number in `[min, max]`, or `[min, max)` when `open_max`.
    Number { min: f32, max: f32, open_max: bool },
    /// One of these words; `numbered` also takes `word:ARG` with ARG a
    /// number in `[lo, hi]`.
    Words {
        words: &'static [&'static str],
        numbered: Option<Numbered>,
    },
}

/// A word of [`ShadowParamKind::Words`] that takes a number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Numbered {
    pub word: &'static str,
    /// The number's name in the range text (`LAMBDA`).
    pub arg: &'static str,
    pub lo: f32,
    pub hi: f32,
}

/// Where a parameter's value is kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    /// In the technique's filter ([`super::filters::ShadowFilter`]): the
    /// filter's own parameter, declared in its module alone.
    Filter,
    /// A field of [`super::ShadowSettings`] that every technique with
    /// this part shares (resolution, splits, warps, moment storage).
    Settings,
}

/// One shadow-map parameter: its flag, doc, kind, default and home.
#[derive(Debug)]
pub struct ShadowParam {
    pub flag: &'static str,
    pub doc: &'static str,
    pub kind: ShadowParamKind,
    /// The default, as the flag's text.
    pub default: &'static str,
    pub access: Access,
}

impl ShadowParam {
    /// The type `info --json` names: `bool`, `u32`, `f32` or `name`.
    pub fn type_name(&self) -> &'static str {
        match self.kind {
            ShadowParamKind::Bool => "bool",
            ShadowParamKind::Choice(_)
            | ShadowParamKind::Whole { .. }
            | ShadowParamKind::Size { .. } => "u32",
            ShadowParamKind::Number { .. } => "f32",
            ShadowParamKind::Words { .. } => "name",
        }
    }

    /// The values it takes, as help and reports write them ("1, 3, 5, 7",
    /// "[0, 1)", "1 to 8"); empty for a switch.
    pub fn range(&self) -> String {
        let num = |x: f32| format!("{x}");
        match self.kind {
            ShadowParamKind::Bool => String::new(),
            ShadowParamKind::Choice(c) => {
                c.iter().map(u32::to_string).collect::<Vec<_>>().join(", ")
            }
            ShadowParamKind::Whole { min, max } => format!("{min} to {max}"),
            ShadowParamKind::Size { min } => format!("{min} to the device's texture limit"),
            ShadowParamKind::Number { min, max, open_max } => {
                format!(
                    "[{}, {}{}",
                    num(min),
                    num(max),
                    if open_max { ")" } else { "]" }
                )
            }
            ShadowParamKind::Words { words, numbered } => {
                let mut s = words.join(", ");
                if let Some(n) = numbered {
                    s.push_str(&format!(
                        ", {}:{} ({} in [{}, {}])",
                        n.word,
                        n.arg,
                        n.arg,
                        num(n.lo),
                        num(n.hi)
                    ));
                }
                s
            }
        }
    }

    fn bad(&self, why: String) -> Error {
        Error::param(self.flag, why)
    }

    /// `text` as this parameter's value, checked against its kind: the
    /// typed value for switches and numbers, `None` for words (their
    /// setter parses them). Errors name the flag and the range.
    pub fn parse(&self, text: &str) -> Result<Option<ParamValue>> {
        let t = text.trim();
        let whole = || {
            t.parse::<u32>()
                .map_err(|_| self.bad(format!("'{t}' is not a whole number")))
        };
        let v = match self.kind {
            ShadowParamKind::Bool => ParamValue::Bool(
                t.parse()
                    .map_err(|_| self.bad(format!("'{t}' is not true or false")))?,
            ),
            ShadowParamKind::Choice(c) => {
                let v = whole()?;
                if !c.contains(&v) {
                    let items: Vec<String> = c.iter().map(u32::to_string).collect();
                    return Err(self.bad(format!("{v} is not {}", or_list(&items))));
                }
                ParamValue::U32(v)
            }
            ShadowParamKind::Whole { min, max } => {
                let v = whole()?;
                if !(min..=max).contains(&v) {
                    return Err(self.bad(format!("{v} is not in {min} to {max}")));
                }
                ParamValue::U32(v)
            }
            ShadowParamKind::Size { min } => {
                // The device's limit is checked where the map is made.
                let v = whole()?;
                if v < min {
                    return Err(self.bad(format!("{v} is not in {}", self.range())));
                }
                ParamValue::U32(v)
            }
            ShadowParamKind::Number { min, max, open_max } => {
                let v: f32 = t
                    .parse()
                    .map_err(|_| self.bad(format!("'{t}' is not a number")))?;
                let below_max = if open_max { v < max } else { v <= max };
                if !(v.is_finite() && v >= min && below_max) {
                    return Err(self.bad(format!("{v} is not in {}", self.range())));
                }
                ParamValue::F32(v)
            }
            ShadowParamKind::Words { .. } => return Ok(None),
        };
        Ok(Some(v))
    }

    /// The default as a typed value (`None` for words).
    pub fn default_value(&self) -> Option<ParamValue> {
        self.parse(self.default)
            .unwrap_or_else(|e| panic!("--{}'s default does not parse: {e}", self.flag))
    }

    /// Whether `v` is a value of this parameter.
    pub fn check(&self, v: ParamValue) -> Result<()> {
        self.parse(&v.to_string()).map(|_| ())
    }

    /// A JSON description for `info --json` and tools.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "flag": format!("--{}", self.flag), "type": self.type_name(), "default": self.default,
            "range": self.range(), "doc": self.doc,
        })
    }
}

/// `a, b or c`.
fn or_list(items: &[String]) -> String {
    match items.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::shadow::filters::{pcf::KERNEL, vsm::BLEED as AMOUNT};

    #[test]
    fn kinds_parse_their_values_and_refuse_others() {
        assert_eq!(KERNEL.parse("3").unwrap(), Some(ParamValue::U32(3)));
        assert_eq!(KERNEL.range(), "1, 3, 5, 7");
        let e = KERNEL.parse("2").unwrap_err().to_string();
        assert!(e.contains("2 is not 1, 3, 5 or 7"), "{e}");
        assert!(KERNEL.parse("x").is_err());
        assert_eq!(AMOUNT.parse("0").unwrap(), Some(ParamValue::F32(0.0)));
        assert!(AMOUNT.parse("1").is_err());
        assert!(AMOUNT.parse("NaN").is_err());
        assert_eq!(AMOUNT.range(), "[0, 1)");
        assert_eq!(AMOUNT.default_value(), Some(ParamValue::F32(0.2)));
    }

    #[test]
    fn sizes_refuse_sides_under_their_least() {
        use crate::shadow::descriptor::SHADOW_RES;
        assert_eq!(SHADOW_RES.parse("16").unwrap(), Some(ParamValue::U32(16)));
        let e = SHADOW_RES.parse("15").unwrap_err().to_string();
        assert!(
            e.contains("15 is not in 16 to the device's texture limit"),
            "{e}"
        );
    }
}
