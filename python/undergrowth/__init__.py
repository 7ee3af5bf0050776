"""undergrowth: LiDAR obstacle detection and avoidance in vegetated off-road terrain.

Implements Schaefer, Hach, Proetzsch, Berns, "3D Obstacle Detection and Avoidance in Vegetated
Off-road Terrain" (RAVON) and carries it further. See README.md and DESIGN.md.
"""

from undergrowth import _core
from undergrowth._core import Obstacle, PointClass
from undergrowth.config import Config, ConfigError
from undergrowth.memory import GridMap
from undergrowth.pipeline import FrameResult, Pipeline, SectorMap, SectorRegion
from undergrowth.scan import ScanAnalyzer, ScanResult

__version__ = _core.__version__

CRITICAL_OBSTACLES = frozenset(
    {Obstacle.INSURMOUNTABLE, Obstacle.OVERHANGING, Obstacle.NEGATIVE, Obstacle.STEP}
)

__all__ = [
    "CRITICAL_OBSTACLES",
    "Config",
    "ConfigError",
    "FrameResult",
    "GridMap",
    "Obstacle",
    "Pipeline",
    "PointClass",
    "ScanAnalyzer",
    "ScanResult",
    "SectorMap",
    "SectorRegion",
    "__version__",
]
from undergrowth import sim  # noqa: E402, F401  (lazy: loads its parts on first use)
