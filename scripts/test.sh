#!/usr/bin/env bash
# Sets up (installs missing Debian packages, builds) and runs every test of the workspace:
# gtests, rostests and the Python tool tests. Ends with one summary line; exits non-zero when a
# test fails or does not build.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"

"${HEXA_ROOT}/scripts/setup.sh"
hexa_source_ws

# Old results would be counted again: remove them.
find "${HEXA_WS}/build" -path "*/test_results/*" -name "*.xml" -delete 2>/dev/null || true
echo "hexa: running tests"
status=0
# One package after the other: rostests start their own master on a free port and the machine
# has two cores, so running them side by side only makes the timing-sensitive ones flaky.
(cd "${HEXA_WS}" && catkin build --no-status -j1 -p1 --catkin-make-args run_tests) || status=$?

echo
report=$(/usr/bin/python3 "${HEXA_ROOT}/scripts/test_summary.py" "${HEXA_WS}/build") || status=1
echo "${report}" | sed '$d'
summary=$(echo "${report}" | tail -n 1)
if [ ${status} -ne 0 ]; then
  echo "hexa tests: FAILED (${summary})"
  exit 1
fi
echo "hexa tests: passed (${summary})"
