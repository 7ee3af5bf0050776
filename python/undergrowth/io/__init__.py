"""Reading and writing LiDAR data: one loader per source behind the ``Dataloader`` protocol.

```python
from undergrowth import io

loader = io.open("../shared/data/semantickitti/sequences/00")   # guesses "semantickitti"
frame = loader[0]        # io.Frame: points (N, 3) sensor frame, fields, stamp, pose, column
io.loaders()             # the registry's names
io.registry["pcd"]       # the loader class
```

Loaders: kitti, semantickitti (``io.kitti``), rellis (``io.rellis``), pcd (``io.pcd``),
ply (``io.ply``), rosbag (``io.rosbag``, extra ``ros``). Writers: ``io.kitti.write_label``,
``io.pcd_write.write_pcd``, ``io.ply.write_ply``, ``io.mcap_writer.McapWriter`` (extra ``mcap``).
Poses for datasets without them: ``io.odometry.with_poses`` (extra ``odometry``).
Bad input raises ``io.DataError`` (a ValueError) naming the file and what is wrong.
"""

from __future__ import annotations

import os
from pathlib import Path

from undergrowth.io.base import DataError, Dataloader, Frame
from undergrowth.io.kitti import KittiLoader, SemanticKittiLoader
from undergrowth.io.pcd import PcdLoader
from undergrowth.io.ply import PlyLoader
from undergrowth.io.rellis import LABELS as RELLIS_LABELS
from undergrowth.io.rellis import SCANS as RELLIS_SCANS
from undergrowth.io.rellis import RellisLoader
from undergrowth.io.rosbag import RosbagLoader

__all__ = ["DataError", "Dataloader", "Frame", "guess", "loaders", "open", "registry"]

#: Loader name -> class. Every class takes the path first, then its own keyword options.
registry: dict[str, type] = {
    "kitti": KittiLoader,
    "semantickitti": SemanticKittiLoader,
    "rellis": RellisLoader,
    "pcd": PcdLoader,
    "ply": PlyLoader,
    "rosbag": RosbagLoader,
}

_SUFFIXES = {".pcd": "pcd", ".ply": "ply", ".bag": "rosbag", ".db3": "rosbag", ".mcap": "rosbag"}


def loaders() -> list[str]:
    """The names ``open`` accepts as ``dataloader``."""
    return sorted(registry)


def _guess_dir(p: Path) -> str | None:
    if (p / "metadata.yaml").is_file():
        return "rosbag"
    if p.name == RELLIS_SCANS or (p / RELLIS_SCANS).is_dir() or (p / RELLIS_LABELS).is_dir():
        return "rellis"
    if (p / "velodyne").is_dir():
        return "semantickitti" if (p / "labels").is_dir() else "kitti"
    if p.name == "velodyne":
        return "semantickitti" if (p.parent / "labels").is_dir() else "kitti"
    for suffix, name in _SUFFIXES.items():
        if next(p.glob(f"*{suffix}"), None) is not None and name != "rosbag":
            return name
    if next(p.glob("*.bin"), None) is not None:
        return "kitti"
    return None


def guess(path: str | os.PathLike[str]) -> str:
    """The registry name for a path, from its suffix or the folder's layout.

    A lone ``.bin`` is read as KITTI unless it sits in a RELLIS ``os1_cloud_node_kitti_bin``
    folder (the two formats are byte-for-byte alike; pass ``dataloader="rellis"``).
    """
    p = Path(path)
    if not p.exists():
        raise DataError(f"{p}: no such file or folder")
    if p.is_dir():
        name = _guess_dir(p)
    elif p.suffix == ".bin":
        name = "rellis" if p.parent.name == RELLIS_SCANS else "kitti"
    else:
        name = _SUFFIXES.get(p.suffix.lower())
    if name is None:
        raise DataError(
            f"{p}: cannot tell which loader reads this; pass dataloader= one of "
            f"{', '.join(loaders())}"
        )
    return name


def open(path: str | os.PathLike[str], dataloader: str | None = None, **options) -> Dataloader:
    """A loader for ``path``: ``dataloader`` by name, or guessed (``guess``)."""
    name = guess(path) if dataloader is None else dataloader
    if name not in registry:
        raise ValueError(f"unknown dataloader {name!r}; one of {', '.join(loaders())}")
    return registry[name](path, **options)
