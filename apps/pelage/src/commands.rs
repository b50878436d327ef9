//! One module per subcommand.

pub mod adapters;
pub mod bake;
pub mod bench;
pub mod compare;
pub mod demo;
pub mod export_creature;
pub mod groom;
pub mod info;
pub mod pose;
pub mod read_curves;
pub mod render;
#[cfg(feature = "viewer")]
pub mod view;
