// A by-hand check of E57 files with an independent reader: web-e57 (the
// Rust e57 crate compiled to WebAssembly, from the npm registry) converts
// each file to XYZ text ("x y z [r g b]" a valid point, the pose applied,
// spherical coordinates converted, colour or else intensity as 0..255), and
// its lines are compared with the points the file was written from
// (pbpr_make_e57 --every-kind FILE.e57 RECORDS POINTS.txt writes both).
//
//   npm install --prefix /tmp/webe57 web-e57@1.2.0
//   WEB_E57=/tmp/webe57/node_modules/web-e57 node scripts/e57-web-check.mjs A.e57 A.txt [B.e57 B.txt ...]
//
// Coordinates must agree to 1e-9 of their size, colours to 1 in 255.
// Prints "same" or "DIFFERENT" a pair; exits 1 when any pair differs or a
// file is refused.
import { readFileSync } from 'fs';
import { join } from 'path';

const dir = process.env.WEB_E57 || '/tmp/webe57/node_modules/web-e57';
const bg = await import(join(dir, 'e57_bg.js'));
const { instance } = await WebAssembly.instantiate(readFileSync(join(dir, 'e57_bg.wasm')),
                                                   { './e57_bg.js': bg });
bg.__wbg_set_wasm(instance.exports);

const rows = (text) => text.split('\n').filter((l) => l.trim()).map((l) => l.trim().split(/\s+/).map(Number));

function firstDifference(got, want) {
  if (got.length !== want.length) return `${got.length} points read, ${want.length} written`;
  for (let i = 0; i < got.length; ++i) {
    const a = got[i], b = want[i];
    if (a.length !== b.length) return `point ${i}: ${a.length} values read, ${b.length} written`;
    for (let k = 0; k < a.length; ++k) {
      const tolerance = k < 3 ? 1e-9 * Math.max(1, Math.abs(b[k])) : 1;
      if (!(Math.abs(a[k] - b[k]) <= tolerance)) return `point ${i} value ${k}: read ${a[k]}, written ${b[k]}`;
    }
  }
  return null;
}

let bad = 0;
for (let a = 2; a + 1 < process.argv.length; a += 2) {
  const file = process.argv[a], expected = process.argv[a + 1];
  let diff;
  try {
    const xyz = bg.convertE57(new Uint8Array(readFileSync(file)), 'XYZ');
    diff = firstDifference(rows(typeof xyz === 'string' ? xyz : Buffer.from(xyz).toString()),
                           rows(readFileSync(expected, 'utf8')));
  } catch (e) {
    diff = `refused: ${e}`;
  }
  if (diff) bad++;
  console.log(`${diff ? 'DIFFERENT' : 'same'}: ${file} vs ${expected}${diff ? ': ' + diff : ''}`);
}
process.exit(bad ? 1 : 0);
