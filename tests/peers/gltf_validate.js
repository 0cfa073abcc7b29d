// Validates one .gltf or .glb with the Khronos glTF validator (npm gltf-validator, installed by
// tools/install-peers) and prints its report's counts and messages:
//   node gltf_validate.js VALIDATOR_DIR FILE
// Exit 0: no errors and no warnings (infos and hints are listed); 1: errors or warnings; 77: the
// validator is not installed (1 under CI=true).
'use strict';
const fs = require('fs');
const path = require('path');

const [validatorDir, file] = process.argv.slice(2);
let validator;
try {
  validator = require(path.join(validatorDir, 'node_modules', 'gltf-validator'));
} catch (e) {
  console.log('the Khronos glTF validator not installed (tools/install-peers installs it)');
  process.exit(process.env.CI === 'true' ? 1 : 77);
}

const full = path.resolve(file);
validator
  .validateBytes(new Uint8Array(fs.readFileSync(full)), {
    uri: path.basename(full),
    maxIssues: 0,
    // The .bin and the images beside the file.
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        fs.readFile(path.resolve(path.dirname(full), decodeURIComponent(uri)), (err, data) =>
          err ? reject(err.toString()) : resolve(new Uint8Array(data)));
      }),
  })
  .then((report) => {
    const issues = report.issues;
    console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
                `${issues.numInfos} infos, ${issues.numHints} hints`);
    const severities = ['error', 'warning', 'info', 'hint'];
    for (const m of issues.messages) {
      const severity = severities[m.severity] || String(m.severity);
      console.log(`  ${severity} ${m.code} ${m.pointer || ''}: ${m.message}`);
    }
    process.exit(issues.numErrors > 0 || issues.numWarnings > 0 ? 1 : 0);
  })
  .catch((e) => {
    console.log(`${file}: the validator failed: ${e}`);
    process.exit(1);
  });
