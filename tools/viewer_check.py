"""Open a helirig `.rrd` in the real Rerun viewer under Xvfb, screenshot it, check the picture.

Usage:
    python tools/viewer_check.py RUN.rrd [--out SHOT.png] [--size 1600x1000x24] [--timeout 90]
    python tools/viewer_check.py RUN.rrd --image SHOT.png    # check a screenshot already taken
    python tools/viewer_check.py RUN.rrd -v --frames DIR     # print (and keep) every screen grab

Run it with the Python of a venv holding `rerun-sdk` of the crate's version (0.36.3), numpy and
Pillow; the viewer is that rerun-sdk's `rerun` binary. Debian packages: `xvfb` (the X server) and
`mesa-vulkan-drivers` (lavapipe, Mesa's software Vulkan driver; `libvulkan1` is the loader).
`.ci/run` shows the whole setup.

What it does:
  1. Reads the blueprint stored in the `.rrd` (`rerun.experimental.RrdReader`): the container
     tree (horizontal/vertical, shares) and the views (name, class, origin). The pane map is
     computed from it, so it follows the blueprint that `crates/viz/src/layout.rs`
     builds: there is no copy of the layout here to keep in sync.
  2. Starts `Xvfb -displayfd` (a free display) at --size, without the Composite extension (with
     it the viewer's 32-bit window stays black on the screen), then the viewer on it with
     `WGPU_BACKEND=vulkan`, the lavapipe ICD, a window of the display's size (no window manager:
     the window sits at 0,0 and covers the screen), a fresh HOME (no saved viewer state),
     analytics off, `RUST_LOG=error` (warnings would show as toasts over the panes), gRPC on
     127.0.0.1 and a free port, at nice 10.
  3. Moves the pointer to the empty middle of the top bar (no hover tooltip) and grabs the screen
     (Pillow's XCB grab) every --poll seconds until it stays unchanged for --settle seconds, and
     for twice the longest pause seen between two changes, with the blueprint's panes all in
     place (or unchanged four times as long on something else), or --timeout. Software
     rendering runs at about one frame a second, slower while a long recording loads (a pause
     in loading must not pass for the end of it); the plots' zoom animates.
  4. Writes the screenshot and checks it, one line per check with the measured value and the
     threshold:
       size      the image is the display's size;
       panes     each pane's title bar is where the layout puts it;
       pane X    each pane's body is not blank: the share of "ink" pixels (coloured, or brighter
                 than the UI's grey text) is at least the threshold of its view class;
       3-D path  the 3-D pane shows the flown path's colour (`world/vehicle/path`'s static colour
                 in the recording; 66,135,245 in style.rs): enough pixels near it.

Exit code: 0 every check passed, 1 a check failed, 2 could not run (no Xvfb, no viewer, the
viewer died, nothing settled on the screen in time, no blueprint). Xvfb and the viewer are
stopped however the script ends (SIGINT, SIGTERM, SIGHUP; and they get SIGTERM if the script
itself is killed).

How panes are found: the blueprint gives the tree; the screenshot gives the viewport, the rows
between the top bar's bottom border and the time panel's top border (lines across the whole
width). The viewport is split as egui_tiles splits it (by shares; Rerun 0.36 leaves no gap), and
each pane's title bar (TITLE_PX rows, its right end a uniform dark grey) is looked for where the
split puts it, which confirms the map: a pane moved or missing fails "panes". The body measured
is the pane below its title bar (and below a text log's table header), inset by a few pixels.
"""

from __future__ import annotations

import argparse
import ctypes
import glob
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path

EXIT_PASS, EXIT_FAIL, EXIT_CANNOT_RUN = 0, 1, 2

