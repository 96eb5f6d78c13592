//! CPU bakers (multi-threaded with rayon).

pub mod cone;
pub mod horizon;
pub mod max_mip;
pub mod normal;

/// Where a ray that reaches the edge of the map goes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Edges {
    /// Around the wrap: the map tiles.
    #[default]
    Wrap,
    /// The ray ends at the border.
    Clamp,
}
