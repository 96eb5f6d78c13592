//! What every technique descriptor, surface or shadow, says of itself.

/// A technique's name and the facts reports print about it.
#[derive(Debug)]
pub struct About {
    /// The stable command-line name.
    pub name: &'static str,
    /// One line for reports.
    pub description: &'static str,
    /// The paper the technique follows ("" for none).
    pub citation: &'static str,
    /// Per-pixel (or per-frame) cost, for reports.
    pub cost: &'static str,
    /// Where it breaks, for reports.
    pub artifacts: &'static str,
}

impl About {
    /// The fields as JSON members.
    pub fn to_json(&self) -> serde_json::Map<String, serde_json::Value> {
        let mut m = serde_json::Map::new();
        for (k, v) in [
            ("name", self.name),
            ("description", self.description),
            ("citation", self.citation),
            ("cost", self.cost),
            ("artifacts", self.artifacts),
        ] {
            m.insert(k.into(), v.into());
        }
        m
    }
}
