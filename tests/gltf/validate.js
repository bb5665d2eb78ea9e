// Validates a .glb with the Khronos glTF validator (npm gltf-validator, installed by scripts/setup
// into .node/); prints the number of errors and warnings and the first messages as JSON.
const fs = require('fs');
const validator = require(require('path').join(__dirname, '../../.node/node_modules/gltf-validator'));
const data = new Uint8Array(fs.readFileSync(process.argv[2]));
validator.validateBytes(data, {maxIssues: 20}).then((report) => {
  console.log(JSON.stringify({errors: report.issues.numErrors, warnings: report.issues.numWarnings, messages: report.issues.messages.slice(0, 10), info: report.info && {animationCount: report.info.animationCount, nodeCount: report.info.nodeCount}}, null, 1));
}).catch((e) => { console.error(e); process.exit(1); });
