"""Readers of ROS map_server maps: the flat YAML and its PGM or PNG image.

Each reader checks what it reads and raises :class:`~sim.worldfile.WorldFileError`
naming the file (and line, in the YAML) on anything a map cannot be built
from: a header that ends early, pixel data shorter than the header says, an
image larger than :data:`MAX_MAP_CELLS` (so that no header can make the
reader allocate more), a resolution that is not a positive finite number, an
origin that is missing or not two or three finite numbers, thresholds outside
0..1, an image key naming a folder or no file. The image format is told by
its first bytes (``P2``/``P5`` PGM, or PNG), not by the file name.
"""
from __future__ import annotations

import math
import os
import re

import numpy as np
from PIL import Image

from .worldfile import WorldFileError

#: Largest map image (cells) a reader accepts: 4096 x 4096, 16.8 M cells.
MAX_MAP_CELLS = 4096 * 4096
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
#: One PGM header number, after whitespace and '#' comments (each to the end of a line).
_PGM_NUMBER = re.compile(rb"(?:\s|#[^\n]*(?:\n|$))*([0-9]{1,10})(?=[\s#])")


def read_map_image(path: str) -> np.ndarray:
    """A map image (PGM or PNG, told by its magic bytes) as a uint8 greyscale array."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(8)
    except OSError as exc:
        raise WorldFileError(f"{path}: cannot read the map image ({exc.strerror or exc})") from None
    if not head:
        raise WorldFileError(f"{path}: the map image is empty")
    if head.startswith(PNG_MAGIC):
        return read_png(path)
    if head[:2] in (b"P2", b"P5"):
        return read_pgm(path)
    raise WorldFileError(f"{path}: not a PGM (P2/P5) or PNG map image (starts {head[:8]!r})")


def read_pgm(path: str) -> np.ndarray:
    """An 8- or 16-bit greyscale PGM (P5 binary or P2 text) as a uint8 array
    (values scaled to 0..255 when maxval is not 255)."""
    with open(path, "rb") as fh:
        data = fh.read()
    magic = data[:2]
    if magic not in (b"P2", b"P5"):
        raise WorldFileError(f"{path}: not a greyscale PGM (starts {data[:2]!r})")
    pos, header = 2, []
    for what in ("width", "height", "maxval"):
        m = _PGM_NUMBER.match(data, pos)
        if m is None:
            raise WorldFileError(f"{path}: PGM header ends before its {what} (a number)")
        header.append(int(m.group(1)))
        pos = m.end()
    w, h, maxval = header
    _check_size(path, w, h)
    if not 1 <= maxval <= 65535:
        raise WorldFileError(f"{path}: PGM maxval {maxval} is not in 1..65535")
    if magic == b"P5":
        arr = _p5_pixels(path, data, pos + 1, w * h, maxval)
    else:
        arr = _p2_pixels(path, data[pos:], w * h)
    if int(arr.max(initial=0)) > maxval:
        raise WorldFileError(f"{path}: a pixel value exceeds the PGM maxval {maxval}")
    arr = arr.reshape(h, w).astype(float)
    return np.round(arr * (255.0 / maxval)).astype(np.uint8)


def _check_size(path: str, w: int, h: int) -> None:
    if w < 1 or h < 1:
        raise WorldFileError(f"{path}: map image size {w}x{h} has no cells")
    if w * h > MAX_MAP_CELLS:
        raise WorldFileError(f"{path}: map image size {w}x{h} exceeds {MAX_MAP_CELLS} cells")


def _p5_pixels(path: str, data: bytes, offset: int, count: int, maxval: int) -> np.ndarray:
    dtype = np.dtype(np.uint8) if maxval < 256 else np.dtype(">u2")
    have = max(0, len(data) - offset)
    if have < count * dtype.itemsize:
        raise WorldFileError(f"{path}: PGM pixel data is truncated ({have} of "
                             f"{count * dtype.itemsize} bytes)")
    return np.frombuffer(data, dtype=dtype, count=count, offset=offset).astype(np.int64)


def _p2_pixels(path: str, text: bytes, count: int) -> np.ndarray:
    words = text.split(maxsplit=count)[:count]
    if len(words) < count:
        raise WorldFileError(f"{path}: PGM pixel data is truncated ({len(words)} of {count} values)")
    try:
        return np.array([int(v) for v in words], dtype=np.int64)
    except ValueError:
        raise WorldFileError(f"{path}: P2 PGM pixel data holds a value that is not a number") from None


def read_png(path: str) -> np.ndarray:
    """A PNG map image as a uint8 greyscale array (colour converted to grey,
    16-bit reduced to its high byte)."""
    try:
        with Image.open(path) as im:
            _check_size(path, *im.size)
            if im.mode in ("I;16", "I;16B", "I"):
                arr = np.asarray(im, dtype=np.int64) >> 8
                return np.clip(arr, 0, 255).astype(np.uint8)
            return np.asarray(im.convert("L"), dtype=np.uint8)
    except (OSError, ValueError, SyntaxError, Image.DecompressionBombError) as exc:
        if isinstance(exc, WorldFileError):
            raise
        raise WorldFileError(f"{path}: not a readable PNG ({exc})") from None


def read_map_yaml(path: str) -> dict:
    """The flat ``key: value`` YAML of a ROS map_server map (no PyYAML needed),
    checked: ``image`` (a file beside the YAML), ``resolution`` (m per cell,
    positive), ``origin`` ([x, y] or [x, y, yaw]) are required; ``negate``
    0 or 1 and the thresholds in 0..1 when given."""
    out: dict = {}
    lines: dict[str, int] = {}
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except UnicodeDecodeError as exc:
        raise WorldFileError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    except OSError as exc:
        raise WorldFileError(f"{path}: cannot read ({exc.strerror or exc})") from None
    for lineno, line in enumerate(text.splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line or ":" not in line:
            continue
        key, value = (t.strip() for t in line.split(":", 1))
        out[key], lines[key] = _yaml_value(path, lineno, key, value), lineno
    _check_map_yaml(path, out, lines)
    return out


def _yaml_value(path: str, lineno: int, key: str, value: str):
    if value.startswith("[") and value.endswith("]"):
        try:
            return [float(v) for v in value[1:-1].split(",") if v.strip()]
        except ValueError:
            raise WorldFileError(f"{path}:{lineno}: {key}: {value!r} is not a list of numbers") from None
    try:
        return float(value) if any(ch in value for ch in ".eEnN") else int(value)
    except ValueError:
        return value.strip("'\"")


def _check_map_yaml(path: str, meta: dict, lines: dict[str, int]) -> None:
    def fail(key: str, what: str):
        at = f"{path}:{lines[key]}" if key in lines else path
        raise WorldFileError(f"{at}: {key}: {what}")

    for key in ("image", "resolution", "origin"):
        if key not in meta:
            fail(key, "missing (a ROS map YAML needs image, resolution and origin)")
    res = meta["resolution"]
    if isinstance(res, str) or not (math.isfinite(res) and res > 0):
        fail("resolution", f"{res!r} is not a positive number of metres per cell")
    origin = meta["origin"]
    if not (isinstance(origin, list) and len(origin) in (2, 3) and all(map(math.isfinite, origin))):
        fail("origin", f"{origin!r} is not [x, y] or [x, y, yaw] in finite numbers")
    if meta.get("negate", 0) not in (0, 1):
        fail("negate", f"{meta['negate']!r} is not 0 or 1")
    for key in ("occupied_thresh", "free_thresh"):
        v = meta.get(key, 0.5)
        if isinstance(v, (str, list)) or not 0.0 <= v <= 1.0:
            fail(key, f"{v!r} is not a probability in 0..1")
    image = meta["image"]
    target = os.path.join(os.path.dirname(os.path.abspath(path)), str(image))
    if not str(image).strip() or not os.path.isfile(target):
        fail("image", f"{image!r} names no image file beside the YAML")
