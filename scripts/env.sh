# Sourced by the scripts: a private XDG_RUNTIME_DIR silences Mesa's warning about a missing one.
if [ -z "${XDG_RUNTIME_DIR:-}" ] || [ ! -d "${XDG_RUNTIME_DIR}" ]; then
  XDG_RUNTIME_DIR=$(mktemp -d "${TMPDIR:-/tmp}/pelage-xdg.XXXXXX")
  chmod 700 "$XDG_RUNTIME_DIR"
  export XDG_RUNTIME_DIR
fi
# The glTF validator scripts/setup installs, for the scene-export test.
if [ -d "$PWD/target/gltf-validator/node_modules/gltf-validator" ]; then
  export PELAGE_GLTF_VALIDATOR_MODULE="$PWD/target/gltf-validator/node_modules/gltf-validator"
fi
