//! pelage-asset: files in and out. glTF 2.0 scenes become pelage-core types here, and textures
//! leave as PNG and KTX2. This is the only crate that names `gltf::` types; nothing here touches
//! the GPU. Fur presets ([`fur_preset`]) are resolved here too: they are files, or built-ins
//! embedded in the binary.

#![warn(missing_docs)]

pub mod fur_extension;
pub mod fur_output;
pub mod fur_preset;
pub mod gif;
pub mod glb_writer;
pub mod gltf;
pub mod groom_maps;
pub mod ktx2_writer;
pub mod output;
pub mod reference_scene;
pub mod scene_export;
