//! pelage in a web page. [`viewer`] is the page's scene and controls, on any wgpu device; on
//! `wasm32` the browser glue (`web`, exported with wasm-bindgen) puts it on a canvas through
//! WebGPU. `scripts/web` builds the page into `out/web/`.

#![warn(missing_docs)]

pub mod viewer;

#[cfg(target_arch = "wasm32")]
mod web;
