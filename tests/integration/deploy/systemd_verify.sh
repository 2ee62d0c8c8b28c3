#!/usr/bin/env bash
# systemd-analyze verify on every unit of deploy/systemd, with the drop-ins mrac-host-generator
# makes from host.env.example. ExecStart= paths point at stand-ins in a scratch folder (verify
# wants existing executables). Also checks that verify would catch a bad limit in a drop-in.
#   systemd_verify.sh SOURCE_DIR SCRATCH_DIR        exit 77: systemd-analyze is missing
set -euo pipefail
src=$1
scratch=$2
if ! command -v systemd-analyze >/dev/null; then
  echo "systemd-analyze is not installed: cannot verify the units" >&2
  exit 77
fi
rm -rf "$scratch"
mkdir -p "$scratch/bin" "$scratch/units"
trap 'rm -rf "$scratch"' EXIT
for b in mrac-joint mrac-gateway mrac-supervisor mrac-planner mrac-record; do
  printf '#!/bin/sh\n' > "$scratch/bin/$b"
  chmod +x "$scratch/bin/$b"
done
for f in "$src"/deploy/systemd/*.service "$src"/deploy/systemd/mrac.target; do
  sed "s#/usr/bin/#$scratch/bin/#" "$f" > "$scratch/units/$(basename "$f")"
done
MRAC_HOST_ENV="$src/deploy/systemd/host.env.example" \
  sh "$src/deploy/systemd/mrac-host-generator" "$scratch/units"
grep -q '^CPUAffinity=1$' "$scratch/units/mrac-joint@.service.d/50-mrac-host.conf"
grep -q '^LimitRTPRIO=60$' "$scratch/units/mrac-gateway.service.d/50-mrac-host.conf"
grep -q '^LimitMEMLOCK=infinity$' "$scratch/units/mrac-planner.service.d/50-mrac-host.conf"
units=(mrac-joint@1.service mrac-gateway.service mrac-supervisor.service mrac-planner.service
       mrac-recorder.service mrac.target)
cd "$scratch/units"
verify() { SYSTEMD_LOG_LEVEL=notice systemd-analyze verify --man=no "${units[@]/#/$scratch/units/}" 2>&1; }
# The template instance file: verify loads mrac-joint@1.service from the template by path.
cp mrac-joint@.service mrac-joint@1.service
if ! out=$(verify) || [[ -n $out ]]; then
  echo "systemd-analyze verify failed:" >&2
  echo "$out" >&2
  exit 1
fi
echo "systemd-analyze verify: ${#units[@]} units clean"
# A broken drop-in must show: otherwise the check above proved nothing about them.
echo 'LimitRTPRIO=notanumber' >> mrac-gateway.service.d/50-mrac-host.conf
if out=$(verify) && [[ -z $out ]]; then
  echo "systemd-analyze verify did not see a bad drop-in" >&2
  exit 1
fi
echo "a bad drop-in is reported: ${out%%$'\n'*}"
