# Sourced by every hexa script: Debian's ROS lives in /usr and needs /usr/bin/python3 (a pyenv
# python3 earlier on PATH has no catkin_pkg, rospy or numpy).
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
HEXA_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
HEXA_WS="${HEXA_WS:-${HEXA_ROOT}/.ws}"
export HEXA_ROOT HEXA_WS
export ROS_PYTHON_VERSION=3
export PYTHONDONTWRITEBYTECODE=1

hexa_source_ws() {
  if [ ! -f "${HEXA_WS}/devel/setup.bash" ]; then
    echo "hexa: workspace not built yet (${HEXA_WS}/devel/setup.bash missing): run scripts/setup.sh" >&2
    return 1
  fi
  # setup.bash is not written for `set -u`.
  set +u
  # shellcheck disable=SC1091
  source "${HEXA_WS}/devel/setup.bash"
  set -u
}

# ROS 1 has no authentication: anyone who reaches the master can publish, call services and
# kill nodes. The master, and every node's XML-RPC and TCPROS server, bind to all interfaces
# unless ROS_IP or ROS_HOSTNAME names a loopback address, so hexa keeps everything on loopback
# unless the user chose a network address himself (README "Network").
if [ -z "${ROS_IP:-}" ] && [ -z "${ROS_HOSTNAME:-}" ]; then
  export ROS_IP=127.0.0.1
fi
