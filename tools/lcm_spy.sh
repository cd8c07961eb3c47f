#!/usr/bin/env bash
# lcm-spy showing our messages. Debian 12's /usr/bin/lcm-spy passes -Xincgc,
# which Java 17 refuses, and has a fixed class path, so this starts LCM's spy
# itself with our types jar on the class path (the build's, else the installed
# one). Needs a display, a Java runtime with a GUI and jchart2d:
#   sudo apt install default-jre libjchart2d-java
# Usage: tools/lcm_spy.sh [--lcm-url URL]   (default: this machine only, ttl=0)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jar=""
for j in "$root/build/lcmtypes/hrik_lcmtypes.jar" /usr/share/java/hrik_lcmtypes.jar; do
  if [ -z "$jar" ] && [ -f "$j" ]; then jar=$j; fi
done
[ -n "$jar" ] || { echo "lcm_spy: no hrik_lcmtypes.jar: build first (tools/build.sh)" >&2; exit 2; }
[ $# -gt 0 ] || set -- --lcm-url='udpm://239.255.76.67:7667?ttl=0'
exec java -Djava.net.preferIPv4Stack=true -cp "/usr/share/java/lcm.jar:/usr/share/java/jchart2d.jar:$jar" lcm.spy.Spy "$@"
