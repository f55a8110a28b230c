// Decodes every GNEP_* event of an lcm-logger file with the generated Java types (the jar that
// lcm-spy loads): proves the Java fingerprints and decoders match the C++ ones.
//   java -cp lcm.jar:gnep_lcmtypes.jar:. DecodeLog run.lcm [CHANNEL=COUNT ...]
// With CHANNEL=COUNT arguments the exit code also checks those exact event counts.
import java.io.EOFException;
import java.util.TreeMap;
import lcm.logging.Log;

public class DecodeLog {
  public static void main(String[] args) throws Exception {
    Log log = new Log(args[0], "r");
    TreeMap<String, Integer> decoded = new TreeMap<>();
    int failures = 0;
    while (true) {
      Log.Event ev;
      try {
        ev = log.readNext();
      } catch (EOFException e) {
        break;
      }
      try {
        switch (ev.channel) {
          case "GNEP_OBJECT_LIST": new gnep_lcm.object_list_t(ev.data); break;
          case "GNEP_TRAJECTORY":
          case "GNEP_PREDICTION": new gnep_lcm.trajectory_t(ev.data); break;
          case "GNEP_STATUS": new gnep_lcm.planner_status_t(ev.data); break;
          default: continue;
        }
        decoded.merge(ev.channel, 1, Integer::sum);
      } catch (Exception e) {
        failures++;
      }
    }
    System.out.println("java decoded " + decoded + ", failures " + failures);
    boolean ok = failures == 0;
    if (args.length == 1) ok &= decoded.size() == 4;
    for (int i = 1; i < args.length; ++i) {
      String[] kv = args[i].split("=");
      int got = decoded.getOrDefault(kv[0], 0);
      if (got != Integer.parseInt(kv[1])) {
        System.out.println("expected " + args[i] + ", got " + got);
        ok = false;
      }
    }
    System.exit(ok ? 0 : 1);
  }
}
