// Decodes each file DIR/<type>.bin with the class hrik_lcm.<type> from
// hrik_lcmtypes.jar (what lcm-spy uses), prints every field as
// encode_messages.cpp writes them into <type>.expected (`field=value`, sorted;
// integers in decimal, booleans 0/1, doubles and floats as the hex of their
// bits) into DIR/<type>.decoded, and checks that encoding the decoded message
// gives the same bytes. Exit 1 on any error.
// Usage: java -cp lcm.jar:hrik_lcmtypes.jar:. DecodeMessages DIR TYPE...
import java.io.ByteArrayOutputStream;
import java.io.DataOutputStream;
import java.lang.reflect.Array;
import java.lang.reflect.Field;
import java.lang.reflect.Modifier;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.Arrays;
import java.util.TreeSet;

public class DecodeMessages {
  static void collect(String name, Object value, TreeSet<String> out) throws Exception {
    if (value == null) throw new Exception(name + " is null");
    Class<?> c = value.getClass();
    if (c.isArray()) {
      for (int i = 0; i < Array.getLength(value); ++i) collect(name + "[" + i + "]", Array.get(value, i), out);
    } else if (value instanceof lcm.lcm.LCMEncodable) {
      fields(name + ".", value, out);
    } else if (value instanceof Double) {
      out.add(name + "=" + String.format("%016x", Double.doubleToRawLongBits((Double) value)));
    } else if (value instanceof Float) {
      out.add(name + "=" + String.format("%08x", Float.floatToRawIntBits((Float) value)));
    } else if (value instanceof Boolean) {
      out.add(name + "=" + ((Boolean) value ? "1" : "0"));
    } else if (value instanceof Number || value instanceof String) {
      out.add(name + "=" + value);
    } else {
      throw new Exception(name + ": a field of an unexpected type " + c.getName());
    }
  }

  // The message's own fields: public, not static (the constants and the fingerprint are).
  static void fields(String prefix, Object message, TreeSet<String> out) throws Exception {
    for (Field f : message.getClass().getFields()) {
      if (Modifier.isStatic(f.getModifiers())) continue;
      collect(prefix + f.getName(), f.get(message), out);
    }
  }

  public static void main(String[] args) throws Exception {
    Path dir = Path.of(args[0]);
    boolean ok = true;
    for (int i = 1; i < args.length; ++i) {
      String type = args[i];
      byte[] bytes = Files.readAllBytes(dir.resolve(type + ".bin"));
      try {
        Object message = Class.forName("hrik_lcm." + type).getConstructor(byte[].class).newInstance((Object) bytes);
        TreeSet<String> lines = new TreeSet<>();
        fields("", message, lines);
        StringBuilder text = new StringBuilder();
        for (String line : lines) text.append(line).append('\n');
        Files.write(dir.resolve(type + ".decoded"), text.toString().getBytes(StandardCharsets.UTF_8));
        ByteArrayOutputStream again = new ByteArrayOutputStream();
        ((lcm.lcm.LCMEncodable) message).encode(new DataOutputStream(again));
        if (!Arrays.equals(again.toByteArray(), bytes)) {
          System.out.println(type + ": encoding the decoded message gives other bytes");
          ok = false;
        } else {
          System.out.println(type + ": decoded, " + lines.size() + " values, " + bytes.length + " bytes");
        }
      } catch (java.lang.reflect.InvocationTargetException e) {
        System.out.println(type + ": cannot decode: " + e.getCause());
        ok = false;
      }
    }
    System.exit(ok ? 0 : 1);
  }
}
