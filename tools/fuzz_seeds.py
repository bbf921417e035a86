#!/usr/bin/env python3
"""Regenerates the fuzz seed corpora in tests/fuzz/corpus/ from what the project ships:
UDP payloads of the recorded sessions (decode), short cuts of those captures as pcap and
pcapng (pcap), the shipped configs, --set lines and the layouts the saver must write into
(config), a subset of the decode seeds for the monitor target (monitor), and valid and
hostile images (image, from tools/image_seeds.py). Deterministic: the same inputs give
the same files.
Usage: tools/fuzz_seeds.py   (needs editcap for pcapng)."""
import hashlib
import pathlib
import shutil
import struct
import subprocess
import tempfile

from image_seeds import write_image_seeds

ROOT = pathlib.Path(__file__).resolve().parent.parent
SESSIONS = ROOT / "tests/data/sessions"
CORPUS = ROOT / "tests/fuzz/corpus"
PER_SESSION = 25      # distinct payloads kept from each session
RECORDS_PER_CUT = 24  # records in each short capture


def read_pcap(path):
    """(global header, [(record header, frame)]) of a classic pcap file."""
    data = path.read_bytes()
    header, at, records = data[:24], 24, []
    endian = "<" if data[:4] in (b"\xd4\xc3\xb2\xa1", b"\x4d\x3c\xb2\xa1") else ">"
    while at + 16 <= len(data):
        incl = struct.unpack(endian + "I", data[at + 8:at + 12])[0]
        records.append((data[at:at + 16], data[at + 16:at + 16 + incl]))
        at += 16 + incl
    return header, records


def udp_payload(frame):
    """The UDP payload of an Ethernet/IPv4 frame, or None."""
    if len(frame) < 42 or frame[12:14] != b"\x08\x00" or frame[23] != 17:
        return None
    ihl = (frame[14] & 0x0F) * 4
    return frame[14 + ihl + 8:]


def write(folder, name, data):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / name).write_bytes(data)


def osc_string(s):
    b = s.encode() + b"\0"
    return b + b"\0" * (-len(b) % 4)


def osc(address, tags="", *args):
    """T, F, N and I carry no bytes and take no argument."""
    out = osc_string(address) + osc_string("," + tags)
    values = iter(args)
    for t in tags:
        if t in "TFNI":
            continue
        out += {"i": lambda v: struct.pack(">i", v), "f": lambda v: struct.pack(">f", v),
                "d": lambda v: struct.pack(">d", v), "h": lambda v: struct.pack(">q", v),
                "t": lambda v: struct.pack(">Q", v), "s": osc_string}[t](next(values))
    return out


def bundle(*elements):
    out = b"#bundle\0" + b"\0" * 7 + b"\1"
    for e in elements:
        out += struct.pack(">I", len(e)) + e
    return out


def monitor_seeds(decode):
    """The monitor target's seeds: every fifth session payload of the decode seeds, each
    dialect's shape and the decode regressions, beside the hand-made hostile-* inputs
    (quotes, newlines, control and non-ASCII bytes in what monitor prints), which live in
    git and are kept."""
    monitor = CORPUS / "monitor"
    monitor.mkdir(parents=True, exist_ok=True)
    for old in monitor.iterdir():
        if not old.name.startswith("hostile-"):
            old.unlink()
    seeds = sorted(p for p in decode.iterdir() if not p.name.startswith("shape-"))
    for session in sorted({p.name.rsplit("-", 1)[0] for p in seeds}):
        for p in [p for p in seeds if p.name.rsplit("-", 1)[0] == session][::5]:
            write(monitor, p.name, p.read_bytes())
    for p in sorted(decode.glob("shape-*")):
        write(monitor, p.name, p.read_bytes())
    for p in sorted((ROOT / "tests/fuzz/regressions/decode").iterdir()):
        write(monitor, "regression-" + p.name, p.read_bytes())


