package hbf.plants;

/**
 * What a plant declares of itself when it joins a run (the fields of
 * plant_spec_t). The server checks it once before it announces it.
 */
public final class PlantDescription {
  /** Plant name: 1 to 64 letters, digits, '_', '-', '.'; hbf-sim's plant.name picks it. */
  public String name;
  /** Plant time per control step, seconds. */
  public double controlStepS;
  /** Time limit, control steps (hbf-sim ends an episode there if the plant has not). */
  public int maxEpisodeSteps;
  /** Lower and upper action bound per dimension, action units. */
  public double[] actionMin;
  public double[] actionMax;
  /** Width of the raw state (what the run's files record). */
  public int stateDim;
  /**
   * The observation: raw, with declared bounds and sin/cos flags, which
   * hbf-sim encodes for the networks as it encodes its own environments'
   * (alreadyEncoded false); or what the networks see (alreadyEncoded true:
   * the bounds and flags are not used).
   */
  public boolean alreadyEncoded;
  public int observationDim;
  /** Raw observation only: declared bounds per dimension, min below max. */
  public double[] observationMin;
  public double[] observationMax;
  /** Raw observation only: dimension replaced by (sin, cos) of its normalised value. */
  public boolean[] sinCos;
}
