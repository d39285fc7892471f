// A by-hand check of COPC files with an independent reader: copc.js
// (Connor Manning's COPC reader for JavaScript, on laz-perf's WebAssembly
// decoder, from the npm registry) reads the info VLR, walks the hierarchy
// from the root page and decompresses every node; the records of all the
// nodes, sorted, are compared byte for byte with those of a LAS file of the
// same points (pbpr-batch convert writes both from one input, e.g.
// `convert builtin:scene -o s.copc.laz` and `convert builtin:scene -o s.las
// --point-format 7`), and every point is checked to lie in its node's cell.
//
//   npm install --prefix /tmp/copcjs copc@0.0.8
//   NODE_PATH=/tmp/copcjs/node_modules node scripts/copc-js-check.js A.copc.laz A.las [...]
//
// Prints "same" or "DIFFERENT" a pair; exits 1 when any pair differs.
const { Copc } = require('copc');
const fs = require('fs');

function sortedRecords(buffers, length) {
  const records = [];
  for (const b of buffers)
    for (let o = 0; o + length <= b.length; o += length) records.push(Buffer.from(b.subarray(o, o + length)));
  records.sort(Buffer.compare);
  return records;
}

async function nodesOf(file, copc) {
  const nodes = {};
  const pages = [copc.info.rootHierarchyPage];
  while (pages.length) {
    const sub = await Copc.loadHierarchyPage(file, pages.pop());
    Object.assign(nodes, sub.nodes);
    pages.push(...Object.values(sub.pages));
  }
  return nodes;
}

function outsideCell(copc, key, records, length) {
  const [d, x, y, z] = key.split('-').map(Number);
  const { cube } = copc.info, h = copc.header;
  const edge = (cube[3] - cube[0]) / 2 ** d, cell = [x, y, z];
  let outside = 0;
  for (const r of records) {
    for (let k = 0; k < 3; ++k) {
      const v = r.readInt32LE(4 * k) * h.scale[k] + h.offset[k];
      const lo = cube[k] + cell[k] * edge;
      if (v < lo - 1e-9 * edge || v > lo + edge + 1e-9 * edge) { ++outside; break; }
    }
  }
  return outside;
}

(async () => {
  let bad = 0;
  for (let a = 2; a + 1 < process.argv.length; a += 2) {
    const file = process.argv[a], las = fs.readFileSync(process.argv[a + 1]);
    const copc = await Copc.create(file);
    const length = copc.header.pointDataRecordLength;
    const nodes = await nodesOf(file, copc);
    const buffers = [];
    let outside = 0, count = 0;
    for (const [key, node] of Object.entries(nodes)) {
      if (!node || node.pointCount === 0) continue;
      const b = await Copc.loadPointDataBuffer(file, copc.header, node);
      buffers.push(b);
      count += node.pointCount;
      outside += outsideCell(copc, key, sortedRecords([b], length), length);
    }
    const got = sortedRecords(buffers, length);
    const off = las.readUInt32LE(96), lasLen = las.readUInt16LE(105);
    const want = sortedRecords([las.subarray(off, off + Number(las.readBigUInt64LE(247)) * lasLen)], lasLen);
    let diff = got.length === want.length && lasLen === length ? -1 : 0;
    for (let i = 0; diff < 0 && i < got.length; ++i) if (!got[i].equals(want[i])) diff = i;
    const ok = diff < 0 && outside === 0 && count === copc.header.pointCount;
    if (!ok) bad++;
    console.log(`${ok ? 'same' : 'DIFFERENT'}: ${file} (format ${copc.header.pointDataRecordFormat}, ` +
                `${Object.keys(nodes).length} nodes, ${got.length} points, ${outside} outside their cells) ` +
                `vs ${process.argv[a + 1]} (${want.length} points)` +
                (diff >= 0 ? `, first difference at sorted record ${diff}` : ''));
  }
  process.exit(bad ? 1 : 0);
})().catch((e) => { console.error(e); process.exit(1); });
