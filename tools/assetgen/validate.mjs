// Validates glTF files with the Khronos glTF validator (npm package gltf-validator), resolving
// external buffers next to each file. Prints one line per file and every message with severity
// error or warning; exits 1 when any file has an error.
//   node validate.mjs <validator package folder> <file>...
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const [packageDir, ...files] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(packageDir), 'index.js'));
const validator = require('gltf-validator');
const severities = ['error', 'warning', 'info', 'hint'];

let failed = false;
for (const file of files) {
  const folder = path.dirname(file);
  const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
    uri: path.basename(file),
    maxIssues: 100,
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        const resolved = path.resolve(folder, decodeURIComponent(uri));
        if (path.dirname(resolved) !== path.resolve(folder)) return reject(new Error('outside the folder'));
        fs.readFile(resolved, (err, data) => (err ? reject(err) : resolve(new Uint8Array(data))));
      }),
  });
  const issues = report.issues;
  console.log(`${path.basename(file)}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
              `${issues.numInfos} infos, ${issues.numHints} hints`);
  for (const m of issues.messages) {
    if (m.severity <= 1) console.log(`  ${severities[m.severity]} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  }
  if (issues.numErrors > 0) failed = true;
}
process.exit(failed ? 1 : 0);
