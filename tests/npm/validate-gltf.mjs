// Validates glTF/GLB files with the Khronos glTF validator (npm gltf-validator); prints one
// line per file (errors, warnings, and the first messages) and exits 1 when any file has
// an error or a warning. Usage: node validate-gltf.mjs FILE...
import { readFile } from 'node:fs/promises';
import validator from 'gltf-validator';

let failed = 0;
for (const file of process.argv.slice(2)) {
  const bytes = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(bytes, {
    uri: file,
    externalResourceFunction: () => Promise.reject(new Error('external resources are not used')),
  });
  const { numErrors, numWarnings, numInfos, messages } = report.issues;
  console.log(`${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos`);
  for (const m of messages.filter((m) => m.severity <= 1).slice(0, 10))
    console.log(`  ${m.severity === 0 ? 'error' : 'warning'} ${m.code}: ${m.message} (${m.pointer ?? ''})`);
  if (numErrors > 0 || numWarnings > 0) failed = 1;
}
process.exit(failed);