# Rerun 0.36's chrome (dark theme), in screen pixels at scale factor 1.
TITLE_PX = 24  # a view's title bar
BODY_INSET_PX = 3  # kept off a pane's edges when measuring its body
# Rows that a view draws in its body even when empty: a text log's table header (sim_time,
# Entity path, Level, Body) is in rows 12..26 below its title bar.
HEADER_PX = {"TextLog": 32}
TITLE_STRIP_PX = (3, 8)  # the part of a title bar checked: x1-8 .. x1-3, rows 2..22
TITLE_STRIP_MIN_UNIFORM = 0.9  # share of the strip's pixels of one colour
GREY_TITLE_RANGE = (20, 70)  # that colour is a dark grey (33,33,33 in 0.36)

# An "ink" pixel: coloured (max - min channel >= INK_CHROMA) or brighter than the UI's grey text
# (axis labels are at most 195).
INK_CHROMA = 48
INK_BRIGHT = 215

# Thresholds. Measured at 1600x1000 on a 20 s lockstep helix, and on copies of it with one entity
# dropped (`rerun rrd filter --drop-entity`):
#   TimeSeries  with data >= 0.0060 (Deadline misses: a flat line and its legend); empty 0.0000
#   3D          with data 0.0095; target path and points only 0.0026; nothing in it 0.0000
#   TextLog     below its header, the start and stop events 0.0312; empty 0.0000
DEFAULT_MIN_INK = {"TimeSeries": 0.001, "3D": 0.001, "TextLog": 0.004}
DEFAULT_MIN_INK_OTHER = 0.001
# The flown path in the 3-D pane: 2355 pixels within 40 of its colour (5339 on a 100 s helix);
# 0 without it.
DEFAULT_MIN_PATH_PIXELS = 300
DEFAULT_PATH_TOLERANCE = 40.0
# world/vehicle/path's colour in crates/viz/src/style.rs, for a recording without one.
STYLE_RS_VEHICLE_PATH_RGB = (66, 135, 245)
VEHICLE_PATH = "/world/vehicle/path"

CONTAINER_KINDS = {1: "tabs", 2: "horizontal", 3: "vertical", 4: "grid"}
PR_SET_PDEATHSIG = 1


class CannotRun(Exception):
    """The check could not be carried out (exit 2)."""


# ---------------------------------------------------------------------------------------------
# The blueprint


@dataclass
class Node:
    """A container or a view of the blueprint."""

    path: str
    kind: str  # "horizontal", "vertical", "tabs", "grid" or "view"
    name: str = ""
    view_class: str = ""
    origin: str = ""
    children: list[str] = field(default_factory=list)
    shares: list[float] = field(default_factory=list)
    visible: bool = True


@dataclass
class Pane:
    """A view where the layout puts it: [x0, x1) x [y0, y1), screen pixels."""

    name: str
    view_class: str
    origin: str
    x0: float
    y0: float
    x1: float
    y1: float

    def body(self) -> tuple[int, int, int, int]:
        """The rectangle measured: below the title bar (and header), inset."""
        i = BODY_INSET_PX
        top = round(self.y0) + TITLE_PX + HEADER_PX.get(self.view_class, 0) + i
        return round(self.x0) + i, top, round(self.x1) - i, round(self.y1) - i


def _last(values: list) -> object:
    """The last non-null cell of a column, unwrapped if it is a one-element list."""
    vals = [v for v in values if v is not None]
    if not vals:
        return None
    v = vals[-1]
    return v[0] if isinstance(v, list) and len(v) == 1 else v


