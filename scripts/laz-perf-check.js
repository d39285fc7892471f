// A by-hand check of LAZ files with an independent decoder: laz-perf (Hobu's
// LAZ implementation, compiled to WebAssembly, from the npm registry) reads
// each LAZ and its records are compared byte for byte with a LAS file of
// the same points (pbpr-batch convert writes both from one cloud).
//
//   npm install --prefix /tmp/lazperf laz-perf@0.0.7
//   NODE_PATH=/tmp/lazperf/node_modules node scripts/laz-perf-check.js A.laz A.las [B.laz B.las ...]
//
// Prints "same" or "DIFFERENT" a pair; exits 1 when any pair differs.
const { createLazPerf } = require('laz-perf');
const fs = require('fs');
(async () => {
  const L = await createLazPerf();
  let bad = 0;
  for (let a = 2; a + 1 < process.argv.length; a += 2) {
    const laz = fs.readFileSync(process.argv[a]), las = fs.readFileSync(process.argv[a + 1]);
    const ptr = L._malloc(laz.length); L.HEAPU8.set(laz, ptr);
    const z = new L.LASZip(); z.open(ptr, laz.length);
    const n = z.getCount(), len = z.getPointLength(), fmt = z.getPointFormat();
    const off = las.readUInt32LE(96), lasLen = las.readUInt16LE(105);
    const out = L._malloc(len);
    let diff = -1;
    for (let i = 0; i < n; ++i) {
      z.getPoint(out);
      const got = Buffer.from(L.HEAPU8.subarray(out, out + len));
      const want = las.subarray(off + i * lasLen, off + (i + 1) * lasLen);
      if (diff < 0 && !got.equals(want)) diff = i;
    }
    const lasCount = las[25] >= 4 ? Number(las.readBigUInt64LE(247)) : las.readUInt32LE(107);
    const ok = diff < 0 && n === lasCount && len === lasLen;
    if (!ok) bad++;
    console.log(`${ok ? 'same' : 'DIFFERENT'}: ${process.argv[a]} (format ${fmt}, ${n} points of ${len} bytes) vs ${process.argv[a+1]} (${lasCount} points)${diff >= 0 ? ', first difference at record ' + diff : ''}`);
    z.delete(); L._free(ptr); L._free(out);
  }
  process.exit(bad ? 1 : 0);
})();
