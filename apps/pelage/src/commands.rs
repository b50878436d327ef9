//! One module per subcommand.

pub mod adapters;
pub mod bake;
<<<<<<< HEAD
pub mod bench;
=======
pub mod export_creature;
>>>>>>> main
pub mod info;
pub mod pose;
pub mod render;
