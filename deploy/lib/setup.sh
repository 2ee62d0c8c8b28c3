# Shared by deploy/test.sh and deploy/demo.sh: install what is missing, then build build/.
# Sourced, not executed.

MRAC_PACKAGES=(
  g++ cmake make pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libspdlog-dev libyaml-cpp-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  tshark python3-matplotlib iproute2 tmux
  cyclonedds-dev cyclonedds-tools can-utils
)

mrac_missing_packages() {
  local pkg missing=()
  for pkg in "${MRAC_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${db:Status-Abbrev}' "$pkg" 2>/dev/null | grep -q '^ii'; then
      missing+=("$pkg")
    fi
  done
  echo "${missing[@]}"
}

mrac_install_packages() {
  local missing
  missing=$(mrac_missing_packages)
  if [[ -z "$missing" ]]; then
    return 0
  fi
  if [[ $(id -u) -ne 0 ]]; then
    echo "mrac-arm: missing Debian packages: $missing" >&2
    echo "Install them with:" >&2
    echo "  sudo apt-get update && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y $missing" >&2
    exit 1
  fi
  echo "mrac-arm: installing $missing"
  apt-get update
  # shellcheck disable=SC2086
  DEBIAN_FRONTEND=noninteractive apt-get install -y $missing
}

# Configures and builds the release preset incrementally in build/. MRAC_STRICT=1 or 0 sets
# warnings-as-errors; unset, the build keeps what it was configured with (a fresh one: off),
# so that demo.sh after a strict test.sh does not rebuild everything.
mrac_build() {
  local root=$1
  local args=()
  if [[ -n "${MRAC_STRICT:-}" ]]; then
    args+=("-DMRAC_STRICT=$([[ "$MRAC_STRICT" == 1 ]] && echo ON || echo OFF)")
  fi
  (cd "$root" && cmake --preset release "${args[@]}" >/dev/null)
  (cd "$root" && cmake --build --preset release)
}
