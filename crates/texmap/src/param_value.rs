//! A technique parameter's value, shared by the surface and shadow
//! descriptors.

/// A parameter's value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamValue {
    U32(u32),
    F32(f32),
    Bool(bool),
}

impl std::fmt::Display for ParamValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ParamValue::U32(v) => write!(f, "{v}"),
            ParamValue::F32(v) => write!(f, "{v}"),
            ParamValue::Bool(v) => write!(f, "{v}"),
        }
    }
}

impl From<u32> for ParamValue {
    fn from(v: u32) -> Self {
        ParamValue::U32(v)
    }
}

impl From<f32> for ParamValue {
    fn from(v: f32) -> Self {
        ParamValue::F32(v)
    }
}

impl From<bool> for ParamValue {
    fn from(v: bool) -> Self {
        ParamValue::Bool(v)
    }
}

impl ParamValue {
    /// The value as a float (whole numbers and switches exactly), as a
    /// uniform block stores it.
    pub fn as_f32(self) -> f32 {
        match self {
            ParamValue::U32(v) => v as f32,
            ParamValue::F32(v) => v,
            ParamValue::Bool(v) => v as u32 as f32,
        }
    }

    /// The value as a whole number (floats truncated, switches 0 or 1).
    pub fn as_u32(self) -> u32 {
        match self {
            ParamValue::U32(v) => v,
            ParamValue::F32(v) => v as u32,
            ParamValue::Bool(v) => v as u32,
        }
    }
}
