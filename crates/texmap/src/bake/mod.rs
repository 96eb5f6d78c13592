//! CPU bakers (multi-threaded with rayon).

pub mod at_load;
pub mod horizon;
pub mod normal;
