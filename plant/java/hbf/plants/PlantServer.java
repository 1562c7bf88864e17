package hbf.plants;

import hbf.plant_command_t;
import hbf.plant_spec_t;
import hbf.plant_state_t;
import hbf.run_announce_t;
import java.io.IOException;
import java.time.Instant;
import java.util.concurrent.LinkedBlockingQueue;
import java.util.concurrent.TimeUnit;
import java.util.concurrent.atomic.AtomicLong;
import lcm.lcm.LCM;
import lcm.lcm.LCMDataInputStream;
import lcm.lcm.LCMSubscriber;

/**
 * Serves a {@link Plant} over LCM by hbf's plant protocol
 * (lcmtypes/plant_spec_t.lcm, plant_command_t.lcm, plant_state_t.lcm), as
 * the C++ PlantServer (plant/plant_server.cc) does:
 *
 * <ul>
 *   <li>the spec on HBF_PLANT_SPEC once a second from start-up, the
 *       plant's heartbeat (run_id 0 until a run commands it);
 *   <li>binding to the first run that commands it; commands of other runs
 *       are counted and ignored;
 *   <li>RESET: the run seed handed to the plant once per run (again only
 *       if it changes), a reset, the start state (episode_step 0) answering
 *       the reset's seq;
 *   <li>ACT in lockstep: one step, answered by the next state; an act
 *       whose state_seq is not the newest state's is ignored; a repeated
 *       command (the same seq: the answer was lost) is answered by the same
 *       state again, never by a second step;
 *   <li>ACT in real time: the plant ticks every tick_period_us from the
 *       reset on its own clock; at each tick it applies the act that
 *       answered its newest state, or holds the previous action
 *       (action_held) when none came, and publishes the state with how late
 *       the tick was (tick_late_us); ticks more than a period late are
 *       skipped, not caught up;
 *   <li>STOP: the run ended; {@link #run} returns 0;
 *   <li>a bound run whose sim has been silent (no command, no HBF_RUN
 *       announcement) for the sim timeout is lost: {@link #run} returns 1;
 *   <li>malformed commands (wrong action_dim, NaN, out of bounds, unknown
 *       kind) are counted and refused, never applied.
 * </ul>
 *
 * <p>Threads: LCM's receive thread only decodes and queues what it hears;
 * one thread, the one that calls {@link #run}, owns all the state below,
 * handles the queue and keeps the clock (the spec heartbeat and the ticks).
 * So nothing here is locked, and the plant is called from that thread only.
 *
 * <p>Runs with a run key (lcm.key_file: authenticated traffic, needed for
 * ttl=1) are not supported: this server neither signs nor checks messages.
 */
public final class PlantServer {
  /** Exit codes, as hbf's processes use them (docs/running.md). */
  public static final int EXIT_OK = 0;

  public static final int EXIT_FAILURE = 1;
  public static final int EXIT_BAD_INPUT = 2;
  public static final int EXIT_STOPPED = 3;

  /** The plant protocol version this server speaks (plant_spec_t.protocol_version). */
  public static final int PROTOCOL_VERSION = 1;

  public static final String SPEC_CHANNEL = "HBF_PLANT_SPEC";
  public static final String COMMAND_CHANNEL = "HBF_PLANT_COMMAND";
  public static final String STATE_CHANNEL = "HBF_PLANT_STATE";
  public static final String RUN_CHANNEL = "HBF_RUN";

  private static final long SPEC_PERIOD_NS = 1_000_000_000L;
  private static final long SERVE_SLICE_NS = 20_000_000L;
  private static final long REFUSALS_PRINTED = 10;
  private static final String LOG = "[plant]";

  // What the receive thread hands over: a command, or the run id of a
  // sim's announcement.
  private static final class RunHeard {
    final long runId;

    RunHeard(long runId) {
      this.runId = runId;
    }
  }

  private final Plant plant;
  private final String url; // "" = LCM's default ($LCM_DEFAULT_URL)
  private final long simTimeoutNs;
  private final LinkedBlockingQueue<Object> inbox = new LinkedBlockingQueue<>();
  private volatile boolean stopRequested = false;

