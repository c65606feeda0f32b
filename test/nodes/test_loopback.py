#!/usr/bin/python3
"""System test (rostest loopback.test): the graph stays on loopback.

ROS 1 has no authentication, so hexa keeps the graph on 127.0.0.1 unless the user sets ROS_IP
or ROS_HOSTNAME (scripts/env.sh for the master, sim.launch's <env> for the nodes). With the
environment of the README's test command, for every process registered with the master, read
from /proc (hexa_bringup.network):
- the master and every rospy node (scenario player, status line, this test) listen on loopback
  only, XML-RPC and TCPROS alike;
- a roscpp process (the nodelet manager, rosout) listens on loopback except for its XML-RPC
  server: xmlrpcpp binds every interface and has no setting for it (ROS_IP only changes the
  address roscpp advertises). The test allows exactly that socket, identified by the node's own
  URI, and nothing else; README "Network" says what it means and what to do about it.
"""
import os
import sys
import time
import unittest

import rospy
import rostest

import systest_common as sc
from hexa_bringup import network

ROSPY_NODES = ("/master", "/hexa/scenario_player", "/hexa/status")  # and this test


def xmlrpc_ports(names):
    """{pid: {XML-RPC server port}} of the nodes `names` (from their URIs at the master)."""
    import rosgraph
    import rosnode
    from urllib.parse import urlparse
    from xmlrpc.client import ServerProxy
    master = rosgraph.Master("/test_loopback")
    ports = {}
    for name in names:
        uri = rosnode.get_api_uri(master, name)
        code, _, pid = ServerProxy(uri).getPid("/test_loopback")
        if code == 1:
            ports.setdefault(pid, set()).add(urlparse(uri).port)
    return ports


class Loopback(unittest.TestCase):
    def test_every_process_listens_on_loopback_only(self):
        v = sc.Vehicle("/hexa")
        self.assertTrue(v.wait_first_state(120))
        # Wait (bounded) until the whole graph has registered: manager, player, status.
        end = time.monotonic() + 60
        while time.monotonic() < end:
            pids = network.graph_pids()
            if {"/hexa/manager", "/hexa/scenario_player", "/hexa/status"} <= set(pids):
                break
            time.sleep(0.2)
        for name in ("/hexa/manager", "/hexa/scenario_player", "/hexa/status"):
            self.assertIn(name, pids)
        rospy_nodes = ROSPY_NODES + (rospy.get_name(),)
        roscpp_xmlrpc = xmlrpc_ports([n for n in pids if n not in rospy_nodes])
        checked = 0
        for name, pid in sorted(pids.items()):
            sockets = network.listening_sockets(pid)
            if pid == os.getpid() or name == "/master":
                self.assertTrue(sockets, "%s (pid %d) listens on nothing?" % (name, pid))
            allowed = set() if name in rospy_nodes else roscpp_xmlrpc.get(pid, set())
            open_ports = [(a, p) for a, p in network.exposed(sockets) if p not in allowed]
            self.assertEqual(open_ports, [], "%s (pid %d) listens on %s" % (name, pid, sockets))
            checked += len(sockets)
        rospy.loginfo("%d processes, %d listening sockets, on loopback except roscpp's XML-RPC servers %s: %s",
                      len(set(pids.values())), checked, roscpp_xmlrpc, sorted(pids))

    def test_the_exposed_check_sees_an_open_socket(self):
        import socket
        s = socket.socket()
        s.bind(("0.0.0.0", 0))
        s.listen(1)
        try:
            mine = network.listening_sockets(os.getpid())
            self.assertIn(("0.0.0.0", s.getsockname()[1]), mine)
            self.assertEqual(network.exposed(mine), [("0.0.0.0", s.getsockname()[1])])
        finally:
            s.close()


if __name__ == "__main__":
    rospy.init_node("test_loopback")
    rostest.rosrun("hexa_test", "loopback", Loopback, sys.argv)