def read_blueprint(rrd: Path) -> tuple[str, dict[str, Node]]:
    """The root container's path and the nodes of the `.rrd`'s (first) blueprint."""
    try:
        import rerun.experimental as rx
    except ImportError as e:
        raise CannotRun(f"rerun-sdk is not importable ({e}): pip install rerun-sdk==0.36.3") from e
    try:
        reader = rx.RrdReader(str(rrd))
        bps = reader.blueprints()
        if not bps:
            raise CannotRun(f"{rrd}: no blueprint stored in the recording")
        chunks = reader.stream(store=bps[0]).to_chunks()
    except CannotRun:
        raise
    except Exception as e:  # noqa: BLE001 - any decoding error
        raise CannotRun(f"{rrd}: cannot read the blueprint: {e}") from e
    props: dict[str, dict[str, object]] = {}
    for ch in chunks:
        rb = ch.to_record_batch()
        d = props.setdefault(ch.entity_path, {})
        for name in rb.schema.names:
            if ":" in name:  # Archetype:component; skips row ids and log_time
                v = _last(rb.column(name).to_pylist())
                if v is not None:
                    d[name.split(":", 1)[1]] = v
    root = props.get("/viewport", {}).get("root_container")
    if root is None:
        raise CannotRun(f"{rrd}: the blueprint has no root container")
    root_path = f"/container/{uuid.UUID(bytes=bytes(root))}"
    nodes: dict[str, Node] = {}
    for path, d in props.items():
        if path.startswith("/container/"):
            kind = CONTAINER_KINDS.get(int(d.get("container_kind", 0)), "?")
            shares = d.get("col_shares") if kind == "horizontal" else d.get("row_shares")
            nodes[path] = Node(
                path=path,
                kind=kind,
                children=list(d.get("contents") or []),
                shares=list(shares or []),
                visible=bool(d.get("visible", True)),
            )
        elif path.startswith("/view/") and path.count("/") == 2:
            nodes[path] = Node(
                path=path,
                kind="view",
                name=str(d.get("display_name", path)),
                view_class=str(d.get("class_identifier", "")),
                origin=str(d.get("space_origin", "")),
                visible=bool(d.get("visible", True)),
            )
    if root_path not in nodes:
        raise CannotRun(f"{rrd}: the root container {root_path} is not in the blueprint")
    return root_path, nodes


def layout(root: str, nodes: dict[str, Node], rect: tuple[float, ...]) -> list[Pane]:
    """The views of the tree laid out in `rect` (x0, y0, x1, y1) as egui_tiles does."""
    panes: list[Pane] = []

    def go(path: str, x0: float, y0: float, x1: float, y1: float) -> None:
        n = nodes.get(path)
        if n is None:
            raise CannotRun(f"blueprint: {path} is referenced but not defined")
        if n.kind == "view":
            panes.append(Pane(n.name, n.view_class, n.origin, x0, y0, x1, y1))
            return
        if n.kind not in ("horizontal", "vertical"):
            raise CannotRun(f"blueprint: a {n.kind} container ({path}) is not supported here")
        kids = [c for c in n.children if c not in nodes or nodes[c].visible]
        shares = [n.shares[i] if i < len(n.shares) else 1.0 for i in range(len(kids))]
        total = sum(shares) or 1.0
        horizontal = n.kind == "horizontal"
        pos, span = (x0, x1 - x0) if horizontal else (y0, y1 - y0)
        for c, s in zip(kids, shares):
            size = span * s / total
            if horizontal:
                go(c, pos, y0, pos + size, y1)
            else:
                go(c, x0, pos, x1, pos + size)
            pos += size

    go(root, *rect)
    return panes


# ---------------------------------------------------------------------------------------------
# The picture