def layout_seeds(config):
    """Layouts of a table and a key that the saver must write into or refuse (multi-line
    arrays, dotted keys, inline tables, quoted names, arrays of tables, strings with '#'
    and quotes, CRLF, ...); the config target runs the saver on each
    (tests/fuzz/targets.cpp, check_saver)."""
    t = "[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]"
    layouts = {
        "multiline-array": "[mapping.kinectv2]\ntransform = [1.0, 0.0, 0.0,  # row 1\n"
                           "             0.0, 1.0, 0.0,\n             0.0, 0.0, 1.0]\nx_min = -1.5\n",
        "dotted-under-table": f"[mapping]\nkinectv2.transform = {t}\nkinectv2.x_min = 0.5\n",
        "inline-table": f"mapping = {{ kinectv2 = {{ transform = {t} }} }}  # one line\n",
        "inline-under-table": f"[mapping]\nkinectv2 = {{ transform = {t} }}\ntuio = {{}}\n",
        "quoted-table-name": f"[ mapping . \"kinectv2\" ]\n\"transform\" = {t}\n[mapping.'tuio']\n'x_min' = 0.0\n",
        "dotted-at-top": f"mapping.kinectv2.transform = {t}\n\n[cloth]\nrows = 40\n",
        "implied-table": "[mapping.kinectv2]\nx_min = 0.0\n[custom.fuzz.inner]\nx = 1\n",
        "array-of-tables": "[[custom]]\nname = \"a\"\n[[custom]]\nname = \"b\"\n[mapping.kinectv2]\nx_min = 0.0\n",
        "strings-and-comments": "[custom.fuzz]\naddress = \"/hands/#/\\\"right\\\"\"  # the \"address\" = 1\n"
                                "note = 'a # b' # literal\ntexture = \"C:\\\\images\\\\a.png\"   # backslashes\n",
        "multiline-strings": "[render]\nnote = \"\"\"\n[mapping.kinectv2]\nx_min = 1\n\"\"\"\n"
                             "lit = '''\n[cloth]'''\n[cloth]\n",
        "crlf": "[cloth]\r\nspacing = 5.0 # spacing\r\n[mapping.kinectv2]\r\nx_min = 0.0\r\n",
        "no-final-newline": "[cloth]\nspacing = 5.0",
        "empty-header": "[cloth]\n\n# the world\n[world]\nwidth = 640.0\n[mapping.kinectv2]",
        "byte-order-mark": "\ufeff[cloth]\nspacing = 5.0\n",
        "value-in-the-way": "mapping = \"kinectv2\"\ncloth = 3\n",
    }
    for name, text in layouts.items():
        write(config, f"layout-{name}", b"\0" + text.encode())


