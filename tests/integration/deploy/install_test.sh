#!/usr/bin/env bash
# Installs deploy/ and two tools (mrac-launch, mrac-monitor) into a DESTDIR and runs them from
# there without --root: they must find share/mrac-arm from their own bin/. With `deb`, the same
# from the Debian package (build/mrac-arm_*_amd64.deb, made by cpack) unpacked with dpkg-deb -x.
#   install_test.sh BUILD_DIR SCRATCH_DIR [deb]     exit 77: deb asked for, none built
set -euo pipefail
build=$1
scratch=$2
mode=${3:-cmake}
rm -rf "$scratch"
mkdir -p "$scratch"
trap 'rm -rf "$scratch/root"' EXIT
root="$scratch/root"
if [[ $mode == deb ]]; then
  debs=("$build"/mrac-arm_*_amd64.deb)
  if [[ ! -f ${debs[0]} ]]; then
    echo "no package: cmake --build build --target mrac_tools && (cd build && cpack)" >&2
    exit 77
  fi
  dpkg-deb -x "${debs[0]}" "$root"
  dpkg-deb -f "${debs[0]}" Depends | grep -q libfastrtps ||
    { echo "the package does not depend on Fast DDS" >&2; exit 1; }
else
  for component in deploy mrac_launcher mrac_monitor; do
    DESTDIR="$root" cmake --install "$build" --prefix /usr --component "$component" > /dev/null
  done
fi
share="$root/usr/share/mrac-arm"
for f in usr/bin/mrac-launch usr/bin/mrac-monitor usr/share/mrac-arm/deploy/dds/loopback.xml \
         usr/share/mrac-arm/deploy/launch/multihost.yaml usr/share/mrac-arm/deploy/robots/arm4.yaml \
         usr/share/mrac-arm/deploy/control/paper.yaml usr/lib/systemd/system/mrac-joint@.service \
         usr/lib/systemd/system/mrac.target usr/lib/systemd/system-generators/mrac-host-generator \
         usr/share/doc/mrac-arm/deployment.md; do
  [[ -e "$root/$f" ]] || { echo "not installed: /$f" >&2; exit 1; }
done
cd "$scratch"  # not the source tree: nothing may be found from the working directory
# The launcher resolves the root from its own location and hands it to every process.
plan=$("$root/usr/bin/mrac-launch" "$share/deploy/launch/sim.yaml" --dry-run --out "$scratch/out")
grep -q -- "--root $share " <<< "$plan" || { echo "root not found from bin/: $plan" >&2; exit 1; }
echo "mrac-launch --dry-run: root $share"
# A deployment file without --host prints the plan and exits 2.
set +e
where=$("$root/usr/bin/mrac-launch" "$share/deploy/launch/multihost.yaml" 2>&1)
code=$?
set -e
[[ $code == 2 ]] && grep -q "on joints12 (10.77.14.2): joint1, joint2" <<< "$where" ||
  { echo "no plan (exit $code): $where" >&2; exit 1; }
# A DDS tool loads the installed loopback profile (a missing one is a hard error before any
# output). Nothing runs on the domain: it prints its empty view and exits 1 after 5 s.
out=$(timeout 30 "$root/usr/bin/mrac-monitor" --once --domain 231 2>&1) || true
grep -q "safety:" <<< "$out" && ! grep -q "DDS profile '" <<< "$out" ||
  { echo "mrac-monitor did not start with the installed profile: $out" >&2; exit 1; }
echo "installed mrac-monitor ran: $(head -n 1 <<< "$out")"
