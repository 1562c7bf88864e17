package hbf.plants;

import java.io.IOException;

/**
 * The Java pendulum plant's program: parses the command line, builds the
 * {@link Pendulum} and serves it with a {@link PlantServer} until its run
 * ends. plant/java/pendulum_plant.sh starts it with the right class path.
 *
 * <pre>
 *   java -Djava.net.preferIPv4Stack=true -cp lcm.jar:hbf_lcmtypes.jar:hbf_java_plant.jar \
 *       hbf.plants.PendulumPlant [--lcm-url URL] [--name NAME] [--sim-timeout-s S] [--help]
 * </pre>
 *
 * <p>Exit codes as hbf's processes: 0 after the run's stop, 1 when its sim
 * was lost or LCM could not start, 2 for bad arguments, 3 on SIGINT,
 * SIGTERM or SIGHUP.
 */
public final class PendulumPlant {
  private static final String USAGE =
      "usage: hbf.plants.PendulumPlant [--lcm-url URL] [--name NAME] [--sim-timeout-s S]\n"
          + "The GRL pendulum as a plant process for hbf-sim with run.env = external\n"
          + "(docs/plant-java-example.md). It serves one run and exits.\n"
          + "  --lcm-url URL      LCM URL of the run (default: $LCM_DEFAULT_URL, which\n"
          + "                     run_local.sh --plant-cmd sets, else LCM's default)\n"
          + "  --name NAME        plant name announced (default pendulum_java); hbf-sim's\n"
          + "                     plant.name and hbf-openloop --plant pick a plant by it\n"
          + "  --sim-timeout-s S  a run whose sim is silent this long is lost: exit 1\n"
          + "                     (default 10)\n"
          + "  --help             print this help\n"
          + "Exit codes: 0 the run stopped it, 1 its sim was lost or LCM failed, 2 bad\n"
          + "arguments, 3 stopped by a signal.";

  // Set before main's own System.exit, so that the stop handler keeps out.
  private static volatile boolean exiting = false;

  private PendulumPlant() {}

  // Bad arguments: the message and exit code 2.
  private static final class BadArguments extends Exception {
    private static final long serialVersionUID = 1L;

    BadArguments(String message) {
      super(message);
    }
  }

  private static final String URL_FORMS =
      "not an LCM URL this plant can use (udpm://GROUP:PORT?ttl=0, tcpq://HOST:PORT)";

  // The transports of LCM's Java library that reach a run.
  private static boolean usableUrl(String url) {
    return url.startsWith("udpm://") || url.startsWith("tcpq://");
  }

  private static String value(String[] args, int i) throws BadArguments {
    if (i + 1 >= args.length) throw new BadArguments(args[i] + " needs a value");
    return args[i + 1];
  }

  public static void main(String[] args) {
    String url = "";
    String name = "pendulum_java";
    double simTimeoutS = 10;
    try {
      for (int i = 0; i < args.length; ++i) {
        switch (args[i]) {
          case "--help":
          case "-h":
            System.out.println(USAGE);
            System.exit(PlantServer.EXIT_OK);
            return;
          case "--lcm-url":
            url = value(args, i++);
            if (url.isEmpty()) throw new BadArguments("--lcm-url must not be empty");
            break;
          case "--name":
            name = value(args, i++);
            break;
          case "--sim-timeout-s":
            final String text = value(args, i++);
            try {
              simTimeoutS = Double.parseDouble(text);
            } catch (NumberFormatException e) {
              throw new BadArguments("--sim-timeout-s '" + text + "' is not a number");
            }
            if (!(simTimeoutS > 0) || Double.isInfinite(simTimeoutS)) {
              throw new BadArguments("--sim-timeout-s must be a positive number of seconds");
            }
            break;
          default:
            throw new BadArguments("unknown argument '" + args[i] + "' (try --help)");
        }
      }
      // LCM's Java library only warns about a URL it cannot use and then
      // hears nothing: such a URL is refused here.
      final String env = System.getenv("LCM_DEFAULT_URL");
      if (!url.isEmpty() && !usableUrl(url)) {
        throw new BadArguments("--lcm-url '" + url + "': " + URL_FORMS);
      }
      if (url.isEmpty() && env != null && !env.isEmpty() && !usableUrl(env)) {
        throw new BadArguments("$LCM_DEFAULT_URL '" + env + "': " + URL_FORMS);
      }
      final String nameError =
          PlantServer.checkDescription(new Pendulum(name).describe());
      if (!nameError.isEmpty()) throw new BadArguments("--name: " + nameError);
    } catch (BadArguments e) {
      System.err.println("pendulum plant: error: " + e.getMessage());
      System.exit(PlantServer.EXIT_BAD_INPUT);
      return;
    }

    final PlantServer server = new PlantServer(new Pendulum(name), url, simTimeoutS);
    installStopHandler(server, Thread.currentThread());
    int code;
    try {
      code = server.run();
    } catch (IOException | RuntimeException e) {
      System.err.println("[plant] failed: " + e);
      code = PlantServer.EXIT_FAILURE;
    }
    if (server.stopRequested()) {
      // A signal: the JVM is shutting down and the stop handler ends the
      // process with code 3 (System.exit would block here).
      return;
    }
    exiting = true;
    System.exit(code);
  }

  /**
   * SIGINT, SIGTERM and SIGHUP start the JVM's shutdown, which runs this
   * hook: it asks the server to stop, waits for the serving thread to leave
   * its loop and ends the process with exit code 3, as hbf's processes do.
   */
  private static void installStopHandler(PlantServer server, Thread serving) {
    Runtime.getRuntime()
        .addShutdownHook(
            new Thread(
                () -> {
                  if (exiting) return; // main's own System.exit
                  server.requestStop();
                  try {
                    serving.join(2000);
                  } catch (InterruptedException e) {
                    Thread.currentThread().interrupt();
                  }
                  System.err.println("[plant] stopped by a signal");
                  Runtime.getRuntime().halt(PlantServer.EXIT_STOPPED);
                }));
  }
}
