#!/usr/bin/env bash
# tests/e2e/p2os_conn.sh: the P2OS backend's unit tests (test_p2os_conn),
# which open TCP ports on 127.0.0.1 for the MobileSim cases, inside a
# private network namespace of their own (tools/in-netns).
cd "$(dirname "$0")/../.." || exit 1
exec tools/in-netns build/tests/test_p2os_conn
