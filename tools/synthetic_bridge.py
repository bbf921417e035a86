#!/usr/bin/python3
"""A synthetic Kinect bridge: sends a hand sweep in the wire format of one bridge, the way
that bridge frames it (Synapse and OSCeleton bundle a frame, TUIO sends source/alive/set/
fseq bundles, KinectV2-OSC sends bare messages), using liblo (python3-liblo), a client
curtain did not write. Run it with Debian's /usr/bin/python3: python3-liblo is built for it.

  tools/synthetic_bridge.py --dialect synapse --port 12345 --duration 2 --speed 1.0
  tools/synthetic_bridge.py --dialect tuio --port 3333 --still 3      # a still, jittering hand
  tools/synthetic_bridge.py --control /curtain/status --port 12345 --wait-reply 2

The right hand sweeps left to right across the middle of the curtain and back; the left
hand stays low and still. --speed scales how fast (1.0 is a brisk 0.8 m/s hand).
"""
import argparse
import math
import random
import sys
import time

import liblo

RATE_HZ = 30.0


def world_to_dialect(dialect, u, v, depth_m):
    """u, v in 0..1 across the tracked area (v down); returns the dialect's coordinates."""
    if dialect == "synapse":  # 640x480 depth-image pixels, z in mm
        return 640.0 * u, 480.0 * v, depth_m * 1000.0
    if dialect == "osceleton":  # normalised 0..1 (already mirrored by OSCeleton), z = Z_mm*7.8125/10000
        return u, v, depth_m * 1000.0 * 7.8125 / 10000.0
    if dialect == "kinectv2":  # metres, camera space, +Y up; curtain's default box is x -1..1, y 0.9..-0.6
        return -1.0 + 2.0 * u, 0.9 - 1.5 * v, depth_m
    return u, v, 0.0  # tuio, pointer: normalised


def hands_at(t, args):
    if args.still > 0:
        jitter = lambda: random.gauss(0.0, args.jitter)
        return [("right", 0.5 + jitter(), 0.4 + jitter()), ("left", 0.3 + jitter(), 0.55 + jitter())]
    # A sweep across the curtain (u 0.15 -> 0.85 and back), at the middle height.
    period = 2.0 / args.speed
    phase = (t % period) / period
    u = 0.15 + 0.7 * (1.0 - abs(2.0 * phase - 1.0))
    return [("right", u, 0.3), ("left", 0.3, 0.55)]


def send_frame(target, dialect, frame, t, hands, args):
    depth = args.depth
    if dialect == "synapse":
        names = {"right": "righthand", "left": "lefthand"}
        b = liblo.Bundle()
        for side, u, v in hands:
            x, y, z = world_to_dialect(dialect, u, v, depth)
            b.add(liblo.Message("/%s_pos_screen" % names[side], ("f", x), ("f", y), ("f", z)))
        x, y, z = world_to_dialect(dialect, 0.4, 0.5, depth + 0.4)
        b.add(liblo.Message("/torso_pos_screen", ("f", x), ("f", y), ("f", z)))
        liblo.send(target, b)
    elif dialect == "osceleton":
        names = {"right": "r_hand", "left": "l_hand"}
        b = liblo.Bundle()
        for side, u, v in hands:
            x, y, z = world_to_dialect(dialect, u, v, depth)
            b.add(liblo.Message("/joint", names[side], ("i", 1), ("f", x), ("f", y), ("f", z)))
        liblo.send(target, b)
    elif dialect == "kinectv2":
        names = {"right": "HandRight", "left": "HandLeft"}
        for side, u, v in hands:
            x, y, z = world_to_dialect(dialect, u, v, depth)
            liblo.send(target, "/bodies/72057594037928243/joints/%s" % names[side], ("f", x), ("f", y), ("f", z), "Tracked")
    elif dialect == "tuio":
        b = liblo.Bundle()
        b.add(liblo.Message("/tuio/2Dcur", "source", "synthetic@127.0.0.1"))
        b.add(liblo.Message("/tuio/2Dcur", "alive", *[("i", 10 + k) for k in range(len(hands))]))
        for k, (side, u, v) in enumerate(hands):
            b.add(liblo.Message("/tuio/2Dcur", "set", ("i", 10 + k), ("f", u), ("f", v), ("f", 0.0), ("f", 0.0), ("f", 0.0)))
        b.add(liblo.Message("/tuio/2Dcur", "fseq", ("i", frame)))
        liblo.send(target, b)
    elif dialect == "pointer":
        for side, u, v in hands:
            liblo.send(target, "/curtain/pointer", side, ("f", u), ("f", v))
    else:
        raise SystemExit("unknown dialect " + dialect)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--dialect", default="synapse", choices=["synapse", "osceleton", "tuio", "kinectv2", "pointer"])
    p.add_argument("--host", default="127.0.0.1")
    p.add_argument("--port", type=int, default=12345)
    p.add_argument("--duration", type=float, default=2.0, help="seconds of hand data")
    p.add_argument("--speed", type=float, default=1.0, help="sweep speed factor")
    p.add_argument("--still", type=float, default=0.0, help="seconds of a still hand with jitter instead of a sweep")
    p.add_argument("--jitter", type=float, default=0.004, help="std-dev of the still hand's jitter, in the 0..1 range")
    p.add_argument("--depth", type=float, default=2.0, help="hand distance from the sensor, metres")
    p.add_argument("--control", help="send one control message (e.g. /curtain/status) instead of hands")
    p.add_argument("--args", nargs="*", default=[], help="arguments of the control message (i:3, s:text, f:1.5)")
    p.add_argument("--wait-reply", type=float, default=0.0, help="seconds to wait for and print a reply")
    args = p.parse_args()
    random.seed(7)

    if args.control:
        server = liblo.Server()  # one socket: the reply comes back to it
        values = []
        for a in args.args:
            kind, _, text = a.partition(":")
            values.append((kind, int(text) if kind == "i" else float(text) if kind == "f" else text))
        server.send(liblo.Address(args.host, args.port, liblo.UDP), args.control, *values)
        if args.wait_reply > 0:
            replies = []
            server.add_method(None, None, lambda path, a: replies.append((path, a)))
            deadline = time.time() + args.wait_reply
            while not replies and time.time() < deadline:
                server.recv(50)
            for path, a in replies:
                print(path, *a)
            return 0 if replies else 3
        return 0

    target = liblo.Address(args.host, args.port, liblo.UDP)  # one socket for the whole session
    seconds = args.still if args.still > 0 else args.duration
    frames = int(seconds * RATE_HZ)
    start = time.monotonic()
    for frame in range(frames):
        t = frame / RATE_HZ
        send_frame(target, args.dialect, frame, t, hands_at(t, args), args)
        delay = start + (frame + 1) / RATE_HZ - time.monotonic()
        if delay > 0:
            time.sleep(delay)
    return 0


if __name__ == "__main__":
    sys.exit(main())
