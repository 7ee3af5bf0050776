"""What every loader returns and promises: ``Frame``, the ``Dataloader`` protocol, ``DataError``."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Protocol, runtime_checkable

import numpy as np

__all__ = [
    "POSE_SOURCES",
    "DataError",
    "Dataloader",
    "Frame",
    "atomic_write",
    "frame_number",
    "require",
]

#: Where a frame's pose came from: the dataset itself, the KISS-ICP odometry, or nowhere.
POSE_SOURCES = ("dataset", "kiss-icp", "none")


class DataError(ValueError):
    """A data file is missing, truncated, corrupt or laid out in a way we cannot read.

    The message names the file and says what is wrong with it.
    """


@dataclass
class Frame:
    """One LiDAR frame as a loader delivers it.

    Attributes:
        points: (N, 3) float32 or float64 x, y, z [m] in the SENSOR frame. Points without a
            return are dropped unless the loader was asked to keep them (then they are NaN).
        fields: extra per-point arrays, each (N,) or (N, k), aligned with ``points``:
            e.g. ``intensity``, ``ring``, ``time``, ``label`` (uint32, SemanticKITTI layout),
            ``index`` (int64 position in the source file when points were dropped).
        stamp: [s] time of the frame (the source's clock: UNIX or dataset-relative).
        pose: 4x4 float64 ``world_T_sensor``, or None where the source has none.
        column: (N,) int32 azimuth column of each point for organised clouds, else None.
        pose_source: one of ``POSE_SOURCES``.
        name: the frame's name in its source (file stem, topic and index, ...).
    """

    points: np.ndarray
    fields: dict[str, np.ndarray] = field(default_factory=dict)
    stamp: float = 0.0
    pose: np.ndarray | None = None
    column: np.ndarray | None = None
    pose_source: str = "none"
    name: str = ""

    def __len__(self) -> int:
        return int(self.points.shape[0])

    @property
    def labels(self) -> np.ndarray | None:
        """(N,) uint32 labels where the source has them, else None."""
        return self.fields.get("label")


@runtime_checkable
class Dataloader(Protocol):
    """A sequence of frames. ``__getitem__`` raises IndexError past the end, so ``for`` works."""

    name: str  # registry name of the loader
    pose_source: str  # one of POSE_SOURCES, for the whole sequence

    def __len__(self) -> int: ...

    def __getitem__(self, i: int) -> Frame: ...


def check_index(i: int, n: int, what: object) -> int:
    """Python index semantics (negative from the end); IndexError outside."""
    if not isinstance(i, (int, np.integer)):
        raise TypeError(f"{what}: frame index must be an int, got {type(i).__name__}")
    j = int(i) + n if i < 0 else int(i)
    if not 0 <= j < n:
        raise IndexError(f"{what}: frame {i} out of range for {n} frames")
    return j


def frame_number(path: Path) -> int:
    """The frame number a file's stem spells (``000042.bin`` -> 42)."""
    try:
        return int(path.stem)
    except ValueError:
        raise DataError(f"{path}: the file name is not a frame number (e.g. 000042)") from None


def require(module: str, extra: str, what: str):
    """Imports an optional dependency, or says which extra to install."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as e:
        raise ImportError(
            f"{what} needs the '{module}' package: pip install 'undergrowth[{extra}]'"
        ) from e


def temp_beside(path: Path, suffix: str = ".tmp") -> Path:
    """A new, empty temporary file in ``path``'s folder (created with the folder)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=suffix, dir=path.parent)
    os.close(fd)
    return Path(tmp)


def commit(tmp: Path, path: Path) -> Path:
    """Gives a finished temporary file the usual permissions and renames it to ``path``."""
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(tmp, 0o666 & ~mask)
    os.replace(tmp, path)
    return path


@contextlib.contextmanager
def atomic_write(path: str | os.PathLike[str], mode: str = "wb") -> Iterator[IO]:
    """Opens a temporary file beside ``path`` and renames it over ``path`` only on success.

    On an exception the temporary file is removed, so a half-written file never stands
    where a complete one is expected.
    """
    p = Path(path)
    tmp = temp_beside(p)
    try:
        with tmp.open(mode) as f:
            yield f
        commit(tmp, p)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def read_bytes(path: Path, what: str) -> bytes:
    """A whole file, or a DataError that names it."""
    try:
        return path.read_bytes()
    except OSError as e:
        raise DataError(f"{path}: cannot read {what} ({e.strerror})") from None


def returns(points: np.ndarray) -> np.ndarray:
    """(N,) bool: the point is a return, i.e. finite and not exactly (0, 0, 0).

    Organised clouds (Ouster PCDs and ROS drivers, RELLIS-3D) store pixels without a return
    as zeros or NaN; a real return never lies exactly at the sensor's origin.
    """
    return np.isfinite(points).all(axis=1) & np.any(points != 0.0, axis=1)


def drop_no_returns(
    points: np.ndarray,
    fields: dict[str, np.ndarray],
    column: np.ndarray | None,
    keep_invalid: bool,
) -> tuple[np.ndarray, dict[str, np.ndarray], np.ndarray | None]:
    """Drops pixels without a return (``returns``), recording the kept file positions in
    ``fields["index"]``; with ``keep_invalid`` keeps every pixel and sets those to NaN."""
    valid = returns(points)
    if valid.all():
        return points, fields, column
    if keep_invalid:
        return np.where(valid[:, None], points, np.nan).astype(points.dtype), fields, column
    fields = {k: v[valid] for k, v in fields.items()}
    fields["index"] = np.flatnonzero(valid)
    return points[valid], fields, None if column is None else column[valid]


def rigid(pose: np.ndarray, what: object) -> np.ndarray:
    """Checks a 4x4 homogeneous transform (finite, last row 0 0 0 1)."""
    m = np.asarray(pose, dtype=np.float64)
    if m.shape != (4, 4) or not np.all(np.isfinite(m)):
        raise DataError(f"{what}: a pose must be a finite 4x4 matrix, got shape {m.shape}")
    if not np.allclose(m[3], (0.0, 0.0, 0.0, 1.0)):
        raise DataError(f"{what}: a pose's last row must be 0 0 0 1, got {m[3]}")
    return m
