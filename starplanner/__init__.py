"""starplanner: curvature-constrained path planning for car-like robots among polygonal obstacles.

The core every planner shares (scene, path, collision, metrics, planner interface) and the paper's
Star planner (`starplanner.star`).
"""

from starplanner.metrics import Metrics, evaluate, validate
from starplanner.path import Path, Primitive, arc, line
from starplanner.planner import FAILED, SOLVED, TIMEOUT, Planner, PlanResult, Status, get_planner, planners, register
from starplanner.scene import Pose, Scene, SceneError, Vehicle, World, load_scene, save_scene, scene_from_dict

__all__ = [
    "FAILED", "SOLVED", "TIMEOUT", "Metrics", "Path", "PlanResult", "Planner", "Pose", "Primitive", "Scene",
    "SceneError", "Status", "Vehicle", "World", "arc", "evaluate", "get_planner", "line", "load_scene", "planners",
    "register", "save_scene", "scene_from_dict", "validate",
]
__version__ = "0.1.0"
