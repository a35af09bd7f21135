#!/usr/bin/env python3
"""tests/e2e/p2os_fake.py: stand-ins for what MobileSim does, for the P2OS
end-to-end tests (tests/e2e/p2os_models.sh). Written from the protocol in
docs/p2os.md, not from any other program.

  p2os_fake.py robot SUBCLASS
      a robot on a new pseudo-terminal (prints "fake: robot on /dev/pts/N"):
      answers SYNC0, SYNC1, SYNC2 (name r1, type Pioneer, the subclass),
      after OPEN sends a SIP every 0.1 s (standing still, sonar 3 at 1000
      range units, the others 4000, then the I/O block and newer firmware's
      fields as MobileSim does); at SIGTERM prints "fake: opens N sips M".
  p2os_fake.py reset-proxy PORT TARGET
      listens on 127.0.0.1:PORT; resets the first connection as soon as it
      is accepted, forwards the others to 127.0.0.1:TARGET; prints
      "proxy: listening", then "proxy: reset" / "proxy: forwarded" per
      connection. Loopback only.
"""
import os
import select
import signal
import socket
import struct
import sys
import threading
import time
import tty


def checksum(body):
    c, i = 0, 0
    while len(body) - i > 1:
        c = (c + ((body[i] << 8) | body[i + 1])) & 0xFFFF
        i += 2
    if i < len(body):
        c ^= body[i]
    return c


def packet(ptype, data=b""):
    body = bytes([ptype]) + data
    c = checksum(body)
    return b"\xfa\xfb" + bytes([len(body) + 2]) + body + bytes([c >> 8, c & 0xFF])


def sip():
    head = struct.pack("<HHhhhBHhHBB", 1000, 2000, 0, 0, 0, 130, 0, 0, 0x1F, 0, 8)
    sonars = b"".join(struct.pack("<BH", i, 1000 if i == 3 else 4000) for i in range(8))
    io = struct.pack("<HBBB", 0, 0, 0, 0)
    return packet(0x32, head + sonars + io + bytes(12))


def commands(buf):
    """The command types in buf (bytearray, consumed)."""
    out = []
    while True:
        i = buf.find(b"\xfa\xfb")
        if i < 0:
            del buf[:max(0, len(buf) - 1)]
            return out
        del buf[:i]
        if len(buf) < 3 or len(buf) < 3 + buf[2]:
            return out
        out.append(buf[3])
        del buf[:3 + buf[2]]


def robot(subclass):
    master, slave = os.openpty()
    tty.setraw(slave)
    print("fake: robot on %s" % os.ttyname(slave), flush=True)
    counts = {"opens": 0, "sips": 0}

    def bye(*_):
        print("fake: opens %d sips %d" % (counts["opens"], counts["sips"]), flush=True)
        sys.exit(0)

    signal.signal(signal.SIGTERM, bye)
    buf = bytearray()
    synced = opened = False
    next_sip = 0.0
    while True:
        r, _, _ = select.select([master], [], [], 0.01)
        if r:
            buf += os.read(master, 512)
        for t in commands(buf):
            if opened:
                if t == 2:  # CLOSE
                    opened = synced = False
            elif synced and t == 1:  # OPEN
                opened = True
                counts["opens"] += 1
            elif t <= 2:  # SYNC0, SYNC1, SYNC2
                names = b"r1\0Pioneer\0" + subclass.encode() + b"\0" if t == 2 else b""
                os.write(master, packet(t, names))
                synced = t == 2
        if opened and time.monotonic() >= next_sip:
            next_sip = time.monotonic() + 0.1
            os.write(master, sip())
            counts["sips"] += 1


def pipe(a, b):
    try:
        while True:
            d = a.recv(4096)
            if not d:
                break
            b.sendall(d)
    except OSError:
        pass
    for s in (a, b):
        try:
            s.shutdown(socket.SHUT_RDWR)
        except OSError:
            pass


def reset_proxy(port, target):
    ls = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    ls.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    ls.bind(("127.0.0.1", port))
    ls.listen(4)
    print("proxy: listening", flush=True)
    first = True
    while True:
        c, _ = ls.accept()
        if first:
            first = False
            # Linger 0: the close is a reset, right after the accept.
            c.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
            c.close()
            print("proxy: reset", flush=True)
            continue
        t = socket.create_connection(("127.0.0.1", target))
        print("proxy: forwarded", flush=True)
        threading.Thread(target=pipe, args=(c, t), daemon=True).start()
        threading.Thread(target=pipe, args=(t, c), daemon=True).start()


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "robot":
        robot(sys.argv[2])
    elif len(sys.argv) == 4 and sys.argv[1] == "reset-proxy":
        reset_proxy(int(sys.argv[2]), int(sys.argv[3]))
    else:
        sys.stderr.write(__doc__)
        sys.exit(2)
