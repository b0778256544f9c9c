// Runs the Khronos glTF validator (npm gltf-validator, its JS API validateBytes) on each .glb/.gltf
// given and prints the report's issue counts and every message. Exit status: 0 when every file has 0
// errors and 0 warnings, 1 when any has one, 2 on bad usage or a file the validator cannot read.
//   node tests/interop/validate.mjs FILE.glb [FILE2.glb ...] [--json]
import { readFile } from 'node:fs/promises';
import { basename } from 'node:path';
import validator from 'gltf-validator';

const args = process.argv.slice(2);
const json = args.includes('--json');
const files = args.filter((a) => a !== '--json');
if (files.length === 0) {
  console.error('usage: node validate.mjs FILE.glb [FILE2.glb ...] [--json]');
  process.exit(2);
}

const severities = ['error', 'warning', 'info', 'hint'];
let failed = false;
for (const file of files) {
  let bytes;
  try {
    bytes = new Uint8Array(await readFile(file));
  } catch (e) {
    console.error(`${file}: cannot read: ${e.message}`);
    process.exit(2);
  }
  let report;
  try {
    // maxIssues 0: no limit. External resources are refused: a clip is one self-contained .glb.
    report = await validator.validateBytes(bytes, {
      uri: basename(file),
      maxIssues: 0,
      externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri} not allowed`)),
    });
  } catch (e) {
    console.error(`${file}: the validator could not read it: ${e}`);
    process.exit(2);
  }
  const issues = report.issues;
  if (json) {
    console.log(JSON.stringify({ file, ...report }, null, 1));
  } else {
    console.log(`${file}: gltf-validator ${report.validatorVersion}: ${issues.numErrors} errors, ` +
                `${issues.numWarnings} warnings, ${issues.numInfos} infos, ${issues.numHints} hints`);
    for (const m of issues.messages)
      console.log(`  ${severities[m.severity] ?? m.severity} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  }
  if (issues.numErrors > 0 || issues.numWarnings > 0) failed = true;
}
process.exit(failed ? 1 : 0);
