// Validates GLB files with the Khronos glTF validator and writes a JSON
// summary: node validate-gltf.js OUT.json FILE.glb...
// Without the gltf-validator package (npm install --prefix DIR
// gltf-validator; NODE_PATH=DIR/node_modules) the summary says "skipped".
const fs = require('fs');
const [out, ...files] = process.argv.slice(2);
let validator = null;
try {
  validator = require('gltf-validator');
} catch (e) {
  validator = null;
}
(async () => {
  const summary = {files: {}};
  if (!validator) summary.skipped = 'gltf-validator not installed';
  for (const f of files) {
    if (!validator) continue;
    const r = await validator.validateBytes(new Uint8Array(fs.readFileSync(f)));
    summary.files[f.split('/').pop()] = {errors: r.issues.numErrors, warnings: r.issues.numWarnings};
  }
  fs.writeFileSync(out + '.tmp', JSON.stringify(summary, null, 1) + '\n');
  fs.renameSync(out + '.tmp', out);
})().catch(e => {
  console.error(String(e));
  process.exit(2);
});
