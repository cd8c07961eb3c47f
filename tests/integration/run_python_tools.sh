#!/usr/bin/env bash
# The Python tools keep working against a running daemon: records a few
# seconds of the demo with lcm-logger, plots the log, and reads one stats
# table with the monitor. Run inside tools/in_private_network.sh.
# Usage: run_python_tools.sh HRIKD PYTHON LCMTYPES_PYTHONPATH SOURCE_DIR OUT_DIR
set -euo pipefail
hrikd=$1
python=$2
export PYTHONPATH=$3
src=$4
out=$5
url='udpm://239.255.76.67:7667?ttl=0'
rm -rf "$out" && mkdir -p "$out"
"$hrikd" --demo --duration 6 --print-period 0 --loop-priority 0 --ik-priority 0 --no-mlock --lcm-url "$url" \
  > "$out/hrikd.txt" &
daemon=$!
lcm-logger --quiet --lcm-url="$url" "$out/run.lcmlog" &
logger=$!
timeout 20 "$python" "$src/tools/monitor/hrik_monitor.py" --once --lcm-url "$url" > "$out/monitor.txt"
sleep 3
kill -INT $logger
wait $logger || true
wait $daemon
"$python" "$src/tools/plot/plot_lcm_log.py" "$out/run.lcmlog" --out "$out"
grep -q "ik_compute" "$out/monitor.txt"
grep -q "loss: socket drops 0" "$out/monitor.txt"
grep -q "target seq gaps" "$out/monitor.txt"
grep -q "latency over" "$out/hrikd.txt"
test -s "$out/latency_histograms.png"
test -s "$out/joint_trajectories.png"
echo "python tools: monitor, logger and plots OK"
