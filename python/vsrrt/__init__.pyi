# Type stub of the vsrrt module (python/src/*.cc): what editors complete and type checkers read.
# Frames and units: docs/frames.md. q is always a robot's full configuration (Robot.joint_names order) [rad];
# poses are 4x4 homogeneous float64 matrices.
import enum
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
Float32Array = npt.NDArray[np.float32]
UInt8Array = npt.NDArray[np.uint8]
ArrayLike = npt.ArrayLike
JointValues = Union[ArrayLike, Mapping[str, float]]

data_dir: str

class Error(ValueError):
    """Bad input or misuse; the message names the file, field or value (the C++ vsrrt::Error)."""

# ---- enums: members are the C++ names in upper case; str() gives the C++ name ("goal_in_collision") ----

class SegmentationStatus(enum.Enum):
    OK: SegmentationStatus
    EMPTY_CLOUD: SegmentationStatus
    ALL_CROPPED: SegmentationStatus
    NO_PLANE: SegmentationStatus
    INVALID_POSE: SegmentationStatus
    INVALID_JOINT_POSITIONS: SegmentationStatus

class ObstacleKind(enum.Enum):
    TABLE: ObstacleKind
    OBJECT: ObstacleKind

class PointLabel(enum.IntEnum):
    INVALID: PointLabel
    CROPPED: PointLabel
    TABLE: PointLabel
    BELOW_TABLE: PointLabel
    ROBOT: PointLabel
    OBJECT: PointLabel
    NOISE: PointLabel

class IkStatus(enum.Enum):
    SUCCESS: IkStatus
    NO_SOLUTION: IkStatus
    OUT_OF_REACH: IkStatus
    INVALID_INPUT: IkStatus

class PlanStatus(enum.Enum):
    SUCCESS: PlanStatus
    INVALID_INPUT: PlanStatus
    START_IN_COLLISION: PlanStatus
    GOAL_IN_COLLISION: PlanStatus
    NO_IK_SOLUTION: PlanStatus
    TIMEOUT: PlanStatus
    APPROXIMATE_ONLY: PlanStatus
    PLANNER_FAILURE: PlanStatus

class MatchStatus(enum.Enum):
    OK: MatchStatus
    NO_KEYPOINTS: MatchStatus
    TOO_FEW_MATCHES: MatchStatus
    NO_HOMOGRAPHY: MatchStatus

class ServoStatus(enum.Enum):
    RUNNING: ServoStatus
    CONVERGED: ServoStatus
    TOO_FEW_MATCHES: ServoStatus
    DIVERGING: ServoStatus
    ITERATION_LIMIT: ServoStatus

# ---- images ----

def read_image(path: str, grey: bool = False) -> UInt8Array:
    """PNG or JPEG as uint8 (H, W, 3) RGB, or (H, W) with grey=True."""
def write_png(path: str, image: UInt8Array) -> None:
    """Writes uint8 (H, W) or (H, W, 3) as PNG (whole or not at all)."""

# ---- perception ----

class PointCloud:
    """Organized (H, W) or not (N) points [m], NaN where nothing was seen; np.asarray(cloud) is .points (no copy)."""
    def __init__(self, points: ArrayLike) -> None: ...
    @property
    def points(self) -> Float32Array:
        """(H, W, 3) or (N, 3), a view of the cloud's buffer."""
    @property
    def rgb(self) -> Optional[UInt8Array]: ...
    @property
    def labels(self) -> Optional[npt.NDArray[np.uint32]]: ...
    width: int
    height: int
    @property
    def organized(self) -> bool: ...
    @property
    def sensor_origin(self) -> FloatArray: ...
    @property
    def num_finite(self) -> int: ...
    def __len__(self) -> int: ...
    def __array__(self, dtype: Any = None) -> Float32Array: ...

def read_pcd(path: str) -> PointCloud:
    """A PCD file (ascii, binary, binary_compressed); .rgb and .labels when the file has them."""

class Plane:
    @property
    def normal(self) -> FloatArray: ...
    offset: float
    def signed_distance(self, p: ArrayLike) -> float: ...

class Obstacle:
    id: int
    kind: ObstacleKind
    name: str
    @property
    def center(self) -> FloatArray: ...
    @property
    def rotation(self) -> FloatArray: ...
    @property
    def size(self) -> FloatArray: ...
    @property
    def pose(self) -> FloatArray: ...

class Segmentation:
    status: SegmentationStatus
    message: str
    @property
    def ok(self) -> bool: ...
    table_plane: Plane
    table_inliers: int
    obstacles: List[Obstacle]
    @property
    def timings(self) -> Dict[str, float]:
        """Wall time of each step [ms]."""
    @property
    def labels(self) -> UInt8Array:
        """PointLabel value per input point."""
    @property
    def cluster(self) -> npt.NDArray[np.int32]: ...
    num_points: int
    num_finite: int
    def to_dict(self) -> Dict[str, Any]: ...
    def obstacles_dict(self, frame: str = "camera") -> Dict[str, Any]: ...

