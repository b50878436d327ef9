//! The GPU test binary: golden images, fur behaviour and GPU skinning, all on one shared
//! device (`pelage_test::with_gpu`), one test at a time. Run by `pelage_test::harness`
//! (`harness = false`): without an adapter every test here is reported as ignored, and with
//! `CI=true` as failed.

mod basic;
mod characters;
mod dynamics;
mod fur;
mod groom;
mod herd;
mod lamps;
mod lighting;
mod lines;
mod profile;
mod raymarch;
mod scene;
mod skinning;
mod strands;

fn main() -> std::process::ExitCode {
    pelage_test::harness::run(
        pelage_test::harness::gpu_probe,
        &[
            basic::TESTS,
            characters::TESTS,
            dynamics::TESTS,
            fur::TESTS,
            groom::TESTS,
            herd::TESTS,
            lamps::TESTS,
            lighting::TESTS,
            lines::TESTS,
            profile::TESTS,
            raymarch::TESTS,
            scene::TESTS,
            skinning::TESTS,
            strands::TESTS,
        ],
    )
}
