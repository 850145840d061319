#!/usr/bin/env node
// Converts a mesh from an npm package that exports { positions, cells } (the `bunny` and
// `teapot` packages, both public domain) into a Wavefront OBJ file.
//
//   npm pack bunny && tar xzf bunny-1.0.1.tgz
//   node assets/tools/npm_mesh_to_obj.js package/index.js "Stanford bunny" > assets/bunny.obj
const path = require("path");
const [, , modulePath, title] = process.argv;
if (!modulePath) {
  console.error("usage: npm_mesh_to_obj.js PACKAGE_MODULE.js [TITLE] > OUT.obj");
  process.exit(2);
}
const mesh = require(path.resolve(modulePath));
const lines = [`# ${title || modulePath}`, `# converted by assets/tools/npm_mesh_to_obj.js`,
  `# ${mesh.positions.length} vertices, ${mesh.cells.length} faces`];
for (const p of mesh.positions) lines.push(`v ${p[0]} ${p[1]} ${p[2]}`);
for (const c of mesh.cells) lines.push(`f ${c.map((i) => i + 1).join(" ")}`);
process.stdout.write(lines.join("\n") + "\n");