def segmentation_params(preset: str = "world") -> Dict[str, Any]:
    """Every segmentation parameter of 'world' or 'camera' as a dict."""
def segment(points: Union[PointCloud, ArrayLike], params: Union[None, str, Mapping[str, Any]] = None,
            camera_pose: Optional[ArrayLike] = None, robot: Optional[Robot] = None,
            q: Optional[ArrayLike] = None) -> Segmentation:
    """Cloud -> crop -> RANSAC table -> self-filter -> clusters -> boxes (camera preset without camera_pose)."""
def draw_segmentation(points: Union[PointCloud, ArrayLike], segmentation: Segmentation) -> UInt8Array:
    """The picture `vsrrt segment` writes as segmentation.png."""

# ---- robot ----

class IkResult:
    status: IkStatus
    @property
    def ok(self) -> bool: ...
    @property
    def q(self) -> FloatArray: ...
    position_error: float
    orientation_error: float
    iterations: int
    attempts: int

class Robot:
    def __init__(self, urdf: str, srdf: Optional[str] = None, package_paths: Sequence[str] = ()) -> None: ...
    @staticmethod
    def from_config(path: str, package_paths: Sequence[str] = ()) -> Robot: ...
    @staticmethod
    def baxter() -> Robot:
        """The default robot config (configs/robots/baxter.yaml)."""
    @property
    def name(self) -> str: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def num_joints(self) -> int: ...
    @property
    def lower(self) -> FloatArray: ...
    @property
    def upper(self) -> FloatArray: ...
    @property
    def link_names(self) -> List[str]: ...
    @property
    def groups(self) -> List[str]: ...
    @property
    def planning_group(self) -> str: ...
    @property
    def camera_link(self) -> str: ...
    @property
    def urdf_path(self) -> str: ...
    @property
    def srdf_path(self) -> str: ...
    def positions(self, values: Mapping[str, float], fill: float = 0.0) -> FloatArray: ...
    def fk(self, link: str, q: ArrayLike, base: str = "") -> FloatArray: ...
    def jacobian(self, link: str, q: ArrayLike, base: str = "") -> FloatArray:
        """6 x num_joints, rows [v; w] in base (default the root)."""
    def ik(self, link: str, pose: ArrayLike, seed: Optional[ArrayLike] = None, base: str = "",
           rng_seed: int = 0) -> IkResult: ...

# ---- planning ----

class CollisionObject:
    name: str
    @property
    def type(self) -> str: ...
    @property
    def size(self) -> FloatArray: ...
    @property
    def pose(self) -> FloatArray: ...
    padding: float
    def to_dict(self) -> Dict[str, Any]: ...

def box(name: str, size: ArrayLike, pose: ArrayLike, padding: float = 0.0) -> CollisionObject: ...

ObstacleLike = Union[CollisionObject, Obstacle, Mapping[str, Any]]

class PlanningScene:
    def __init__(self, robot: Robot, collision: Optional[Mapping[str, Any]] = None) -> None: ...
    def set_obstacles(self, obstacles: Sequence[ObstacleLike]) -> None: ...
    def clear_obstacles(self) -> None: ...
    @property
    def obstacles(self) -> List[CollisionObject]: ...
    @property
    def robot(self) -> Robot: ...
    @property
    def collision_params(self) -> Dict[str, Any]: ...
    @property
    def robot_state(self) -> Dict[str, float]: ...
    def load_moveit(self, scene_yaml: str, padding: float = 0.0) -> None:
        """A MoveIt scene, checked as `vsrrt plan --moveit-scene`: sphere covers, exact shapes when they refuse."""
    def is_collision_free(self, q: ArrayLike) -> bool: ...
    def check_collision(self, q: ArrayLike) -> str: ...

class PlanResult:
    @property
    def status(self) -> PlanStatus: ...
    @property
    def ok(self) -> bool: ...
    @property
    def message(self) -> str: ...
    @property
    def planner(self) -> str: ...
    @property
    def group(self) -> str: ...
    @property
    def tip_link(self) -> str: ...
    @property
    def path(self) -> FloatArray:
        """(K, num_joints) waypoints, full q [rad]."""
    @property
    def raw_path(self) -> FloatArray: ...
    @property
    def goal_states(self) -> FloatArray: ...
    @property
    def planning_time_s(self) -> float: ...
    @property
    def simplify_time_s(self) -> float: ...
    @property
    def ik_time_s(self) -> float: ...
    @property
    def path_length_rad(self) -> float: ...
    @property
    def ee_path_length_m(self) -> float: ...
    @property
    def used_exact_geometry(self) -> bool:
        """A MoveIt scene's sphere covers refused start or goal and the exact link shapes answered."""
    def to_dict(self) -> Dict[str, Any]: ...

def plan(scene: PlanningScene, start: JointValues, goal_pose: Optional[ArrayLike] = None,
         goal_joints: Optional[Mapping[str, float]] = None, planner: Optional[str] = None,
         time: Optional[float] = None, seed: int = 0, group: str = "", tip_link: str = "",
         range: Optional[float] = None, params: Optional[Mapping[str, Any]] = None) -> PlanResult:
    """planner default 'FastRRTConnect' (the command-line tool's), time default 1 s."""
