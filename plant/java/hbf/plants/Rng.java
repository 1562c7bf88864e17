package hbf.plants;

/**
 * hbf's pseudo-random generator, bit for bit as common/random.h has it:
 * xoshiro256** seeded through splitmix64. A plant that draws its start
 * states with it from the run seed starts every episode where hbf's own
 * environment of the same name would, so a run against the plant can be
 * compared with a run against the built-in environment.
 *
 * <p>C++ computes on uint64_t; Java's long has the same 64 bits and wraps
 * the same way under +, *, ^ and <<. Only the shifts to the right differ:
 * {@code >>>} (unsigned) is C++'s {@code >>} on an unsigned word.
 */
public final class Rng {
  private final long[] state = new long[4];

  /** A generator seeded with {@code seed} (see {@link #seed}). */
  public Rng(long seed) {
    seed(seed);
  }

  /** Re-seeds the generator; equal seeds give equal streams. */
  public void seed(long seed) {
    long[] x = {seed};
    for (int i = 0; i < 4; ++i) state[i] = splitMix64(x);
  }

  /** The next raw 64-bit word (xoshiro256**). */
  public long nextU64() {
    final long result = Long.rotateLeft(state[1] * 5, 7) * 9;
    final long t = state[1] << 17;
    state[2] ^= state[0];
    state[3] ^= state[1];
    state[1] ^= state[2];
    state[0] ^= state[3];
    state[2] ^= t;
    state[3] = Long.rotateLeft(state[3], 45);
    return result;
  }

  /** A uniform double in [0, 1) with 53 random bits. */
  public double uniform() {
    return (nextU64() >>> 11) * 0x1.0p-53;
  }

  // splitmix64: advances x[0] and returns the next seeding word.
  private static long splitMix64(long[] x) {
    x[0] += 0x9E3779B97F4A7C15L;
    long z = x[0];
    z = (z ^ (z >>> 30)) * 0xBF58476D1CE4E5B9L;
    z = (z ^ (z >>> 27)) * 0x94D049BB133111EBL;
    return z ^ (z >>> 31);
  }
}
