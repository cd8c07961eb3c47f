#!/usr/bin/env bash
# Every tool's file options given a bad file: a directory, an unreadable file
# (run as nobody when we are root: mode bits do not stop root), an empty
# file, one over the size limit, a missing one, and paths that are not
# UTF-8. Each must exit 2 with a message naming the file, and nothing may
# escape a main (no "terminate called", no abort).
# Usage: run_startup_errors.sh OUT_DIR MODEL_DIR TOOL=PATH...
set -uo pipefail
out=$1 models=$2
shift 2
rm -rf "$out" && mkdir -p "$out" && chmod 755 "$out"
declare -A tool
for t in "$@"; do tool[${t%%=*}]=${t#*=}; done

mkdir "$out/a_directory"
: >"$out/empty"
truncate -s 17M "$out/big"
cp "$models/lwr.yaml" "$out/locked" && chmod 000 "$out/locked"
cp "$models/lwr.yaml" "$out/bad_"$'\xff'".yaml"
# How a path is printed in messages: bytes that are not UTF-8 as \xNN.
declare -A shown=(
  [a_directory]="$out/a_directory" [empty]="$out/empty" [big]="$out/big" [locked]="$out/locked"
  [absent]="$out/absent.yaml" ["bad_"$'\xff'".yaml"]="$out/bad_\\xFF.yaml" ["gone_"$'\xc3'".yaml"]="$out/gone_\\xC3.yaml"
)
as_user=()
[ "$(id -u)" -eq 0 ] && as_user=(setpriv --reuid=65534 --regid=65534 --clear-groups --)

failures=0 runs=0
# expect NAME CASE COMMAND...: exit 2, stderr names the file, nothing escaped.
expect() {
  local name=$1 case=$2
  shift 2
  local err rc
  if [ "$case" = locked ]; then
    err=$(cd "$out" && "${as_user[@]}" "$@" 2>&1 >/dev/null </dev/null | tr -d '\0'; exit "${PIPESTATUS[0]}")
  else
    err=$("$@" 2>&1 >/dev/null </dev/null | tr -d '\0'; exit "${PIPESTATUS[0]}")
  fi
  rc=$?
  runs=$((runs + 1))
  local problem=""
  [ "$rc" -eq 2 ] || problem="exit $rc, expected 2"
  [[ "$err" == *"${shown[$case]}"* ]] || problem="$problem; the message does not name ${shown[$case]}"
  [[ "$err" == *"terminate called"* || "$err" == *"Aborted"* ]] && problem="$problem; an exception escaped"
  if [ -n "$problem" ]; then
    failures=$((failures + 1))
    printf 'FAIL %s with %s: %s\n  stderr: %s\n' "$name" "$case" "$problem" "$err"
  fi
}

cases=(a_directory empty big locked absent "bad_"$'\xff'".yaml" "gone_"$'\xc3'".yaml")
for c in "${cases[@]}"; do
  f="$out/$c"
  [ "$c" = absent ] && f="$out/absent.yaml"
  if [ -n "${tool[hrikd]:-}" ]; then
    expect "hrikd --model" "$c" "${tool[hrikd]}" --model "$f" --no-mlock --duration 0.1
    expect "hrikd --config" "$c" "${tool[hrikd]}" --config "$f" --no-mlock --duration 0.1
    expect "hrikd --options-file" "$c" "${tool[hrikd]}" --options-file "$f" --no-mlock --duration 0.1
  fi
  [ -n "${tool[hrik_target_sender]:-}" ] && {
    expect "hrik_target_sender --model" "$c" "${tool[hrik_target_sender]}" --model "$f" --count 1
    expect "hrik_target_sender --file" "$c" "${tool[hrik_target_sender]}" --mode replay --file "$f"
  }
  [ -n "${tool[hrik_batch]:-}" ] && {
    expect "hrik_batch --model" "$c" "${tool[hrik_batch]}" --model "$f" --in /dev/null
    expect "hrik_batch --config" "$c" "${tool[hrik_batch]}" --model "$models/lwr.yaml" --config "$f"
    # Targets files are streamed: their limit is 1 TiB, not the descriptions' 16 MiB.
    [ "$c" != big ] && expect "hrik_batch --in" "$c" "${tool[hrik_batch]}" --model "$models/lwr.yaml" --in "$f"
  }
  [ -n "${tool[hrik_selfmotion]:-}" ] && expect "hrik_selfmotion --model" "$c" "${tool[hrik_selfmotion]}" --model "$f" --out "$out/sm"
  for b in hrik_bench_kinematics hrik_bench_arm_ik hrik_bench_whole_body hrik_experiment; do
    [ -n "${tool[$b]:-}" ] && expect "$b --model" "$c" "${tool[$b]}" --model "$f"
  done
done
# An output that cannot be written: named, exit 2.
if [ -n "${tool[hrik_batch]:-}" ]; then
  shown[out_dir]="$out/a_directory"
  expect "hrik_batch --out" out_dir "${tool[hrik_batch]}" --model "$models/lwr.yaml" --make-targets 1 --out "$out/a_directory"
fi
# Models hrikd cannot start with, though they load: exit 2, the model file
# named and what is wrong with it.
if [ -n "${tool[hrikd]:-}" ]; then
  cp "$models/lwr.urdf" "$models/justin.urdf" "$out/"
  printf 'urdf: lwr.urdf\narms: []\n' >"$out/no_arm.yaml"
  sed 's/^    offset: 0.0$/    offset: 100.0/' "$models/justin.yaml" >"$out/passive_outside.yaml"
  declare -A said=([no_arm]="has no arm" [passive_outside]="joint 'torso_4' at")
  for c in no_arm passive_outside; do
    shown[$c]="$out/$c.yaml"
    expect "hrikd --model ($c)" "$c" "${tool[hrikd]}" --model "$out/$c.yaml" --no-mlock --duration 0.1
    err=$("${tool[hrikd]}" --model "$out/$c.yaml" --no-mlock --duration 0.1 2>&1 >/dev/null </dev/null)
    runs=$((runs + 1))
    if [[ "$err" != *"${said[$c]}"* ]]; then
      failures=$((failures + 1))
      printf 'FAIL hrikd --model (%s): the message does not say "%s"\n  stderr: %s\n' "$c" "${said[$c]}" "$err"
    fi
  done
fi
echo "$((runs - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
