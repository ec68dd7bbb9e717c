// A content id for a file's bytes: the same bytes give the same id on every machine, so a link
// can name the file it started from and this browser (or the user who drops it) can match it.
// Two 32-bit lanes of a multiplicative hash (after MurmurHash3's mixing), 64 bits in all:
// enough to tell a user's files apart, and fast on large scans.

function mix(h: number): number {
  h ^= h >>> 16;
  h = Math.imul(h, 0x85ebca6b);
  h ^= h >>> 13;
  h = Math.imul(h, 0xc2b2ae35);
  return (h ^ (h >>> 16)) >>> 0;
}

export function contentId(bytes: Uint8Array): string {
  let a = 0x9747b28c ^ bytes.length;
  let b = 0x1b873593 ^ Math.imul(bytes.length, 31);
  const words = bytes.length >>> 2;
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  for (let i = 0; i < words; ++i) {
    const w = view.getUint32(4 * i, true);
    a = Math.imul(a ^ w, 0xcc9e2d51);
    a = (a << 13) | (a >>> 19);
    b = Math.imul(b ^ w, 0x1b873593) + 0xe6546b64;
    b = (b << 15) | (b >>> 17);
  }
  for (let i = 4 * words; i < bytes.length; ++i) {
    a = Math.imul(a ^ bytes[i], 0xcc9e2d51);
    b = Math.imul(b ^ bytes[i], 0x1b873593);
  }
  return (
    mix(a).toString(16).padStart(8, '0') +
    mix(b ^ a)
      .toString(16)
      .padStart(8, '0')
  );
}