def find_viewport(img) -> tuple[int, int]:
    """Rows [top, bottom) between the top bar's bottom border and the time panel's top border.

    A border: a row with at least 99% of its pixels of one colour that covers less than half of
    the rows just above and below.
    """
    import numpy as np

    h, w = img.shape[:2]
    packed = (img[..., 0].astype(np.uint32) << 16) | (img[..., 1].astype(np.uint32) << 8) | img[..., 2]

    def borders(rows: range) -> list[int]:
        out = []
        for y in rows:
            vals, counts = np.unique(packed[y], return_counts=True)
            if counts.max() < 0.99 * w:
                continue
            c = vals[counts.argmax()]
            if (packed[y - 1] == c).mean() < 0.5 and (packed[y + 1] == c).mean() < 0.5:
                out.append(y)
        return out

    top = borders(range(1, h // 8))
    bottom = borders(range(h - h // 8, h - 1))
    if not top or not bottom:
        raise CannotRun("no top bar and time panel borders on the screen")
    return top[-1] + 1, bottom[0]


def title_bar_found(img, p: Pane) -> bool:
    """Whether the pane's title bar is where the layout puts it: its right end uniform grey."""
    import numpy as np

    x1, y0 = round(p.x1), round(p.y0)
    strip = img[y0 + 2 : y0 + TITLE_PX - 2, x1 - TITLE_STRIP_PX[1] : x1 - TITLE_STRIP_PX[0]]
    if strip.size == 0:
        return False
    vals, counts = np.unique(strip.reshape(-1, 3), axis=0, return_counts=True)
    c = vals[counts.argmax()].astype(int)
    uniform = counts.max() >= TITLE_STRIP_MIN_UNIFORM * counts.sum()
    grey = c.max() - c.min() <= 4 and GREY_TITLE_RANGE[0] <= c.mean() <= GREY_TITLE_RANGE[1]
    return bool(uniform and grey)


def ink_fraction(region) -> float:
    """Share of the pixels that are coloured or bright: lines, points, the data's text."""
    import numpy as np

    if region.size == 0:
        return 0.0
    r = region.astype(np.int16)
    chroma = r.max(axis=2) - r.min(axis=2)
    return float(((chroma >= INK_CHROMA) | (r.min(axis=2) >= INK_BRIGHT)).mean())


def colour_pixels(region, rgb: tuple[int, int, int], tol: float) -> int:
    """Pixels within `tol` (RGB distance) of `rgb`."""
    import numpy as np

    d = region.astype(np.float32) - np.array(rgb, dtype=np.float32)
    return int(((d * d).sum(axis=2) <= tol * tol).sum())


def vehicle_path_colour(rrd: Path) -> tuple[tuple[int, int, int], str]:
    """`world/vehicle/path`'s colour from the recording's static data, else style.rs's."""
    try:
        import rerun.experimental as rx

        for ch in rx.RrdReader(str(rrd)).stream().to_chunks():
            if ch.entity_path != VEHICLE_PATH:
                continue
            rb = ch.to_record_batch()
            for name in rb.schema.names:
                v = _last(rb.column(name).to_pylist()) if name.endswith(":colors") else None
                if isinstance(v, int):  # 0xRRGGBBAA
                    return ((v >> 24) & 255, (v >> 16) & 255, (v >> 8) & 255), "the recording's"
    except Exception:  # noqa: BLE001 - fall back to the constant
        pass
    return STYLE_RS_VEHICLE_PATH_RGB, "style.rs's (none in the recording)"


# ---------------------------------------------------------------------------------------------
# X server, viewer, screen grabs


class X11:
    """The libX11 calls needed: move the pointer."""

    def __init__(self, display: str) -> None:
        try:
            lib = ctypes.CDLL("libX11.so.6")
        except OSError as e:
            raise CannotRun(f"no libX11 ({e}): apt-get install libx11-6") from e
        lib.XOpenDisplay.restype = ctypes.c_void_p
        lib.XOpenDisplay.argtypes = [ctypes.c_char_p]
        lib.XDefaultRootWindow.restype = ctypes.c_ulong
        lib.XDefaultRootWindow.argtypes = [ctypes.c_void_p]
        lib.XWarpPointer.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_ulong]
        lib.XWarpPointer.argtypes += [ctypes.c_int] * 2 + [ctypes.c_uint] * 2 + [ctypes.c_int] * 2
        lib.XFlush.argtypes = [ctypes.c_void_p]
        lib.XCloseDisplay.argtypes = [ctypes.c_void_p]
        self.lib = lib
        self.dpy = lib.XOpenDisplay(display.encode())
        if not self.dpy:
            raise CannotRun(f"cannot open the X display {display}")

    def warp(self, x: int, y: int) -> None:
        root = self.lib.XDefaultRootWindow(self.dpy)
        self.lib.XWarpPointer(self.dpy, 0, root, 0, 0, 0, 0, x, y)
        self.lib.XFlush(self.dpy)

    def close(self) -> None:
        if self.dpy:
            self.lib.XCloseDisplay(self.dpy)
            self.dpy = None


def _die_with_parent() -> None:
    """In the child before exec: SIGTERM when this script dies, even by SIGKILL (Linux)."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)
    except (OSError, AttributeError):
        pass


def stop(proc: subprocess.Popen | None, name: str, group: bool) -> None:
    """SIGTERM (to its process group if it leads one), then SIGKILL after 5 s."""
    if proc is None or proc.poll() is not None:
        return
    for sig in (signal.SIGTERM, signal.SIGKILL):
        try:
            if group:
                os.killpg(proc.pid, sig)
            else:
                proc.send_signal(sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(5)
            return
        except subprocess.TimeoutExpired:
            continue
    print(f"warning: {name} (pid {proc.pid}) did not stop", file=sys.stderr)


def find_viewer(explicit: str | None) -> str:
    """The native `rerun` binary of this Python's rerun-sdk (not the Python shim), or PATH's."""
    if explicit:
        return explicit
    try:
        import rerun_cli

        native = Path(rerun_cli.__file__).parent / "rerun"
        if native.is_file() and os.access(native, os.X_OK):
            return str(native)
    except ImportError:
        pass
    for cand in (Path(sys.executable).parent / "rerun", shutil.which("rerun")):
        if cand and Path(cand).is_file():
            return str(cand)
    raise CannotRun("no `rerun` viewer: pip install rerun-sdk==0.36.3 into this Python's venv")


def lavapipe_icd() -> str | None:
    found = sorted(glob.glob("/usr/share/vulkan/icd.d/lvp_icd.*.json"))
    return found[0] if found else None


def tail(path: Path, n: int = 15) -> str:
    try:
        lines = path.read_text(errors="replace").splitlines()
    except OSError:
        return "    (no log)"
    return "\n".join("    " + line for line in lines[-n:]) or "    (empty log)"


def start_xvfb(size: tuple[int, int, int], tmp: Path, procs: dict) -> str:
    """Xvfb on a free display (it writes the number to -displayfd); the display's name."""
    xvfb = shutil.which("Xvfb")
    if not xvfb:
        raise CannotRun("no Xvfb: apt-get install xvfb")
    w, h, depth = size
    rfd, wfd = os.pipe()
    log = tmp / "xvfb.log"
    with open(log, "w") as out:
        procs["xvfb"] = subprocess.Popen(
            [xvfb, "-displayfd", str(wfd), "-screen", "0", f"{w}x{h}x{depth}",
             "-nolisten", "tcp", "-extension", "Composite", "-nocursor"],
            pass_fds=(wfd,), stdin=subprocess.DEVNULL, stdout=out, stderr=subprocess.STDOUT,
            preexec_fn=_die_with_parent,
        )
    os.close(wfd)
    got = b""
    deadline = time.monotonic() + 20
    try:
        while not got.endswith(b"\n"):
            if time.monotonic() > deadline:
                raise CannotRun(f"Xvfb gave no display number in 20 s:\n{tail(log)}")
            chunk = os.read(rfd, 16)
            if not chunk:
                raise CannotRun(f"Xvfb did not start:\n{tail(log)}")
            got += chunk
    finally:
        os.close(rfd)
    return f":{int(got)}"


def start_viewer(rrd: Path, display: str, size: tuple[int, int, int], args, tmp: Path,
                 procs: dict) -> Path:
    """The viewer on `display`, the recording loaded; its log file."""
    icd = lavapipe_icd()
    if icd is None:
        raise CannotRun("no lavapipe Vulkan driver: apt-get install mesa-vulkan-drivers")
    viewer = find_viewer(args.rerun)
    home, runtime = tmp / "home", tmp / "run"
    for d in (home, runtime):
        d.mkdir(mode=0o700)
    env = dict(os.environ)
    for k in ("WAYLAND_DISPLAY", "RERUN", "RUST_LOG"):
        env.pop(k, None)
    env.update(
        DISPLAY=display,
        WGPU_BACKEND="vulkan",
        VK_ICD_FILENAMES=icd,  # lavapipe even where a GPU driver is installed
        VK_DRIVER_FILES=icd,
        HOME=str(home),  # no saved viewer state (app.ron), no analytics id
        XDG_CONFIG_HOME=str(home / ".config"),
        XDG_DATA_HOME=str(home / ".local/share"),
        XDG_CACHE_HOME=str(home / ".cache"),
        XDG_RUNTIME_DIR=str(runtime),
        RERUN_ANALYTICS="0",
        # Warnings and info would show as toasts over the panes for ten seconds or so
        # ("running inside Docker", "software rasterizer", the gRPC port, "Loading ...").
        RUST_LOG="error",
    )
    w, h, _ = size
    cmd = [viewer, str(rrd.resolve()), "--window-size", f"{w}x{h}", "--renderer", "vulkan",
           "--bind", "127.0.0.1", "--port", "auto", "--hide-welcome-screen"]
    if args.nice:
        cmd = ["nice", "-n", str(args.nice), *cmd]
    log = tmp / "viewer.log"
    with open(log, "w") as out:
        procs["viewer"] = subprocess.Popen(
            cmd, env=env, stdin=subprocess.DEVNULL, stdout=out, stderr=subprocess.STDOUT,
            start_new_session=True, preexec_fn=_die_with_parent,
        )
    return log


@dataclass
class Shot:
    pixels: object  # numpy array, H x W x 3
    seconds: float
    grabs: int


def layout_on_screen(frame, args) -> bool:
    try:
        top, bottom = find_viewport(frame)
    except CannotRun:
        return False
    panes = layout(args.root, args.nodes, (0, top, frame.shape[1], bottom))
    return all(title_bar_found(frame, p) for p in panes)


def capture(rrd: Path, size: tuple[int, int, int], args, tmp: Path, procs: dict) -> Shot:
    """Start Xvfb and the viewer; the settled screen."""
    import numpy as np
    from PIL import Image, ImageGrab

    t0 = time.monotonic()
    display = start_xvfb(size, tmp, procs)
    log = start_viewer(rrd, display, size, args, tmp, procs)
    x = procs["x11"] = X11(display)
    x.warp(size[0] // 2, 12)

    need = max(1, round(args.settle / args.poll))
    # The longest pause seen between two changes of the screen (in grabs): while the viewer
    # loads a long recording under software rendering, a frame can take longer than --settle,
    # so the screen must stay unchanged for twice that pause too.
    last, stable, grabs, pause = None, 0, 0, 0
    while True:
        time.sleep(args.poll)
        if procs["viewer"].poll() is not None:
            raise CannotRun(f"the viewer exited with {procs['viewer'].returncode}:\n{tail(log)}")
        elapsed = time.monotonic() - t0
        frame = np.asarray(ImageGrab.grab(xdisplay=display).convert("RGB"))
        grabs += 1
        drawn = frame.std() >= 1.0  # not one flat colour
        changed = 1.0
        if last is not None and drawn:
            changed = float((last != frame).any(axis=2).mean())
        if changed <= args.max_change:
            stable += 1
        else:
            pause, stable = max(pause, stable), 0
        last = frame if drawn else None
        if args.verbose:
            print(f"  grab {grabs} at {elapsed:5.1f} s: {changed:.6f} of the pixels changed",
                  flush=True)
            if args.frames:
                args.frames.mkdir(parents=True, exist_ok=True)
                Image.fromarray(frame).save(args.frames / f"grab-{grabs:03d}.png")
        # Settled on the blueprint's layout, or on something else for long enough (the checks
        # then say what is wrong).
        settled = max(need, 2 * pause + 1)
        if stable >= settled and (stable >= 4 * settled or layout_on_screen(frame, args)):
            return Shot(frame, elapsed, grabs)
        if elapsed > args.timeout:
            if last is not None:
                Image.fromarray(last).save(args.out)
                print(f"screenshot (not settled): {args.out}")
            raise CannotRun(f"nothing settled on the screen in {args.timeout:g} s ({grabs} grabs);"
                            f" viewer log:\n{tail(log)}")


# ---------------------------------------------------------------------------------------------
# The checks


def check(img, rrd: Path, size: tuple[int, int, int], args) -> bool:
    """One line per check; whether all passed."""
    ok = True

    def line(passed: bool, what: str, detail: str) -> None:
        nonlocal ok
        ok &= passed
        print(f"{'PASS' if passed else 'FAIL'}  {what:<46} {detail}")

    h, w = img.shape[:2]
    line((w, h) == size[:2], "size", f"{w}x{h} (want {size[0]}x{size[1]})")

    try:
        top, bottom = find_viewport(img)
    except CannotRun as e:
        line(False, "panes", f"{e}: not the recording's layout")
        return False
    panes = layout(args.root, args.nodes, (0, top, w, bottom))
    missing = [p.name for p in panes if not title_bar_found(img, p)]
    line(not missing, "panes",
         f"{len(panes) - len(missing)}/{len(panes)} title bars where the blueprint puts them"
         f" (viewport rows {top}..{bottom})" + (f"; not found: {missing}" if missing else ""))

    for p in panes:
        x0, y0, x1, y1 = p.body()
        ink = ink_fraction(img[y0:y1, x0:x1]) if x1 > x0 and y1 > y0 else 0.0
        need = args.min_ink.get(p.view_class, DEFAULT_MIN_INK_OTHER)
        line(ink >= need, f"pane '{p.name}'",
             f"ink {ink:.4f} (min {need:g}, {p.view_class} {p.origin}) body {x0},{y0}-{x1},{y1}")

    rgb, source = vehicle_path_colour(rrd)
    views3d = [p for p in panes if p.view_class == "3D"]
    if not views3d:
        line(False, "3-D path colour", "no 3-D view in the blueprint")
    for p in views3d:
        x0, y0, x1, y1 = p.body()
        n = colour_pixels(img[y0:y1, x0:x1], rgb, args.path_tolerance)
        line(n >= args.min_path_pixels, "3-D pane shows the flown path's colour",
             f"{n} px within {args.path_tolerance:g} of rgb{rgb}, {source} colour of"
             f" {VEHICLE_PATH} (min {args.min_path_pixels})")
    return ok


def parse_size(s: str) -> tuple[int, int, int]:
    try:
        parts = [int(v) for v in s.lower().split("x")]
    except ValueError:
        parts = []
    if len(parts) == 2:
        parts.append(24)
    if len(parts) != 3 or min(parts) <= 0:
        raise argparse.ArgumentTypeError("WIDTHxHEIGHT[xDEPTH], e.g. 1600x1000x24")
    return parts[0], parts[1], parts[2]


def parse_min_ink(s: str) -> tuple[str, float]:
    cls, _, v = s.partition("=")
    try:
        return cls, float(v)
    except ValueError:
        raise argparse.ArgumentTypeError("CLASS=FRACTION, e.g. TimeSeries=0.001") from None


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0], epilog="Exit code: 0 pass, 1 a check failed, 2 could not run.")
    ap.add_argument("rrd", type=Path, help="the recording (its blueprint gives the panes)")
    ap.add_argument("--out", type=Path, help="the screenshot to write (default: a new PNG in $TMPDIR)")
    ap.add_argument("--image", type=Path, help="check this screenshot, do not start the viewer")
    ap.add_argument("--size", type=parse_size, default=(1600, 1000, 24),
                    help="display WIDTHxHEIGHTxDEPTH (default 1600x1000x24)")
    ap.add_argument("--timeout", type=float, default=90.0, help="seconds to settle (default 90)")
    ap.add_argument("--poll", type=float, default=0.5, help="seconds between grabs (default 0.5)")
    ap.add_argument("--settle", type=float, default=1.5,
                    help="seconds the screen must stay unchanged (default 1.5)")
    ap.add_argument("--max-change", type=float, default=0.0001,
                    help="share of changed pixels that still counts as unchanged (default 0.0001)")
    ap.add_argument("--min-ink", type=parse_min_ink, action="append", default=[],
                    metavar="CLASS=FRACTION",
                    help=f"a view class's ink threshold (repeatable; {DEFAULT_MIN_INK}, others"
                         f" {DEFAULT_MIN_INK_OTHER})")
    ap.add_argument("--min-path-pixels", type=int, default=DEFAULT_MIN_PATH_PIXELS,
                    help=f"path-coloured pixels in the 3-D pane (default {DEFAULT_MIN_PATH_PIXELS})")
    ap.add_argument("--path-tolerance", type=float, default=DEFAULT_PATH_TOLERANCE,
                    help=f"RGB distance that counts as the path's colour (default {DEFAULT_PATH_TOLERANCE:g})")
    ap.add_argument("--rerun", help="the viewer binary (default: this Python's rerun-sdk)")
    ap.add_argument("--nice", type=int, default=10, help="the viewer's niceness (default 10)")
    ap.add_argument("-v", "--verbose", action="store_true", help="print each grab's change")
    ap.add_argument("--frames", type=Path, help="with -v: save every grab in this directory")
    ap.add_argument("--keep-temp", action="store_true", help="keep the logs and the viewer's HOME")
    args = ap.parse_args(argv)
    args.min_ink = {**DEFAULT_MIN_INK, **dict(args.min_ink)}

    procs: dict = {}
    tmp = Path(tempfile.mkdtemp(prefix="viewer-check-"))

    def on_signal(signum, _frame):
        raise KeyboardInterrupt(f"signal {signum}")

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGTERM, signal.SIGHUP)}
    t0 = time.monotonic()
    try:
        import numpy as np
        from PIL import Image

        if not args.rrd.is_file():
            raise CannotRun(f"{args.rrd}: no such file")
        args.root, args.nodes = read_blueprint(args.rrd)
        if args.image:
            img = np.asarray(Image.open(args.image).convert("RGB"))
            print(f"screenshot: {args.image} (given)")
        else:
            if args.out is None:
                fd, name = tempfile.mkstemp(prefix="viewer-check-", suffix=".png")
                os.close(fd)
                args.out = Path(name)
            shot = capture(args.rrd, args.size, args, tmp, procs)
            img = shot.pixels
            Image.fromarray(img).save(args.out)
            print(f"screenshot: {args.out} (settled after {shot.seconds:.1f} s, {shot.grabs} grabs)")
        ok = check(img, args.rrd, args.size, args)
        print(f"{'all checks passed' if ok else 'a check FAILED'} ({time.monotonic() - t0:.1f} s)")
        return EXIT_PASS if ok else EXIT_FAIL
    except CannotRun as e:
        print(f"could not run: {e}", file=sys.stderr)
        return EXIT_CANNOT_RUN
    except KeyboardInterrupt as e:
        print(f"interrupted ({e})", file=sys.stderr)
        return EXIT_CANNOT_RUN
    finally:
        if procs.get("x11") is not None:
            procs["x11"].close()
        stop(procs.get("viewer"), "the viewer", group=True)
        stop(procs.get("xvfb"), "Xvfb", group=False)
        for s, handler in old.items():
            signal.signal(s, handler)
        if args.keep_temp:
            print(f"logs and the viewer's HOME kept in {tmp}")
        else:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
