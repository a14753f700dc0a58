// Decodes LAZ chunks with laz-perf (the npm package "laz-perf", LASzip-compatible, compiled to
// WebAssembly) for io_laz_layered_tests' optional oracle test. Usage:
//   node lazperf_chunk_oracle.cjs <folder holding node_modules/laz-perf> <input> <output>
// The input holds chunks one after another, each as: uint32 point format, uint32 record length,
// uint32 point count, uint32 byte size, the chunk's bytes. The output is every decoded record.
'use strict';
const fs = require('fs');
const path = require('path');

async function main() {
  const [dir, input, output] = process.argv.slice(2);
  const { createLazPerf } = require(path.join(path.resolve(dir), 'node_modules', 'laz-perf'));
  const lp = await createLazPerf();
  const data = fs.readFileSync(input);
  const parts = [];
  let at = 0;
  while (at < data.length) {
    const format = data.readUInt32LE(at), record = data.readUInt32LE(at + 4);
    const count = data.readUInt32LE(at + 8), size = data.readUInt32LE(at + 12);
    at += 16;
    const chunk = lp._malloc(size);
    lp.HEAPU8.set(data.subarray(at, at + size), chunk);
    at += size;
    const point = lp._malloc(record);
    const decoder = new lp.ChunkDecoder();
    decoder.open(format, record, chunk);
    const out = Buffer.alloc(count * record);
    for (let i = 0; i < count; ++i) {
      decoder.getPoint(point);
      Buffer.from(lp.HEAPU8.subarray(point, point + record)).copy(out, i * record);
    }
    decoder.delete();
    lp._free(point);
    lp._free(chunk);
    parts.push(out);
  }
  fs.writeFileSync(output, Buffer.concat(parts));
}

main().catch((e) => {
  console.error(String(e && e.stack ? e.stack : e));
  process.exit(1);
});
