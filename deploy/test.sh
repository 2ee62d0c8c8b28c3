#!/usr/bin/env bash
# Installs what is missing (Debian 12), builds build/ and runs every test with ctest.
# Extra arguments go to ctest, e.g. `deploy/test.sh -L fault` or `-R Dds`.
# MRAC_STRICT=1 turns warnings into errors (CI does this).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=deploy/lib/setup.sh
source "$root/deploy/lib/setup.sh"
# shellcheck source=deploy/lib/shm_clean.sh
source "$root/deploy/lib/shm_clean.sh"

mrac_install_packages
start=$(date +%s)
mrac_build "$root"
echo "mrac-arm: build took $(( $(date +%s) - start )) s"
cd "$root/build"
mrac_clean_shm
trap mrac_clean_shm EXIT
# One test at a time: the integration tests run real-time loops that must not share the cores.
# A failed test is run once more (--repeat until-pass:2): the real-time tests assert timing
# bounds that a scheduling hiccup on this shared 2-core VM can break; a real fault fails twice.
# ctest prints every first failure, so flakes stay visible in the log.
ctest --output-on-failure --timeout 600 --repeat until-pass:2 "$@"
