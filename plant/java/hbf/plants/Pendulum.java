package hbf.plants;

/**
 * GRL's DC-motor pendulum swing-up, the same task as hbf's built-in
 * {@code pendulum} (sim/pendulum.cc, docs/environments.md), written out in
 * Java as the example of a plant. Replace this class with your robot.
 *
 * <p>State (theta, thetadot): theta = 0 upright, pi hanging, radians and
 * rad/s; the integrated state also carries the time t. Dynamics
 *
 * <pre>
 *   J thetaddot = m g l sin(theta) - b thetadot - (K^2/R) thetadot + (K/R) u
 * </pre>
 *
 * integrated with classic RK4, 5 substeps over a 0.03 s control step, the
 * voltage u held constant and clipped to [-3, 3] V. Reward of the next
 * state and the voltage: -5 a'^2 - 0.1 thetadot'^2 - u^2, with a' the next
 * angle wrapped to (-pi, pi], times (t' - t) / 0.03 as GRL does. The
 * episode ends with a timeout when t > 2.99 s (after 100 steps); nothing is
 * absorbing. Learning starts: theta = pi + U * 2 pi, U uniform in [0, 1)
 * from {@link Rng}; test starts: theta = pi (the draw is made all the same,
 * so that the generator advances alike whatever the kind of episode).
 *
 * <p>Observation, raw: (a, thetadot) with a = (theta + pi) mod 2 pi, bounds
 * [0, 2 pi] x [-12 pi, 12 pi], sin/cos of the first: hbf-sim encodes it into
 * the networks' 3 inputs, as for the built-in pendulum.
 *
 * <p>Every expression is written in the order of the C++ code, so that the
 * two agree to rounding (C++ may fuse a multiply and an add where Java
 * rounds both): the open-loop check in tests/plant/ holds them within 1e-9.
 */
public final class Pendulum implements Plant {
  public static final double INERTIA = 0.000191; // J, kg m^2
  public static final double MASS = 0.055; // m, kg
  public static final double GRAVITY = 9.81; // g, m/s^2
  public static final double LENGTH = 0.042; // l, m
  public static final double DAMPING = 0.000003; // b, N m s / rad
  public static final double TORQUE_CONSTANT = 0.0536; // K, N m / A
  public static final double RESISTANCE = 9.5; // R, ohm
  public static final double MAX_VOLTAGE = 3.0; // |u| limit, V
  public static final double CONTROL_STEP = 0.03; // s
  public static final int SUBSTEPS = 5;
  public static final double TIMEOUT = 2.99; // s
  public static final int MAX_STEPS = 100;

  private final String name;
  private final Rng rng = new Rng(0);
  // The integrated state: theta (rad), thetadot (rad/s), t (s).
  private final double[] x = new double[3];

  /** A pendulum announced as {@code name} (e.g. pendulum_java). */
  public Pendulum(String name) {
    this.name = name;
  }

  @Override
  public PlantDescription describe() {
    PlantDescription d = new PlantDescription();
    d.name = name;
    d.controlStepS = CONTROL_STEP;
    d.maxEpisodeSteps = MAX_STEPS;
    d.actionMin = new double[] {-MAX_VOLTAGE};
    d.actionMax = new double[] {MAX_VOLTAGE};
    d.stateDim = 2;
    d.alreadyEncoded = false;
    d.observationDim = 2;
    d.observationMin = new double[] {0, -12 * Math.PI};
    d.observationMax = new double[] {2 * Math.PI, 12 * Math.PI};
    d.sinCos = new boolean[] {true, false};
    return d;
  }

  @Override
  public void seed(long seed) {
    rng.seed(seed);
  }

  @Override
  public PlantOutput reset(boolean test) {
    final double r = rng.uniform();
    x[0] = Math.PI + (test ? 0.0 : r * 2 * Math.PI);
    x[1] = 0.0;
    x[2] = 0.0;
    return output(0.0, false);
  }

  @Override
  public PlantOutput step(double[] action) {
    final double u = Math.min(Math.max(action[0], -MAX_VOLTAGE), MAX_VOLTAGE);
    final double[] next = rk4(x, u, CONTROL_STEP, SUBSTEPS);
    final double a = wrappedAngleFromUpright(next[0]);
    double reward = -5 * a * a - 0.1 * next[1] * next[1] - u * u;
    // GRL rescales by the elapsed model time over the nominal control step;
    // the factor is 1 up to rounding.
    reward *= (next[2] - x[2]) / CONTROL_STEP;
    System.arraycopy(next, 0, x, 0, 3);
    return output(reward, x[2] > TIMEOUT);
  }

  private PlantOutput output(double reward, boolean timeout) {
    return new PlantOutput(
        new double[] {observedAngle(x[0]), x[1]},
        new double[] {x[0], x[1]},
        reward,
        false,
        timeout);
  }

  /** Time derivative of the integrated state for voltage {@code u} (V). */
  static double[] derivative(double[] s, double u) {
    final double theta = s[0];
    final double thetadot = s[1];
    final double thetaddot =
        (MASS * GRAVITY * LENGTH * StrictMath.sin(theta)
                - DAMPING * thetadot
                - TORQUE_CONSTANT * TORQUE_CONSTANT / RESISTANCE * thetadot
                + TORQUE_CONSTANT / RESISTANCE * u)
            / INERTIA;
    return new double[] {thetadot, thetaddot, 1.0};
  }

  /**
   * Classic fourth-order Runge-Kutta over {@code duration} seconds in
   * {@code substeps} steps of h = duration / substeps (sim/rk4.h): k1 = h
   * f(x), k2 = h f(x + k1/2), k3 = h f(x + k2/2), k4 = h f(x + k3), x += (k1
   * + 2 k2 + 2 k3 + k4) / 6; the voltage is held over the whole interval.
   */
  static double[] rk4(double[] x0, double u, double duration, int substeps) {
    final double h = duration / substeps;
    final double[] s = x0.clone();
    final double[] tmp = new double[3];
    for (int i = 0; i < substeps; ++i) {
      final double[] k1 = scaled(h, derivative(s, u));
      for (int j = 0; j < 3; ++j) tmp[j] = s[j] + k1[j] / 2;
      final double[] k2 = scaled(h, derivative(tmp, u));
      for (int j = 0; j < 3; ++j) tmp[j] = s[j] + k2[j] / 2;
      final double[] k3 = scaled(h, derivative(tmp, u));
      for (int j = 0; j < 3; ++j) tmp[j] = s[j] + k3[j];
      final double[] k4 = scaled(h, derivative(tmp, u));
      for (int j = 0; j < 3; ++j) s[j] += (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]) / 6;
    }
    return s;
  }

  private static double[] scaled(double h, double[] v) {
    for (int j = 0; j < v.length; ++j) v[j] = h * v[j];
    return v;
  }

  /**
   * The angle the reward penalises (sim/angles.h): fmod(|theta|, 2 pi),
   * minus 2 pi when above pi; its magnitude is the distance from upright.
   * Java's % on doubles is C's fmod, exactly.
   */
  static double wrappedAngleFromUpright(double theta) {
    double a = Math.abs(theta) % (2 * Math.PI);
    if (a > Math.PI) a -= 2 * Math.PI;
    return a;
  }

  /** The observed angle (sim/angles.h): (theta + pi) mod 2 pi in [0, 2 pi); pi is upright. */
  static double observedAngle(double theta) {
    double a = (theta + Math.PI) % (2 * Math.PI);
    if (a < 0) a += 2 * Math.PI;
    return a;
  }
}
