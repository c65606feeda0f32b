#!/usr/bin/env bash
# Sets up (installs missing Debian packages, builds) and starts the simulation on its default
# scenario: the paper's hexacopter hovering in attitude mode under the DI controller, paced to
# wall time. Extra arguments go to roslaunch, e.g. `scripts/sim.sh controller:=pid rviz:=true`.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"

"${HEXA_ROOT}/scripts/setup.sh"
hexa_source_ws
exec roslaunch hexa_bringup sim.launch "$@"