  private LCM lcm;
  private PlantDescription description;
  private plant_spec_t spec;
  private double[] safeAction;

  private long specSeq = 0;
  private long nextSpecNs;
  private long runId = 0; // the bound run, 0 = none
  private long simHeardNs = 0;
  private boolean seeded = false;
  private long seed = 0;
  private long lastCommandSeq = -1;
  private boolean ended = false; // the bound run sent its stop

  // The current episode.
  private boolean inEpisode = false; // reset, not yet ended
  private int episode = 0;
  private int episodeStep = 0;
  private long stateSeq = -1; // the last state published
  private plant_state_t lastState = null;
  private long answeredSeq = -1; // command the last state answered / applied

  // Real time.
  private boolean realtime = false;
  private long periodNs = 0;
  private long nextTickNs = 0;
  private double[] heldAction;
  private boolean hasPending = false;
  private double[] pendingAction;
  private long pendingSeq = -1;
  private long lateActs = 0;
  private long heldTicks = 0;
  private long skippedTicks = 0;

  private long refused = 0;
  private long foreign = 0;
  private final AtomicLong undecodable = new AtomicLong(); // counted by the receive thread

  /**
   * A server for {@code plant} on LCM URL {@code url} ("" for LCM's default,
   * which is $LCM_DEFAULT_URL when set); a bound run whose sim is silent for
   * {@code simTimeoutS} seconds is lost.
   */
  public PlantServer(Plant plant, String url, double simTimeoutS) {
    this.plant = plant;
    this.url = url;
    this.simTimeoutNs = (long) (simTimeoutS * 1e9);
  }

  /** Asks {@link #run} to return {@link #EXIT_STOPPED} (from any thread, e.g. a signal's). */
  public void requestStop() {
    stopRequested = true;
  }

  public boolean stopRequested() {
    return stopRequested;
  }

  /**
   * Serves until the run ends (its STOP: 0), its sim is lost (1), or {@link
   * #requestStop} (3). Throws IllegalArgumentException for a plant whose
   * description is not a valid spec, IOException when LCM cannot start.
   */
  public int run() throws IOException {
    description = plant.describe();
    final String error = checkDescription(description);
    if (!error.isEmpty()) {
      throw new IllegalArgumentException("the plant's description: " + error);
    }
    spec = toSpec(description);
    safeAction = new double[spec.action_dim];
    for (int i = 0; i < spec.action_dim; ++i) {
      safeAction[i] = Math.min(Math.max(0.0, description.actionMin[i]), description.actionMax[i]);
    }
    heldAction = safeAction.clone();
    lcm = url.isEmpty() ? new LCM() : new LCM(url);
    lcm.subscribe(COMMAND_CHANNEL, new Receiver(true));
    lcm.subscribe(RUN_CHANNEL, new Receiver(false));
    System.err.printf(
        "%s plant %s ready on %s%n",
        LOG, spec.name, url.isEmpty() ? defaultUrlDescription() : url);
    // LCM is not closed: its receive thread would complain of the closed
    // socket; the process ends right after.
    return serve();
  }

  private static String defaultUrlDescription() {
    final String env = System.getenv("LCM_DEFAULT_URL");
    return env != null ? env + " ($LCM_DEFAULT_URL)" : "LCM's default URL";
  }

  // The loop of the serving thread: the clock first, then the inbox until
  // the next thing due.
  private int serve() {
    int code = EXIT_OK;
    nextSpecNs = System.nanoTime();
    while (true) {
      if (stopRequested) {
        code = EXIT_STOPPED;
        break;
      }
      long now = System.nanoTime();
      if (now - nextSpecNs >= 0) publishSpec(now);
      if (realtime && inEpisode && now - nextTickNs >= 0) {
        tick(now);
        now = System.nanoTime();
      }
      if (ended) {
        System.err.printf(
            "%s run %d ended: %d states sent, %d commands refused; real time: %d held "
                + "ticks, %d late acts, %d skipped ticks; %d commands of other runs, %d "
                + "undecodable messages%n",
            LOG,
            runId,
            stateSeq + 1,
            refused,
            heldTicks,
            lateActs,
            skippedTicks,
            foreign,
            undecodable.get());
        break; // one run per process
      }
      if (runId != 0 && now - simHeardNs > simTimeoutNs) {
        System.err.printf(
            "%s failed: the sim of run %d is silent for %.1f s: lost%n",
            LOG, runId, (now - simHeardNs) * 1e-9);
        code = EXIT_FAILURE;
        break;
      }
      long wait = Math.min(SERVE_SLICE_NS, nextSpecNs - now);
      if (realtime && inEpisode) wait = Math.min(wait, nextTickNs - now);
      handle(Math.max(0, wait));
    }
    return code;
  }

