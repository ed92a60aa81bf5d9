// The fuzzers' random numbers: mulberry32 (small, seedable, good enough to pick mutations), and
// the helpers both fuzzers draw with.
export function rng(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

// int(n): 0..n-1; pick(xs): one element; chance(p): true with probability p.
export function drawing(rand) {
  const int = (n) => Math.floor(rand() * n);
  return { int, pick: (xs) => xs[int(xs.length)], chance: (p) => rand() < p };
}
