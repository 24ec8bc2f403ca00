// One glTF or GLB file through the Khronos glTF-Validator: prints one JSON line,
// {"errors": N, "codes": ["CODE@/pointer", ...]} (at most 8 codes). A file whose external
// resources are beside it. Run one process per file: the validator can crash on a hostile
// file (a stack overflow on deeply nested JSON), and the caller counts that as refused.
//   node validate_one.mjs VALIDATOR_DIR FILE
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [dir, file] = process.argv.slice(2, 4);
const validator = (await import(pathToFileURL(path.join(dir, 'node_modules/gltf-validator/index.js')))).default;
const resource = (uri) => new Promise((resolve, reject) => {
  try {
    resolve(new Uint8Array(fs.readFileSync(path.join(path.dirname(file), decodeURIComponent(uri)))));
  } catch (e) {
    reject(e);
  }
});
const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
  uri: path.basename(file), maxIssues: 100, externalResourceFunction: resource,
});
const errors = report.issues.messages.filter((m) => m.severity === 0);
console.log(JSON.stringify({ errors: report.issues.numErrors,
  codes: errors.slice(0, 8).map((m) => `${m.code}@${m.pointer ?? ''}`) }));