def planner_names() -> List[str]: ...

class MoveItRequest:
    group: str
    planner_id: str
    allowed_planning_time: float
    start: Dict[str, float]
    goal: Dict[str, float]
    num_goal_constraints: int
    def start_positions(self, robot: Robot, scene_state: Optional[Mapping[str, float]] = None) -> FloatArray: ...
    def planner_params(self) -> Dict[str, Any]:
        """`vsrrt plan --moveit-request`'s planner settings for it (plan(params=...) takes them)."""

def load_moveit_request(path: str) -> MoveItRequest: ...

# ---- servo ----

class Surf:
    def __init__(self, hessian_threshold: float = 100.0, n_octaves: int = 4, n_octave_layers: int = 2,
                 extended: bool = False, upright: bool = False, max_features: int = 0, upsample: bool = False,
                 upsample_below_px: int = 640) -> None: ...
    def detect_and_compute(self, image: UInt8Array) -> Tuple[Float32Array, Float32Array]:
        """(keypoints (N, 7): x, y, size, angle, response, octave, laplacian_sign; descriptors (N, 64))."""
    @property
    def params(self) -> Dict[str, Any]: ...

def match(d1: npt.NDArray[Any], d2: npt.NDArray[Any], ratio: float = 0.7, keypoints1: Optional[ArrayLike] = None,
          keypoints2: Optional[ArrayLike] = None, cross_check: bool = False, max_matches: int = 0,
          matcher: str = "bf", min_matches: int = 0) -> npt.NDArray[np.int32]:
    """(M, 2) [index in d1, index in d2] by increasing distance."""

class IbvsController:
    def __init__(self, reference_image: UInt8Array, intrinsics: Mapping[str, Any], robot: Robot,
                 base_link: str = "", camera_link: str = "", params: Optional[Mapping[str, Any]] = None,
                 mask: Optional[UInt8Array] = None, depth: Optional[Float32Array] = None) -> None: ...
    def reset(self, q_command: ArrayLike) -> None:
        """Starts a new run from the arm's command (full q [rad]), as `vsrrt servo` does."""
    def step(self, image: UInt8Array, q: ArrayLike) -> Tuple[FloatArray, Dict[str, Any]]:
        """(q_dot [rad/s] full q order, info: status, finished, iteration, matches, inliers, mean_error_px, q_command)."""
    @property
    def status(self) -> ServoStatus: ...
    @property
    def finished(self) -> bool: ...
    @property
    def iterations(self) -> int: ...

# ---- simulation and the mission ----

class Scene:
    def __init__(self, path: Optional[str] = None, seed: Optional[int] = None,
                 robot: Union[None, str, Robot] = None) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def seed(self) -> Optional[int]: ...
    @property
    def target(self) -> str: ...
    @property
    def initial_q(self) -> Dict[str, float]: ...
    @property
    def goal_pose(self) -> FloatArray: ...
    @property
    def tip_link(self) -> str: ...
    @property
    def planning_group(self) -> str: ...
    def obstacles(self, padding: float = 0.0) -> List[CollisionObject]: ...

class Simulator:
    def __init__(self, scene: Union[None, str, Scene] = None, seed: Optional[int] = None,
                 robot: Union[None, str, Robot] = None) -> None: ...
    @property
    def scene(self) -> Scene: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def time(self) -> float: ...
    @property
    def timestep(self) -> float: ...
    def render_pedestal(self, noise: bool = True) -> Tuple[UInt8Array, Float32Array]: ...
    def render_wrist(self) -> UInt8Array: ...
    def render_overview(self, width: int = 1280, height: int = 960) -> UInt8Array: ...
    def camera(self, name: str = "pedestal") -> Dict[str, Any]: ...
    def segment_pedestal(self, params: Union[None, str, Mapping[str, Any]] = None
                         ) -> Tuple[Segmentation, PointCloud, Dict[str, Any]]:
        """`vsrrt segment --seed N`: (segmentation, world cloud, metrics against ground truth)."""
    def set_joint_targets(self, q: JointValues) -> None: ...
    def set_joint_positions(self, q: JointValues) -> None: ...
    def joint_positions(self) -> FloatArray: ...
    def step(self, seconds: float) -> None: ...
    def settle(self, q: ArrayLike, max_time: float = 3.0) -> bool: ...
    def ground_truth(self) -> Dict[str, Any]: ...
    def true_link_pose(self, link: str) -> FloatArray: ...
    def contacts(self) -> int: ...
    def contact_summary(self) -> str: ...

def run_mission(seed: Optional[int] = None, scene: Optional[str] = None, config: Optional[str] = None,
                out: Optional[str] = None, robot: Union[None, str, Robot] = None, planner: Optional[str] = None,
                planning_time: Optional[float] = None, detector: Optional[str] = None,
                ratio: Optional[float] = None, perception_method: Optional[str] = None,
                report: bool = True) -> Dict[str, Any]:
    """`vsrrt run`: returns run.json's content; with out= writes it (and report.html, images) there."""
