package hbf.plants;

/** What a plant is after a reset or a step. */
public final class PlantOutput {
  /** Width observationDim: raw or encoded, as the description says. */
  public final double[] observation;
  /** Width stateDim, SI units of the plant. */
  public final double[] state;
  /** Unscaled reward of the step (not read after a reset). */
  public final double reward;
  /** The state is an absorbing failure: terminal, no bootstrap. */
  public final boolean absorbing;
  /** The plant's time limit ended the episode (not absorbing). */
  public final boolean timeout;

  public PlantOutput(
      double[] observation, double[] state, double reward, boolean absorbing, boolean timeout) {
    this.observation = observation;
    this.state = state;
    this.reward = reward;
    this.absorbing = absorbing;
    this.timeout = timeout;
  }
}
