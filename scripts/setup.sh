#!/usr/bin/env bash
# Installs the Debian packages hexa needs (only those missing) and builds the catkin workspace
# in .ws/ (the repository root is the catkin source space, linked as .ws/src/hexa).
#   scripts/setup.sh              install + build (Release)
#   HEXA_SKIP_APT=1 scripts/setup.sh   build only
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"

install_missing_packages() {
  local wanted missing=()
  wanted=$(grep -v '^\s*#' "${HEXA_ROOT}/scripts/apt-packages.txt" | tr -s ' \n' ' ')
  for p in ${wanted}; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "hexa: installing ${#missing[@]} Debian packages: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  ${sudo} apt-get update -qq
  DEBIAN_FRONTEND=noninteractive ${sudo} apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

configure_workspace() {
  mkdir -p "${HEXA_WS}/src"
  # The catkin crawler must not walk back into the workspace through the source link.
  touch "${HEXA_WS}/CATKIN_IGNORE"
  [ -L "${HEXA_WS}/src/hexa" ] || ln -sfn "${HEXA_ROOT}" "${HEXA_WS}/src/hexa"
  # Configured once: changing the cmake arguments forces every package to re-run CMake.
  if [ ! -d "${HEXA_WS}/.catkin_tools" ]; then
    (cd "${HEXA_WS}" && catkin init >/dev/null &&
      catkin config --cmake-args -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
        -DCATKIN_ENABLE_TESTING=ON >/dev/null)
  fi
  # Arguments added since: appended when missing, so a workspace configured before them gets them
  # too (catkin build sees the changed arguments and re-runs CMake in every package) and nothing
  # set by hand is lost. compile_commands.json in each build/<pkg> is what lint.sh's clang-tidy
  # reads.
  # (The configuration is read whole first: with pipefail, grep -q closing the pipe early would
  # fail catkin with EPIPE and append the argument again on every run.)
  local arg config
  for arg in -DCMAKE_EXPORT_COMPILE_COMMANDS=ON; do
    config=$(cd "${HEXA_WS}" && catkin config)
    if ! grep -q -- "${arg}" <<<"${config}"; then
      (cd "${HEXA_WS}" && catkin config --append-args --cmake-args "${arg}" >/dev/null)
    fi
  done
}

[ "${HEXA_SKIP_APT:-0}" = "1" ] || install_missing_packages
configure_workspace
echo "hexa: building workspace ${HEXA_WS}"
(cd "${HEXA_WS}" && catkin build --no-status --summarize -j2 "$@")
