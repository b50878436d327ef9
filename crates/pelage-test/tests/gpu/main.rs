//! The GPU test binary: golden images, fur behaviour and GPU skinning, all on one shared
//! device (`pelage_test::with_gpu`), one test at a time.

mod basic;
mod characters;
mod fur;
mod lines;
mod profile;
mod scene;
mod skinning;