  // Waits at most waitNs for one message of the inbox and handles it.
  private void handle(long waitNs) {
    final Object message;
    try {
      message = inbox.poll(waitNs, TimeUnit.NANOSECONDS);
    } catch (InterruptedException e) {
      stopRequested = true;
      return;
    }
    if (message instanceof plant_command_t) {
      onCommand((plant_command_t) message);
    } else if (message instanceof RunHeard) {
      if (runId != 0 && ((RunHeard) message).runId == runId) simHeardNs = System.nanoTime();
    }
  }

  // LCM's receive thread: decodes and queues, nothing else.
  private final class Receiver implements LCMSubscriber {
    private final boolean command;

    Receiver(boolean command) {
      this.command = command;
    }

    @Override
    public void messageReceived(LCM source, String channel, LCMDataInputStream in) {
      try {
        if (command) {
          inbox.add(new plant_command_t(in));
        } else {
          inbox.add(new RunHeard(new run_announce_t(in).run_id));
        }
      } catch (IOException | RuntimeException | OutOfMemoryError e) {
        // A bad fingerprint, a truncated message, or a forged length field
        // (an array bigger than the heap): counted, never handled.
        undecodable.incrementAndGet();
      }
    }
  }

  private void refuse(String why) {
    if (refused++ < REFUSALS_PRINTED) System.err.printf("%s refused a command: %s%n", LOG, why);
  }

  // "" when c may be executed; else why not.
  private String checkCommand(plant_command_t c) {
    if (c.kind != plant_command_t.RESET
        && c.kind != plant_command_t.ACT
        && c.kind != plant_command_t.STOP) {
      return "command " + c.seq + ": unknown kind " + c.kind;
    }
    if (c.kind == plant_command_t.RESET
        && c.realtime
        && (c.tick_period_us < 100 || c.tick_period_us > 100_000_000L)) {
      return "reset " + c.seq + ": tick_period_us " + c.tick_period_us + " is not in 100..1e8";
    }
    if (c.kind != plant_command_t.ACT) return "";
    if (c.action_dim != spec.action_dim) {
      return "act " + c.seq + ": action_dim " + c.action_dim + ", the plant's is "
          + spec.action_dim;
    }
    for (int i = 0; i < c.action_dim; ++i) {
      final double a = c.action[i];
      if (!Double.isFinite(a)) return "act " + c.seq + ": a NaN or infinite action";
      if (a < description.actionMin[i] || a > description.actionMax[i]) {
        return "act " + c.seq + ": action " + a + " of dimension " + i + " is out of bounds";
      }
    }
    return "";
  }

  private void onCommand(plant_command_t c) {
    if (!spec.name.equals(c.plant)) return; // for another plant
    if (runId != 0 && c.run_id != runId) {
      foreign++;
      return;
    }
    if (c.run_id <= 0) {
      refuse("command " + c.seq + ": run_id " + c.run_id);
      return;
    }
    if (c.seq <= lastCommandSeq) {
      if (c.seq != lastCommandSeq || c.kind == plant_command_t.STOP) return;
      if (c.kind == plant_command_t.RESET && c.realtime && inEpisode && episodeStep > 0) {
        // Real time: the start state was lost and the plant has ticked on
        // since; the sim still awaits a start: begin the episode again.
        onReset(c);
        return;
      }
      // A repeat (the answer was lost): the same answer again, never a
      // second step.
      if (lastState != null && answeredSeq == c.seq && (!c.realtime || episodeStep == 0)) {
        lastState.utime = wallMicros();
        lcm.publish(STATE_CHANNEL, lastState);
      }
      return;
    }
    final String error = checkCommand(c);
    if (!error.isEmpty()) {
      refuse(error);
      return;
    }
    if (runId == 0) {
      runId = c.run_id;
      System.err.printf(
          "%s serving run %d (%s)%n", LOG, runId, c.realtime ? "real time" : "lockstep");
      publishSpec(System.nanoTime());
    }
    lastCommandSeq = c.seq;
    simHeardNs = System.nanoTime();
    if (c.kind == plant_command_t.STOP) {
      inEpisode = false;
      ended = true;
    } else if (c.kind == plant_command_t.RESET) {
      onReset(c);
    } else {
      onAct(c);
    }
  }

