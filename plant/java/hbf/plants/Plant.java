package hbf.plants;

/**
 * A plant: the environment of a run, as hbf-sim drives it over the plant
 * protocol (lcmtypes/plant_*.lcm). This is the part a user replaces with
 * their own robot; {@link PlantServer} speaks the protocol for it, in
 * lockstep (a step when commanded) and in real time (a step at every tick
 * of its clock), with the same four calls.
 *
 * <p>All calls come from one thread, the server's: an implementation needs
 * no locking of its own.
 */
public interface Plant {
  /** What the plant is: its name, widths, bounds and time limit. Called once. */
  PlantDescription describe();

  /**
   * The run seed, once per run before its first reset (and again if a run
   * sends another seed): seeds the start distribution.
   */
  void seed(long seed);

  /**
   * Starts an episode: the test start distribution when {@code test}.
   * Returns the start state; its reward and flags are not read.
   */
  PlantOutput reset(boolean test);

  /**
   * One control step with {@code action} (width action_dim, finite, inside
   * the declared bounds: the server refuses anything else before it gets
   * here). Returns the state after the step, its reward and whether the
   * episode ended.
   */
  PlantOutput step(double[] action);
}
