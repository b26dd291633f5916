"""Helpers of tests/test_viz.py: headless Chromium screenshots, listening sockets of a process, results."""

from __future__ import annotations

import ipaddress
import os
import shutil
import socket
import subprocess
import tempfile
from pathlib import Path

import numpy as np

CHROMIUM = Path("/usr/bin/chromium")
INSTALL_HINT = "run scripts/install-browser.sh (installs Debian's chromium) before the tests"
CHROMIUM_FLAGS = (
    "--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-quic",
    "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--hide-scrollbars", "--mute-audio",
)
"""Software WebGL (SwiftShader) needs --enable-unsafe-swiftshader since Chromium 137 once the GPU is off."""


def chromium_missing_message() -> str | None:
    """None when headless Chromium is installed, else what to do."""
    if CHROMIUM.exists() and os.access(CHROMIUM, os.X_OK):
        return None
    return f"{CHROMIUM} is missing: {INSTALL_HINT}"


def screenshot(html: Path, png: Path, *, seek: float | None = None, size: tuple[int, int] = (800, 600),
               timeout: float = 120.0) -> np.ndarray:
    """Screenshot ``html`` (opened as a file, optionally ``#t=seek``) in headless Chromium; RGB array."""
    from PIL import Image

    url = html.resolve().as_uri() + (f"#t={seek:g}" if seek is not None else "")
    profile = tempfile.mkdtemp(prefix="pinsmc-chromium-")
    try:
        command = [str(CHROMIUM), *CHROMIUM_FLAGS, f"--user-data-dir={profile}", f"--screenshot={png}",
                   f"--window-size={size[0]},{size[1]}", "--virtual-time-budget=5000", url]
        run = subprocess.run(command, capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL)
        if run.returncode != 0 or not png.is_file():
            raise AssertionError(f"chromium failed (exit {run.returncode}): {run.stderr[-2000:]}")
    finally:
        shutil.rmtree(profile, ignore_errors=True)
    with Image.open(png) as image:
        return np.asarray(image.convert("RGB"), dtype=np.int16)


def listening_sockets(pid: int) -> list[tuple[str, int]]:
    """(address, port) of every TCP socket in LISTEN state that process ``pid`` holds (Linux /proc)."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = os.readlink(fd)
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    found = []
    for table, family in (("tcp", socket.AF_INET), ("tcp6", socket.AF_INET6)):
        path = Path(f"/proc/{pid}/net/{table}")
        if not path.exists():
            continue
        for line in path.read_text().splitlines()[1:]:
            fields = line.split()
            local, state, inode = fields[1], fields[3], fields[9]
            if state != "0A" or inode not in inodes:  # 0A: TCP_LISTEN
                continue
            address_hex, port_hex = local.split(":")
            found.append((_address(address_hex, family), int(port_hex, 16)))
    return found


def _address(hex_text: str, family: int) -> str:
    raw = bytes.fromhex(hex_text)
    # /proc prints each 32-bit word in host (little-endian) order.
    words = b"".join(raw[i:i + 4][::-1] for i in range(0, len(raw), 4))
    return str(ipaddress.ip_address(words)) if family == socket.AF_INET6 else socket.inet_ntoa(words)


def urdf_visual_origins(urdf_xml: str) -> dict[str, list[np.ndarray]]:
    """For each link, the 4x4 ``<origin>`` of each ``<visual>``, read straight from the URDF text."""
    import xml.etree.ElementTree as ET

    import pinocchio as pin

    origins: dict[str, list[np.ndarray]] = {}
    for link in ET.fromstring(urdf_xml).iter("link"):
        for visual in link.findall("visual"):
            origin = visual.find("origin")
            xyz = np.array((origin.get("xyz", "0 0 0") if origin is not None else "0 0 0").split(), float)
            rpy = np.array((origin.get("rpy", "0 0 0") if origin is not None else "0 0 0").split(), float)
            transform = np.eye(4)
            transform[:3, :3] = pin.rpy.rpyToMatrix(*rpy)
            transform[:3, 3] = xyz
            origins.setdefault(link.get("name"), []).append(transform)
    return origins


def project(points: np.ndarray, eye: np.ndarray, size: tuple[int, int], fov_deg: float = 75.0) -> np.ndarray:
    """Pixel coordinates ``(n, 2)`` of viewer-frame ``points`` ``(n, 3)`` seen by meshcat's default camera.

    The camera sits at ``eye`` (viewer frame, z up), looks at the origin (the orbit target) with a vertical
    field of view of ``fov_deg`` on a ``size`` = (width, height) pixel canvas.
    """
    forward = -eye / np.linalg.norm(eye)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    d = np.asarray(points, float) - eye
    depth = d @ forward
    half = np.tan(np.radians(fov_deg) / 2)
    x = (d @ right) / (depth * half * size[0] / size[1])
    y = (d @ up) / (depth * half)
    return np.stack([(x + 1) / 2 * size[0], (1 - y) / 2 * size[1]], axis=1)
