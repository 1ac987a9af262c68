"""movplan: path planning among movable obstacles (Chen & Hwang, ICRA 1991).

The core is pure: numpy and shapely in, a :class:`PlanResult` and typed events out.
"""

from .errors import MovplanError, ParamsError, SceneError
from .events import MemorySink, NullSink, Sink
from .geometry import Disk, Separation, generalized_distance
from .local_planner import Motion
from .params import PlanParams, resolve_params
from .planner import plan
from .run import Cost, PlanResult, Status
from .scene import Scene, SceneObject, load_scene, parse_scene
from .version import __version__

__all__ = [
    "Cost",
    "Disk",
    "MemorySink",
    "Motion",
    "MovplanError",
    "NullSink",
    "ParamsError",
    "PlanParams",
    "PlanResult",
    "Scene",
    "SceneError",
    "SceneObject",
    "Separation",
    "Sink",
    "Status",
    "__version__",
    "generalized_distance",
    "load_scene",
    "parse_scene",
    "plan",
    "resolve_params",
]
