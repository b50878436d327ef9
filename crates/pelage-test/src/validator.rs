//! The Khronos glTF validator (npm `gltf-validator`, installed by `scripts/setup`), run on a
//! file the tests wrote.

use std::path::Path;
use std::process::Command;

/// Runs the validator on `file` and panics unless it reports no error and no warning. Where
/// there is no validator (`PELAGE_GLTF_VALIDATOR_MODULE` unset) the check fails under CI and is
/// reported on stderr as not run elsewhere.
pub fn assert_valid_gltf(file: &Path) {
    let module = match std::env::var("PELAGE_GLTF_VALIDATOR_MODULE") {
        Ok(m) => m,
        Err(_) if crate::in_ci() => {
            panic!("no glTF validator (PELAGE_GLTF_VALIDATOR_MODULE; scripts/setup installs it)")
        }
        Err(_) => {
            eprintln!(
                "{} was not validated: no gltf-validator here (scripts/setup installs it)",
                file.display()
            );
            return;
        }
    };
    let script = crate::workspace_root().join("scripts/gltf-validate.js");
    let v = Command::new("node")
        .arg(script)
        .arg(file)
        .env("PELAGE_GLTF_VALIDATOR_MODULE", module)
        .output()
        .expect("node");
    let report = String::from_utf8_lossy(&v.stdout);
    assert!(
        v.status.success(),
        "the validator on {}: {report}{}",
        file.display(),
        String::from_utf8_lossy(&v.stderr)
    );
    assert!(
        report.contains("\"errors\":0") && report.contains("\"warnings\":0"),
        "{}: {report}",
        file.display()
    );
}
