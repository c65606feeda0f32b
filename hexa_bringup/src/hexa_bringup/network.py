"""Which addresses the ROS graph listens on (Linux /proc), for the loopback check.

ROS 1 has no authentication: whoever reaches the master or a node's XML-RPC/TCPROS port can
publish, call services and shut nodes down. The master and every node bind to all interfaces
unless ROS_IP / ROS_HOSTNAME name a loopback address; scripts/env.sh and sim.launch keep hexa on
127.0.0.1 unless the user chose otherwise (README "Network"). The status line warns when the
master is reachable from the network, and hexa_test's loopback test checks every process.
"""
import ipaddress
import os
import socket
import struct

_LISTEN = "0A"  # TCP state in /proc/net/tcp


def _decode(hex_address, family):
    host, port = hex_address.split(":")
    raw = bytes.fromhex(host)
    if family == socket.AF_INET:
        packed = struct.pack("<I", struct.unpack(">I", raw)[0])
    else:  # four 32-bit words, each in host (little-endian) order
        packed = b"".join(struct.pack("<I", struct.unpack(">I", raw[i:i + 4])[0]) for i in range(0, 16, 4))
    return socket.inet_ntop(family, packed), int(port, 16)


def listening_sockets(pid):
    """[(address, port)] of the TCP sockets process `pid` listens on; [] if it is gone."""
    inodes = set()
    fd_dir = "/proc/%d/fd" % pid
    try:
        fds = os.listdir(fd_dir)
    except OSError:
        return []
    for fd in fds:
        try:
            target = os.readlink(os.path.join(fd_dir, fd))
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[len("socket:["):-1])
    out = []
    for path, family in (("/proc/net/tcp", socket.AF_INET), ("/proc/net/tcp6", socket.AF_INET6)):
        try:
            with open(path) as f:
                lines = f.readlines()[1:]
        except OSError:
            continue
        for line in lines:
            fields = line.split()
            if fields[3] == _LISTEN and fields[9] in inodes:
                out.append(_decode(fields[1], family))
    return out


def exposed(sockets):
    """The (address, port) pairs of `sockets` that are not loopback-only."""
    return [(a, p) for a, p in sockets if not ipaddress.ip_address(a).is_loopback]


def graph_pids(master_uri=None):
    """{name: pid} of the master ("/master") and every node registered with it."""
    import rosgraph
    import rosnode
    from xmlrpc.client import ServerProxy
    master = rosgraph.Master("/hexa_network_check", master_uri=master_uri)
    pids = {"/master": master.getPid()}
    for name in rosnode.get_node_names():
        try:
            code, _, pid = ServerProxy(rosnode.get_api_uri(master, name)).getPid("/hexa_network_check")
        except Exception:  # a node that went away meanwhile
            continue
        if code == 1:
            pids[name] = pid
    return pids
