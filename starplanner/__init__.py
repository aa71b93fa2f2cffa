"""starplanner: curvature-constrained path planning for car-like robots among polygonal obstacles.

The core every planner shares (scene, path, collision, metrics, planner interface, registries), the paper's Star
planner (`starplanner.star`), what goes beyond it (`starplanner.plus`), the scene suites (`starplanner.suites`) and
the studies (`starplanner.study`). The baselines (OMPL, Hybrid A*, Laumond) are a distribution of their own,
`starplanner_baselines` (the repository's `baselines/`), registered through the same plugin interface.
"""

from starplanner.euclidean import EuclideanPath, euclidean_shortest_path
from starplanner.metrics import Metrics, evaluate, validate
from starplanner.path import Path, Primitive, arc, line
from starplanner.planner import FAILED, SOLVED, TIMEOUT, Planner, PlanResult, Status, Termination
from starplanner.registry import get_planner, planners, register
from starplanner.scene import Pose, Scene, SceneError, Vehicle, World, load_scene, save_scene, scene_from_dict

__all__ = [
    "FAILED", "SOLVED", "TIMEOUT", "EuclideanPath", "Metrics", "Path", "PlanResult", "Planner", "Pose", "Primitive",
    "Scene", "SceneError", "Status", "Termination", "Vehicle", "World", "arc", "euclidean_shortest_path", "evaluate",
    "get_planner", "line", "load_scene", "planners", "register", "save_scene", "scene_from_dict", "validate",
]
__version__ = "0.1.0"
