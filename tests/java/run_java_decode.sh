#!/usr/bin/env bash
# One message of each of our LCM types, encoded by our C++ code, decoded with
# Java through hrik_lcmtypes.jar (the jar lcm-spy loads): every field's value
# must come out as it went in, and the bytes again when Java re-encodes it. A
# message whose fingerprint is broken must be refused.
# Usage: run_java_decode.sh ENCODER MODEL LCM_JAR TYPES_JAR JAVAC JAVA OUT_DIR TYPE...
set -euo pipefail
encoder=$1 model=$2 lcm_jar=$3 types_jar=$4 javac=$5 java=$6 out=$7
shift 7
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out" && mkdir -p "$out/classes" "$out/messages" "$out/broken"
cp="$lcm_jar:$types_jar"

"$javac" -nowarn -cp "$cp" -d "$out/classes" "$here/DecodeMessages.java"
"$encoder" "$model" "$out/messages"
"$java" -cp "$cp:$out/classes" DecodeMessages "$out/messages" "$@"

failures=0
for t in "$@"; do
  if ! diff <(LC_ALL=C sort "$out/messages/$t.expected") <(LC_ALL=C sort "$out/messages/$t.decoded") >"$out/$t.diff"; then
    echo "FAIL $t: Java decoded other values (< C++, > Java):"
    cat "$out/$t.diff"
    failures=$((failures + 1))
  fi
done

# A flipped fingerprint bit: Java must refuse the message.
t=$1
cp "$out/messages/$t.bin" "$out/broken/$t.bin"
first=$(od -An -tu1 -N1 "$out/broken/$t.bin")
printf "\\x$(printf %02x $((first ^ 0x80)))" | dd of="$out/broken/$t.bin" bs=1 seek=0 count=1 conv=notrunc status=none
if refusal=$("$java" -cp "$cp:$out/classes" DecodeMessages "$out/broken" "$t"); then
  echo "FAIL: a message with a broken fingerprint was decoded: $refusal"
  failures=$((failures + 1))
fi
echo "$(($# - failures + 1)) passed, $failures failed"
[ "$failures" -eq 0 ]