def main():
    # monitor/ is rebuilt by monitor_seeds(), which keeps its hand-made inputs.
    for target in ("decode", "pcap", "config", "image"):
        if (CORPUS / target).exists():
            shutil.rmtree(CORPUS / target)
    decode, pcap, config = CORPUS / "decode", CORPUS / "pcap", CORPUS / "config"
    for session in sorted(SESSIONS.glob("*.pcap")):
        header, records = read_pcap(session)
        seen = set()
        for _, frame in records:
            payload = udp_payload(frame)
            if payload is None:
                continue
            digest = hashlib.sha1(payload).hexdigest()[:12]
            if digest in seen:
                continue
            seen.add(digest)
            write(decode, f"{session.stem}-{digest}", payload)
            if len(seen) >= PER_SESSION:
                break
        cut = header + b"".join(h + f for h, f in records[:RECORDS_PER_CUT])
        write(pcap, f"{session.stem}.pcap", cut)
        with tempfile.TemporaryDirectory() as tmp:
            src, dst = pathlib.Path(tmp) / "in.pcap", pathlib.Path(tmp) / "out.pcapng"
            src.write_bytes(cut)
            subprocess.run(["editcap", "-F", "pcapng", str(src), str(dst)], check=True)
            write(pcap, f"{session.stem}.pcapng", dst.read_bytes())
    # Every dialect's and control message's shape, bare and bundled.
    shapes = {
        "synapse": osc("/righthand_pos_screen", "fff", 320.0, 240.0, 1500.0),
        "synapse-tracking": osc("/tracking_skeleton", "i", 0),
        "osceleton": osc("/joint", "sifff", "r_hand", 1, 0.5, 0.5, 1.2),
        "osceleton-lost": osc("/lost_user", "i", 1),
        "kinectv2": osc("/bodies/72057594037929000/joints/HandRight", "fffs", 0.1, 0.2, 1.5, "Tracked"),
        "pointer": osc("/curtain/pointer", "sffi", "a", 0.5, 0.5, 2),
        "reset": osc("/curtain/reset"),
        "gravity": osc("/curtain/gravity", "i", 0),
        "status": osc("/curtain/status"),
        "set": osc("/curtain/set", "ss", "pointer.force_scale", "0.5"),
        "tuio-frame": bundle(osc("/tuio/2Dcur", "ss", "source", "sim"),
                             osc("/tuio/2Dcur", "sii", "alive", 1, 2),
                             osc("/tuio/2Dcur", "sifffff", "set", 1, 0.5, 0.5, 0.0, 0.0, 0.0),
                             osc("/tuio/2Dcur", "si", "fseq", 7)),
        "tuio-objects": bundle(osc("/tuio/2Dobj", "si", "alive", 3),
                               osc("/tuio/2Dobj", "siiffffffff", "set", 3, 4, 0.5, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
                               osc("/tuio/2Dobj", "si", "fseq", -1)),
        "tuio-blobs": bundle(osc("/tuio/2Dblb", "si", "alive", 5),
                             osc("/tuio/2Dblb", "sifffffffffff", "set", 5, 0.5, 0.5, 0.0, 0.1, 0.1, 0.01,
                                 0.0, 0.0, 0.0, 0.0, 0.0),
                             osc("/tuio/2Dblb", "si", "fseq", 9)),
        "tuio2-frame": bundle(osc("/tuio2/frm", "itis", 3, 1, (640 << 16) | 480, "t2sim"),
                              osc("/tuio2/ptr", "iiiffffff", 7, 0, 0, 0.5, 0.5, 0.0, 0.0, 0.01, 1.0),
                              osc("/tuio2/alv", "i", 7)),
        "osceleton-kitchen": osc("/joint", "sff", "r_hand", 0.5, 0.5),
        "osceleton-quartz": osc("/joint/r_hand/1", "fff", 0.5, 0.5, 1.5),
        "osceleton-raw": osc("/joint", "sifff", "r_hand", 1, 100.0, 200.0, 2000.0),
        "osceleton-hand-lost": osc("/lost_user"),
        "nuitrack": osc("/joint", "isfff", 2, "r_hand", 0.5, 0.5, 2000.0),
        "osceleton2": osc("/osceleton2/joint", "siiffffd", "r_hand", 0, 1, 100.0, -200.0, 2000.0, 1.0, 1.7e12),
        "azure": osc("/bodies/0/joints/15", "fffffff", 100.0, -200.0, 2000.0, 0.0, 0.0, 0.0, 1.0),
        "mediapipe-pose": osc("/mediapipe/pose", "i" + "f" * 132, 1, *([0.5] * 132)),
        "mediapipe-hands": osc("/mediapipe/hands", "i" + "f" * 84, 1, *([0.5] * 84)),
        "ofxsynapse": osc("/joint", "sff", "rightHand", 960.0, 540.0),
        "kinect2osc": bundle(osc("/count", "i", 1), osc("/centroid/0", "ff", 0.5, 0.5),
                             osc("/blob/0", "ffff", 0.4, 0.5, 0.6, 0.5)),
        "nimate": bundle(osc("/Right_Hand_1", "fff", 0.1, 0.5, -2.0), osc("/NI_mate_sync", "f", 3.0)),
        "custom": osc("/hands/3/right", "fff", 0.5, 0.5, 2.0),
        # What the decoder drops or cuts, each counted: TUIO 2.0 components with no frame,
        # frame ids across the 32-bit wrap, NaN visibility and confidence, a hand number
        # the bridge never sends, and ids longer than the 64 bytes curtain keeps.
        "tuio2-orphan": bundle(osc("/tuio2/ptr", "iiiffffff", 7, 0, 0, 0.5, 0.5, 0.0, 0.0, 0.01, 1.0),
                               osc("/tuio2/alv", "i", 7)),
        "tuio2-wrap": bundle(osc("/tuio2/frm", "itis", -1, 1, (640 << 16) | 480, "t2sim"),
                             osc("/tuio2/ptr", "iiiffffff", 7, 0, 0, 0.25, 0.5, 0.0, 0.0, 0.01, 1.0),
                             osc("/tuio2/alv", "i", 7),
                             osc("/tuio2/frm", "itis", 1, 2, (640 << 16) | 480, "t2sim"),
                             osc("/tuio2/ptr", "iiiffffff", 7, 0, 0, 0.75, 0.5, 0.0, 0.0, 0.01, 1.0),
                             osc("/tuio2/alv", "i", 7)),
        "mediapipe-pose-nan": osc("/mediapipe/pose", "i" + "f" * 132, 1,
                                  *[float("nan") if k in (15 * 4 + 3, 16 * 4 + 3) else 0.5 for k in range(132)]),
        "osceleton2-nan": osc("/osceleton2/joint", "siiffffd", "r_hand", 0, 1, 100.0, -200.0, 2000.0,
                              float("nan"), 1.7e12),
        "osceleton2-hand3": osc("/osceleton2/hand", "iiiffffifd", 0, 1, 3, 100.0, -200.0, 2000.0, 1.0, 2, 1.0, 1.7e12),
        "custom-long-id": osc("/hands/" + "x" * 200 + "/" + "y" * 100, "fff", 0.5, 0.5, 2.0),
        "kinectv2-long-id": osc("/bodies/" + "7" * 300 + "/joints/HandRight", "fff", 0.1, 0.2, 1.5),
        "pointer-long-id": osc("/curtain/pointer", "sff", "p" * 300, 0.5, 0.5),
        # Numbers as sent: each number in another type (i, f, d, h), T and F for on/off, and
        # what an integer field refuses (a fraction, an int64 past 32 bits, a NaN).
        "pointer-ints": osc("/curtain/pointer", "sii", "a", 0, 1),
        "pointer-floats-action": osc("/curtain/pointer", "sfff", "a", 0.5, 0.5, 1.0),
        "pointer-doubles-int64": osc("/curtain/pointer", "sddh", "a", 0.25, 0.75, 2),
        "pointer-fractional-action": osc("/curtain/pointer", "sfff", "a", 0.5, 0.5, 1.5),
        "gravity-false": osc("/curtain/gravity", "F"),
        "gravity-true-float": bundle(osc("/curtain/gravity", "T"), osc("/curtain/gravity", "f", 0.0)),
        "gravity-nil": osc("/curtain/gravity", "N"),
        "status-port": osc("/curtain/status", "i", 9001),
        "status-port-double": osc("/curtain/status", "d", 9001.0),
        "set-number": bundle(osc("/curtain/set", "sf", "sim.iterations", 5.0),
                             osc("/curtain/set", "sd", "pointer.force_scale", 0.1),
                             osc("/curtain/set", "sh", "osc.max_datagram", 4096),
                             osc("/curtain/set", "sT", "tear.enabled")),
        "control-wrong": bundle(osc("/curtain/reset", "i", 1), osc("/curtain/nothing", "I")),
        "synapse-int-depth": osc("/righthand_pos_screen", "ffi", 320.0, 240.0, 1500),
        "synapse-tracking-false": osc("/tracking_skeleton", "F"),
        "osceleton-float-user": osc("/joint", "sffff", "r_hand", 2.0, 0.5, 0.5, 1.2),
        "osceleton-fraction-user": osc("/joint", "sffff", "r_hand", 2.5, 0.5, 0.5, 1.2),
        "osceleton-int64-user": osc("/joint", "shfff", "r_hand", 1 << 40, 0.5, 0.5, 1.2),
        "nuitrack-double": osc("/joint", "dsddd", 2.0, "r_hand", 0.5, 0.5, 2000.0),
        "kinectv2-int-depth": osc("/bodies/1/joints/HandRight", "ffis", 0.1, 0.2, 2, "Tracked"),
        "tuio-loose": bundle(osc("/tuio/2Dcur", "sff", "alive", 1.0, 2.0),
                             osc("/tuio/2Dcur", "sfffiii", "set", 1.0, 0.5, 0.5, 0, 0, 0),
                             osc("/tuio/2Dcur", "shddddd", "set", 2, 0.25, 0.5, 0.0, 0.0, 0.0),
                             osc("/tuio/2Dcur", "sd", "fseq", 7.0)),
        "tuio-nan-id": bundle(osc("/tuio/2Dcur", "sd", "alive", float("nan")),
                              osc("/tuio/2Dcur", "sd", "fseq", float("inf"))),
        "tuio2-loose": bundle(osc("/tuio2/frm", "htis", 0xFFFFFFFF, 1, (640 << 16) | 480, "t2sim"),
                              osc("/tuio2/ptr", "fffdddddd", 7.0, 0.0, 0.0, 0.5, 0.5, 0.0, 0.0, 0.01, 1.0),
                              osc("/tuio2/alv", "h", 7)),
        "mediapipe-doubles": osc("/mediapipe/hands", "f" + "d" * 84, 1.0, *([0.5] * 84)),
        "kinect2osc-float-count": bundle(osc("/count", "f", 1.0), osc("/centroid/0", "hh", 0, 1)),
        "nimate-doubles": osc("/Right_Hand", "ddd", 0.1, 0.5, -2.0),
        "bundle-future": b"#bundle\0" + struct.pack(">Q", 0xFFFFFFF000000000)
        + struct.pack(">I", len(osc("/curtain/pointer", "sff", "a", 0.5, 0.5)))
        + osc("/curtain/pointer", "sff", "a", 0.5, 0.5),
    }
    for name, data in shapes.items():
        write(decode, f"shape-{name}", data)
    for path in sorted((ROOT / "config").glob("*.toml")):
        write(config, f"file-{path.stem}", b"\0" + path.read_bytes())
    sets = ["cloth.pin=top", "osc.ports=[9000, 3333]", "pointer.force_scale=0.5",
            "mapping.tuio.x_min=0.1", "events.targets=[\"127.0.0.1:9001\"]", "log.level=debug",
            "mapping.tuio.transform=[640, 0, 0, 0, 480, 0, 0, 0, 1]", "render.raw_overlay=true"]
    write(config, "set-lines", b"\1" + "\n".join(sets).encode())
    # A calibrated mapping, as curtain calibrate writes it (a number list).
    write(config, "file-transform", b"\0" + b"[mapping.kinectv2]\n"
          b"transform = [320.014331, 40.0177228, 320.007226, -24.9896785, -319.996787, 287.99252, "
          b"0.0500289608, 0.0800600671, 1.0]\n")
    layout_seeds(config)
    monitor_seeds(decode)
    write_image_seeds(CORPUS / "image")


if __name__ == "__main__":
    main()
