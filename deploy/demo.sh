#!/usr/bin/env bash
# The main job: installs what is missing (Debian 12), builds build/, then runs the demo on the
# simulated arm. Output lands in out/. Takes a few minutes after the build.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=deploy/lib/setup.sh
source "$root/deploy/lib/setup.sh"

mrac_install_packages
mrac_build "$root"
bin="$root/build/bin"
out="$root/out"
py=/usr/bin/python3
mkdir -p "$out/distributed"
domain=$(( 100 + $$ % 100 ))
port=$(( 30000 + ($$ % 5000) * 2 ))
failed=0

echo
echo "== 0. Commissioning: each joint's model identified on the simulated arm (mrac-commission) =="
echo "   (no model given; every RMS below uses these nominal models, docs/commissioning.md)"
mkdir -p "$out/commission"
"$bin/mrac-commission" --in-process --root "$root" --out "$out/commission/commissioned.yaml" \
  --json "$out/commission/commissioned.json"

echo
echo "== 1. The paper's experiment in one process (mrac-experiment --commission) =="
"$bin/mrac-experiment" --scenario paper --commission --root "$root" --out "$out/experiment" \
  --json "$out/experiment/paper.json"

echo
echo "== 2. The same experiment through the distributed system, in lock-step =="
echo "   (arm simulator, gateway, 4 joint controllers, planner, supervisor, recorder; DDS + CAN-ETH)"
reports=()
for spec in slow:20 fast:10; do
  speed=${spec%%:*}
  period=${spec##*:}
  csvs=()
  for law in pid tde_ntsm mrac mrac_dr; do
    run="$out/distributed/${law}_${speed}"
    rm -rf "$run"
    if "$bin/mrac-launch" "$root/deploy/launch/sim.yaml" --root "$root" --lockstep --law "$law" \
         --trajectory "sine:T=$period" --duration-s 40 --domain "$domain" --out "$run" \
         --set "can_port_sim=$port" --set "can_port_gw=$((port + 1))" --set bus_log=true \
         --timeout-s 300 --set "control=$out/commission/commissioned.yaml" \
         > "$run.launch.log" 2>&1 &&
       "$bin/mrac-report" "$run" --law "$law" --speed "$speed" --period-s "$period" \
         --duration-s 40 --json "$run/report.json"; then
      reports+=("$run/report.json")
      cp "$run/run.csv" "$out/distributed/distributed_${law}_${speed}.csv"
      csvs+=("$out/distributed/distributed_${law}_${speed}.csv")
    else
      echo "demo: the distributed run $law/$speed failed; see $run.launch.log and $run/logs/" >&2
      failed=1
    fi
  done
  if [[ ${#csvs[@]} -gt 0 ]]; then
    "$py" "$root/tools/plot_runs.py" --title "distributed, lock-step, T = $period s" \
      --out "$out/distributed/figure_${speed}.png" "${csvs[@]}" ||
      echo "demo: warning: the $speed figure could not be made" >&2
  fi
done
if [[ ${#reports[@]} -gt 0 ]]; then
  "$py" "$root/tools/demo_table.py" "$out/experiment/paper.json" "${reports[@]}"
fi

echo
echo "== 3. 10 s of MRAC in real time at 100 Hz =="
run="$out/realtime_mrac_100hz"
rm -rf "$run"
if "$bin/mrac-launch" "$root/deploy/launch/sim.yaml" --root "$root" --law mrac \
     --trajectory sine:T=10 --duration-s 10 --rate 100 --domain "$domain" --out "$run" \
     --set "can_port_sim=$port" --set "can_port_gw=$((port + 1))" --set bus_log=true --timeout-s 120 \
     > "$run.launch.log" 2>&1; then
  "$py" "$root/tools/rt_summary.py" "$run"
else
  echo "demo: the real-time run failed; see $run.launch.log and $run/logs/" >&2
  failed=1
fi

echo
echo "Figures: $out/experiment/*.png (in-process) and $out/distributed/figure_*.png (distributed)."
echo "Recordings and logs: $out/distributed/<law>_<speed>/ and $run/."
exit "$failed"
