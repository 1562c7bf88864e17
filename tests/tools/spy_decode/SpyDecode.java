// SpyDecode: decodes every message on a URL the way lcm-spy does (the
// fingerprint picks the generated Java class, whose DataInput constructor
// decodes the message), for spy_test.sh. For each channel it prints
//   channel NAME decoded N failed F trailing T
// where T is the bytes a decoded message left after it (an authenticated
// run's trailer: 36; 0 without a key).
//
//   java -cp lcm.jar:hbf_lcmtypes.jar:. SpyDecode URL SECONDS
import java.io.DataInput;
import java.lang.reflect.Constructor;
import java.util.HashMap;
import java.util.Map;
import java.util.TreeMap;
import java.util.jar.JarEntry;
import java.util.jar.JarFile;
import lcm.lcm.LCM;
import lcm.lcm.LCMDataInputStream;
import lcm.lcm.LCMSubscriber;

public class SpyDecode implements LCMSubscriber {
  private final Map<Long, Constructor<?>> byFingerprint = new HashMap<>();
  private final Map<String, long[]> counts = new TreeMap<>();
  private final Map<String, Integer> trailing = new TreeMap<>();

  SpyDecode(String typesJar) throws Exception {
    try (JarFile jar = new JarFile(typesJar)) {
      for (JarEntry e : java.util.Collections.list(jar.entries())) {
        String name = e.getName();
        if (!name.endsWith(".class") || name.contains("$")) continue;
        Class<?> cls = Class.forName(name.replace('/', '.').replace(".class", ""));
        long fingerprint = cls.getField("LCM_FINGERPRINT").getLong(null);
        byFingerprint.put(fingerprint, cls.getConstructor(DataInput.class));
      }
    }
  }

  @Override
  public synchronized void messageReceived(LCM lcm, String channel, LCMDataInputStream ins) {
    if (channel.equals("LCM_SELF_TEST")) return;  // LCM Java's own probe
    long[] c = counts.computeIfAbsent(channel, k -> new long[2]);
    try {
      byte[] data = new byte[ins.available()];
      ins.readFully(data);
      LCMDataInputStream fresh = new LCMDataInputStream(data);
      long fingerprint = fresh.readLong();
      fresh.reset();
      Constructor<?> ctor = byFingerprint.get(fingerprint);
      if (ctor == null) throw new Exception("no type of fingerprint " + fingerprint);
      ctor.newInstance(fresh);
      c[0]++;
      trailing.merge(channel, fresh.available(), Math::max);
    } catch (Exception ex) {
      c[1]++;
      System.out.println("failed on " + channel + ": " + ex);
    }
  }

  public static void main(String[] args) throws Exception {
    SpyDecode spy = new SpyDecode(args[2]);
    LCM lcm = new LCM(args[0]);
    lcm.subscribe(".*", spy);
    System.out.println("listening");
    System.out.flush();
    Thread.sleep((long) (Double.parseDouble(args[1]) * 1000));
    synchronized (spy) {
      for (Map.Entry<String, long[]> e : spy.counts.entrySet()) {
        System.out.println("channel " + e.getKey() + " decoded " + e.getValue()[0] + " failed "
            + e.getValue()[1] + " trailing " + spy.trailing.getOrDefault(e.getKey(), -1));
      }
    }
    System.exit(0);
  }
}
