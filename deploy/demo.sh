#!/usr/bin/env bash
# The main job: installs what is missing (Debian 12), builds build/, then runs the demo.
# Output lands in out/.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=deploy/lib/setup.sh
source "$root/deploy/lib/setup.sh"

mrac_install_packages
mrac_build "$root"
bin="$root/build/bin"
out="$root/out"
mkdir -p "$out"

echo
echo "== mrac-arm demo =="
echo "What exists so far: the build, the loopback DDS profile and the IDL topic types."
echo "The control laws, the arm simulator and the distributed services are not built yet;"
echo "this demo runs only what exists and says so."
echo
echo "-- Two processes exchange 500 JointState samples at 100 Hz over the loopback profile --"
domain=$(( 100 + $$ % 100 ))
"$bin/dds_peer" --role sub --count 500 --deadline-ms 30 --timeout-s 30 --domain "$domain" &
sub=$!
"$bin/dds_peer" --role pub --count 500 --rate-hz 100 --deadline-ms 30 --domain "$domain"
wait "$sub"
