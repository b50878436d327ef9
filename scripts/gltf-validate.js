// Validates a glTF file with the Khronos glTF validator (npm gltf-validator, which scripts/setup
// installs under target/gltf-validator): prints the counts and the first errors and warnings as
// JSON; exits 1 on any error or warning. Usage: node scripts/gltf-validate.js FILE.glb
const fs = require('fs');
const validator = require(process.env.PELAGE_GLTF_VALIDATOR_MODULE || 'gltf-validator');
const file = process.argv[2];
validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {maxIssues: 50})
  .then((r) => {
    const s = r.issues;
    console.log(JSON.stringify({errors: s.numErrors, warnings: s.numWarnings, infos: s.numInfos, messages: s.messages.filter(m => m.severity <= 1).slice(0, 10)}));
    process.exit(s.numErrors + s.numWarnings > 0 ? 1 : 0);
  })
  .catch((e) => { console.error(e); process.exit(2); });
