#!/usr/bin/env bash
# Inside the fresh Debian 12 that run_package_check.sh made (an mmdebstrap
# hook: ROOT has /proc, /sys and /dev mounted): installs the package with apt,
# then checks the systemd unit with systemd-analyze verify (and that verify
# does catch a broken copy), the options file (a conffile, read by hrikd, its
# errors naming file and line, exit 2), and runs the installed hrikd on it in
# a private network namespace: the demo for a few seconds, stopped by SIGTERM
# (exit 0, the latency table printed). Each check prints "check: ...".
# Usage: check_installed.sh ROOT DEB IN_PRIVATE_NETWORK
set -euo pipefail
root=$1 deb=$2 private_net=$3
fail() { echo "check: FAILED: $*"; exit 1; }
in_root() { chroot "$root" "$@"; }

cp "$deb" "$root/tmp/"
in_root apt-get install -y -q --no-install-recommends "/tmp/$(basename "$deb")" || fail "apt could not install the package"
echo "check: apt installed $(basename "$deb") with its dependencies"
for exe in "$root"/usr/bin/hrik*; do
  missing=$(in_root ldd "/usr/bin/$(basename "$exe")" | grep 'not found' || true)
  [ -z "$missing" ] || fail "$(basename "$exe") needs libraries the package does not depend on: $missing"
done
echo "check: every installed tool finds all its shared libraries ($(ls "$root"/usr/bin/hrik* | wc -l) tools)"

unit=/usr/lib/systemd/system/hrikd.service
[ -f "$root$unit" ] || fail "no $unit"
report=$(in_root systemd-analyze verify hrikd.service 2>&1) || fail "systemd-analyze verify: $report"
[ -z "$report" ] || fail "systemd-analyze verify complains: $report"
for key in LimitRTPRIO= LimitMEMLOCK= CPUAffinity= Restart=on-failure "ExecStart=/usr/bin/hrikd --options-file /etc/hrik/hrikd.conf"; do
  grep -q "^$key" "$root$unit" || fail "$unit has no $key"
done
# verify must see a broken unit: a bad value and a missing binary.
sed -e 's/^LimitRTPRIO=.*/LimitRTPRIO=ninety/' -e 's|^ExecStart=/usr/bin/hrikd|ExecStart=/usr/bin/hrikd-missing|' \
  "$root$unit" >"$root/tmp/hrikd.service"
broken=$(in_root systemd-analyze verify /tmp/hrikd.service 2>&1) && fail "verify passed a broken unit"
[[ "$broken" == *ninety* && "$broken" == *hrikd-missing* ]] || fail "verify missed a broken line: $broken"
echo "check: systemd-analyze verify passes hrikd.service and reports a broken copy"

in_root dpkg-query -W -f='${Conffiles}\n' hrik | grep -q '^ /etc/hrik/hrikd.conf ' || fail "/etc/hrik/hrikd.conf is not a conffile"
printf 'model = /usr/share/hrik/models/lwr.yaml\nloop-priority = 100\n' >"$root/tmp/bad.conf"
rc=0
err=$(in_root hrikd --options-file /tmp/bad.conf 2>&1 >/dev/null) || rc=$?
[ "$rc" -eq 2 ] || fail "a bad options file: exit $rc, expected 2"
[[ "$err" == *"/tmp/bad.conf: line 2 (loop-priority): '100' is not a whole number in [0, 99]"* ]] ||
  fail "a bad options file: the message does not name file, line and option: $err"
echo "check: an error in an options file names the file, the line and the option, exit 2"

# The service's options file as installed; the command line overrides its
# priorities (a CI machine grants no real-time guarantees) and adds the demo.
cat >"$root/tmp/run_hrikd.sh" <<'SCRIPT'
hrikd --options-file /etc/hrik/hrikd.conf --loop-priority 0 --ik-priority 0 --lcm-priority 0 \
  --print-period 1 --demo >/tmp/hrikd.out 2>&1 &
pid=$!
i=0
until grep -q '^t= *2' /tmp/hrikd.out || [ $i -ge 300 ]; do sleep 0.1; i=$((i + 1)); done
kill -TERM $pid
wait $pid
echo "exit $?" >>/tmp/hrikd.out
SCRIPT
"$private_net" chroot "$root" /bin/sh /tmp/run_hrikd.sh
out=$(cat "$root/tmp/hrikd.out")
printf '%s\n' "$out" | sed 's/^/  /'
[[ "$out" == *"hrikd: model /usr/share/hrik/models/justin.yaml (18 joints, 2 arms)"* ]] || fail "hrikd did not take the model from the options file"
[[ "$out" == *"hrik-loop: normal scheduling (priority 0 requested)"* ]] || fail "the command line did not override the priority"
# (the status line of second 2: printed on the print period's tick, its uptime may read 2.0-2.9 s)
[[ "$out" =~ t=\ *2\.[0-9]s\ targets= ]] || fail "hrikd ran no 2 s of the demo"
[[ "$out" == *"latency over"* && "$out" == *"end_to_end"* ]] || fail "no latency table after SIGTERM"
[[ "$out" == *"exit 0" ]] || fail "hrikd did not exit 0 on SIGTERM"
solved=$(printf '%s\n' "$out" | sed -n 's/^t= *2\.[0-9]s targets=[0-9]* solved=\([0-9]*\).*/\1/p' | head -1)
[ "${solved:-0}" -gt 0 ] || fail "the installed hrikd solved no demo target"
echo "check: the installed hrikd ran the demo on the installed options file ($solved targets solved in 2 s) and stopped on SIGTERM with exit 0"