  private void onReset(plant_command_t c) {
    if (!seeded || c.seed != seed) {
      plant.seed(c.seed);
      seed = c.seed;
      seeded = true;
    }
    realtime = c.realtime;
    periodNs = c.tick_period_us * 1000;
    episode = c.episode;
    episodeStep = 0;
    inEpisode = true;
    answeredSeq = c.seq;
    hasPending = false;
    heldAction = safeAction.clone();
    final PlantOutput out = plant.reset(c.test);
    publish(out, false, safeAction, false, 0);
    // The first tick is a period after the start state went out.
    if (realtime) nextTickNs = System.nanoTime() + periodNs;
  }

  private void onAct(plant_command_t c) {
    if (!inEpisode || c.state_seq != stateSeq) {
      lateActs++; // for a state that is not the newest: never applied
      return;
    }
    final double[] action = c.action.clone();
    if (realtime) {
      // Applied at the next tick.
      hasPending = true;
      pendingAction = action;
      pendingSeq = c.seq;
      return;
    }
    answeredSeq = c.seq;
    episodeStep++;
    final PlantOutput out = plant.step(action);
    publish(out, true, action, false, 0);
  }

  // Real time: one step of the plant's clock, due at nextTickNs.
  private void tick(long nowNs) {
    final long lateNs = nowNs - nextTickNs;
    final boolean held = !hasPending;
    final double[] action = held ? heldAction : pendingAction;
    if (held) {
      heldTicks++;
    } else {
      answeredSeq = pendingSeq;
    }
    hasPending = false;
    heldAction = action;
    episodeStep++;
    final PlantOutput out = plant.step(action);
    publish(out, true, action, held, lateNs / 1000);
    nextTickNs += periodNs;
    if (nowNs - nextTickNs > 0) {
      // More than a period late: the missed ticks are skipped, not caught up.
      final long missed = (nowNs - nextTickNs) / periodNs + 1;
      skippedTicks += missed;
      nextTickNs += missed * periodNs;
    }
  }

  private void publish(
      PlantOutput out, boolean hasTransition, double[] applied, boolean held, long lateUs) {
    if (out.observation.length != spec.observation_dim
        || out.state.length != spec.state_dim
        || applied.length != spec.action_dim) {
      throw new IllegalStateException(
          "the plant returned an observation or state of a width other than it declared");
    }
    plant_state_t s = new plant_state_t();
    s.utime = wallMicros();
    s.run_id = runId;
    s.seq = ++stateSeq;
    s.command_seq = answeredSeq;
    s.plant = spec.name;
    s.plant_time_us = System.nanoTime() / 1000;
    s.tick_late_us = lateUs;
    s.episode = episode;
    s.episode_step = episodeStep;
    s.has_transition = hasTransition;
    s.reward = hasTransition ? out.reward : 0.0;
    s.absorbing = hasTransition && out.absorbing;
    s.timeout = hasTransition && out.timeout;
    s.action_held = held;
    s.action_dim = spec.action_dim;
    s.applied_action = applied.clone();
    s.observation_dim = spec.observation_dim;
    s.observation = out.observation.clone();
    s.state_dim = spec.state_dim;
    s.state = out.state.clone();
    if (s.absorbing || s.timeout) inEpisode = false;
    lastState = s;
    lcm.publish(STATE_CHANNEL, s);
  }

