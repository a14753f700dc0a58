// Decodes a whole LAZ file with laz-perf (the npm package "laz-perf", LASzip-compatible,
// compiled to WebAssembly) through its LASZip class, for io_laz_oracle_tests. Usage:
//   node lazperf_file_oracle.cjs <folder holding node_modules/laz-perf> <input.laz> <output>
// The output is: uint32 point count, uint32 point format, uint32 record length (as laz-perf
// reports them), then every decoded raw record, one after another.
'use strict';
const fs = require('fs');
const path = require('path');

async function main() {
  const [dir, input, output] = process.argv.slice(2);
  if (!dir || !input || !output) throw new Error('usage: lazperf_file_oracle.cjs <dir> <input.laz> <output>');
  const { createLazPerf } = require(path.join(path.resolve(dir), 'node_modules', 'laz-perf'));
  const lp = await createLazPerf();
  const data = fs.readFileSync(input);
  const file = lp._malloc(data.length);
  lp.HEAPU8.set(data, file);
  const laszip = new lp.LASZip();
  laszip.open(file, data.length);
  const count = laszip.getCount();
  const format = laszip.getPointFormat();
  const record = laszip.getPointLength();
  const head = Buffer.alloc(12);
  head.writeUInt32LE(count, 0);
  head.writeUInt32LE(format, 4);
  head.writeUInt32LE(record, 8);
  const out = Buffer.alloc(count * record);
  const point = lp._malloc(Math.max(record, 1));
  for (let i = 0; i < count; ++i) {
    laszip.getPoint(point);
    // HEAPU8 may be replaced when the heap grows: take it afresh for every point.
    Buffer.from(lp.HEAPU8.subarray(point, point + record)).copy(out, i * record);
  }
  laszip.delete();
  lp._free(point);
  lp._free(file);
  fs.writeFileSync(output, Buffer.concat([head, out]));
}

main().catch((e) => {
  console.error('lazperf_file_oracle: ' + String(e && e.stack ? e.stack : e));
  process.exit(1);
});
