#!/bin/bash
# Prints one table with the step-response metrics of every library-level scenario (Figs. 8, 9,
# 10, inertia +-30 %, torque disturbances) for DI, DI without adaptation and the Euler PID
# baseline side by side. Arguments are passed to the compare_controllers executable:
#   --motor bypass|pid|ideal   --allocator pseudo_inverse|sequential_desaturation   --csv
#   --only SCENARIO            --set KEY=VALUE (gains, see src/tools/compare_controllers.cpp)
# The executable is built with the package tests (catkin build hexa_sim with
# CATKIN_ENABLE_TESTING=ON, the default of this workspace). Source the workspace first.
set -euo pipefail
export PATH=/usr/bin:$PATH
exe=""
if command -v catkin_find >/dev/null 2>&1; then
  exe=$(catkin_find --first-only --libexec hexa_sim compare_controllers 2>/dev/null || true)
fi
if [ -z "$exe" ] || [ ! -x "$exe" ]; then
  for prefix in ${CMAKE_PREFIX_PATH//:/ }; do
    if [ -x "$prefix/lib/hexa_sim/compare_controllers" ]; then exe="$prefix/lib/hexa_sim/compare_controllers"; break; fi
  done
fi
if [ -z "$exe" ] || [ ! -x "$exe" ]; then
  echo "compare_controllers: executable not found; build hexa_sim with tests enabled and source devel/setup.bash" >&2
  exit 1
fi
exec "$exe" "$@"