  private void publishSpec(long nowNs) {
    spec.utime = wallMicros();
    spec.run_id = runId;
    spec.seq = specSeq++;
    lcm.publish(SPEC_CHANNEL, spec);
    nextSpecNs = nowNs + SPEC_PERIOD_NS;
  }

  // Wall clock, microseconds since the epoch (the utime of every message).
  private static long wallMicros() {
    final Instant now = Instant.now();
    return now.getEpochSecond() * 1_000_000 + now.getNano() / 1000;
  }

  /** The spec message of a description (checked by {@link #checkDescription}). */
  static plant_spec_t toSpec(PlantDescription d) {
    plant_spec_t s = new plant_spec_t();
    s.protocol_version = PROTOCOL_VERSION;
    s.name = d.name;
    s.control_step_s = d.controlStepS;
    s.max_episode_steps = d.maxEpisodeSteps;
    s.action_dim = d.actionMin.length;
    s.action_min = d.actionMin.clone();
    s.action_max = d.actionMax.clone();
    s.state_dim = d.stateDim;
    s.encoding = d.alreadyEncoded ? plant_spec_t.ALREADY_ENCODED : plant_spec_t.ENCODE_RAW;
    s.observation_dim = d.observationDim;
    s.observation_min = new double[d.observationDim];
    s.observation_max = new double[d.observationDim];
    s.sin_cos = new boolean[d.observationDim];
    for (int i = 0; i < d.observationDim; ++i) {
      // Not used for encoded observations; the unit box keeps them valid.
      s.observation_min[i] = d.alreadyEncoded ? 0.0 : d.observationMin[i];
      s.observation_max[i] = d.alreadyEncoded ? 1.0 : d.observationMax[i];
      s.sin_cos[i] = !d.alreadyEncoded && d.sinCos != null && d.sinCos[i];
    }
    return s;
  }

  /**
   * "" when the description makes a spec that hbf-sim accepts (the checks
   * of CheckPlantSpec in run/plant_session.cc that concern the plant); else
   * what is wrong.
   */
  static String checkDescription(PlantDescription d) {
    if (d.name == null || !d.name.matches("[A-Za-z0-9_.-]{1,64}")) {
      return "name '" + d.name + "' must have 1 to 64 letters, digits, '_', '-' or '.'";
    }
    if (!(d.controlStepS > 0 && d.controlStepS <= 100)) {
      return "control step must be in (0, 100] s";
    }
    if (d.maxEpisodeSteps < 1) return "max episode steps must be >= 1";
    if (d.actionMin == null
        || d.actionMax == null
        || d.actionMin.length != d.actionMax.length
        || d.actionMin.length < 1
        || d.actionMin.length > 64) {
      return "action bounds must be two arrays of the same width, 1 to 64";
    }
    for (int i = 0; i < d.actionMin.length; ++i) {
      if (!Double.isFinite(d.actionMin[i])
          || !Double.isFinite(d.actionMax[i])
          || !(d.actionMin[i] < d.actionMax[i])) {
        return "action bounds of dimension " + i + " must be finite with min < max";
      }
    }
    if (d.stateDim < 0 || d.stateDim > 256) return "state width must be in 0..256";
    if (d.observationDim < 1 || d.observationDim > 256) {
      return "observation width must be in 1..256";
    }
    if (d.alreadyEncoded) return "";
    if (d.observationMin == null
        || d.observationMax == null
        || d.observationMin.length != d.observationDim
        || d.observationMax.length != d.observationDim
        || (d.sinCos != null && d.sinCos.length != d.observationDim)) {
      return "observation bounds and sin/cos flags must have the observation's width";
    }
    int encoded = d.observationDim;
    for (int i = 0; i < d.observationDim; ++i) {
      if (!Double.isFinite(d.observationMin[i])
          || !Double.isFinite(d.observationMax[i])
          || !(d.observationMin[i] < d.observationMax[i])) {
        return "observation bounds of dimension " + i + " must be finite with min < max";
      }
      if (d.sinCos != null && d.sinCos[i]) encoded++;
    }
    if (encoded > 256) return "the encoded observation would have more than 256 inputs";
    return "";
  }
}
