"""graspsim: user-guided grasp planning for digital human and robot hands.

Each function calls the library function the graspsim CLI command calls, with the GIL released.
Lengths are metres, angles radians, poses in the world frame; arrays are numpy arrays.
Bad input raises ValueError with the CLI's message; other failures raise RuntimeError.
"""

from typing import Any, Callable, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

FloatArray = npt.NDArray[np.float64]

class Contact:
    """A point contact on the part surface (world frame)."""
    position: FloatArray  # (3,) m
    normal: FloatArray  # (3,) inward unit normal
    link: str
    def __init__(self, position: Sequence[float], normal: Sequence[float], link: str = "") -> None: ...

class ShakeOutcome:
    """Outcome of the dynamic shake test of one grasp."""
    @property
    def passed(self) -> bool: ...
    @property
    def slip_m(self) -> float: ...
    @property
    def slip_angle_rad(self) -> float: ...
    @property
    def time_to_fall_s(self) -> Optional[float]: ...

class _HandFields:
    """Stub only (no such class at runtime): the fields Grasp and HandGrasp both have."""
    @property
    def id(self) -> int: ...
    @property
    def sample_seed(self) -> int: ...
    @property
    def grip(self) -> str: ...
    @property
    def roll(self) -> float: ...
    @property
    def position(self) -> FloatArray: ...  # (3,)
    @property
    def quaternion(self) -> FloatArray: ...  # (4,) w, x, y, z
    @property
    def matrix(self) -> FloatArray: ...  # (4, 4) X_WH
    @property
    def joints(self) -> FloatArray: ...  # (dof,) the hand's model order
    @property
    def contacts(self) -> list[Contact]: ...  # Grasp of two hands: the union, the first's first
    @property
    def approach_distance(self) -> float: ...
    @property
    def palm_gap(self) -> float: ...

class HandGrasp(_HandFields):
    """One hand of a two-hand grasp: its own sample, final pose, joints and contacts."""
    @property
    def epsilon_alone(self) -> float: ...

class Grasp(_HandFields):
    """One sample of the planner: final hand pose, joints, contacts and scores."""
    @property
    def pose(self) -> FloatArray: ...  # (7,) x, y, z, qw, qx, qy, qz
    @property
    def hands(self) -> list[HandGrasp]: ...  # two hands: [first, second]; one hand: []
    @property
    def second_hand(self) -> Optional[HandGrasp]: ...
    @property
    def hand_gap(self) -> Optional[float]: ...  # m, two hands only
    @property
    def epsilon(self) -> float: ...
    @property
    def volume(self) -> Optional[float]: ...
    @property
    def force_closure(self) -> bool: ...
    @property
    def usable(self) -> bool: ...
    @property
    def rejection(self) -> str: ...
    @property
    def shake(self) -> Optional[ShakeOutcome]: ...
    @property
    def group(self) -> int: ...
    @property
    def group_size(self) -> int: ...
    @property
    def natural(self) -> Optional[dict[str, Optional[float]]]: ...
    @property
    def task(self) -> Optional[dict[str, Any]]: ...
    @property
    def mu(self) -> float: ...
    @property
    def edges(self) -> int: ...
    @property
    def torque_origin(self) -> FloatArray: ...
    @property
    def torque_scale(self) -> float: ...

class Summary:
    """Counts of a planning run; str() gives the CLI's summary lines."""
    @property
    def samples(self) -> int: ...
    @property
    def force_closure(self) -> int: ...
    @property
    def usable(self) -> int: ...
    @property
    def rejections(self) -> dict[str, int]: ...
    @property
    def best_epsilon(self) -> Optional[float]: ...
    @property
    def best_volume(self) -> Optional[float]: ...
    @property
    def seconds(self) -> float: ...
    @property
    def grasps_per_second(self) -> float: ...

class PlanResult:
    """Ranked grasps of a plan (usable first, best first) and its summary; the array properties
    have one row per grasp in rank order."""
    @property
    def grasps(self) -> list[Grasp]: ...
    @property
    def summary(self) -> Summary: ...
    @property
    def interrupted(self) -> bool: ...
    @property
    def hand(self) -> str: ...
    @property
    def side(self) -> str: ...  # 'left' or 'right', the (first) hand's
    @property
    def second_hand(self) -> Optional[dict[str, Any]]: ...  # hand, side, grip, dof_names; None: one hand
    @property
    def dof_names(self) -> list[str]: ...
    @property
    def seed(self) -> int: ...
    @property
    def threads(self) -> int: ...
    @property
    def part_pose(self) -> FloatArray: ...  # (4, 4)
    @property
    def approach(self) -> dict[str, FloatArray]: ...  # point, normal, direction
    @property
    def poses(self) -> FloatArray: ...  # (N, 7)
    @property
    def joints(self) -> FloatArray: ...  # (N, dof)
    @property
    def ids(self) -> npt.NDArray[np.int64]: ...
    @property
    def epsilon(self) -> FloatArray: ...
    @property
    def volume(self) -> FloatArray: ...  # NaN where not computed
    @property
    def roll(self) -> FloatArray: ...
    @property
    def group(self) -> npt.NDArray[np.int64]: ...
    @property
    def force_closure(self) -> npt.NDArray[np.bool_]: ...
    @property
    def usable(self) -> npt.NDArray[np.bool_]: ...
    @property
    def contacts(self) -> dict[str, Any]: ...  # grasp, id (K,), position, normal (K, 3), link
    def write(self, dir: str, pictures: bool = True) -> list[str]: ...
    def __len__(self) -> int: ...

class Part:
    @property
    def mesh(self) -> str: ...
    @property
    def mesh_scale(self) -> float: ...
    @property
    def pose(self) -> FloatArray: ...
    @property
    def mass(self) -> Optional[float]: ...
    @property
    def center_of_mass(self) -> Optional[FloatArray]: ...
    @property
    def friction(self) -> Optional[float]: ...

class Obstacle:
    @property
    def name(self) -> str: ...
    @property
    def mesh(self) -> str: ...
    @property
    def mesh_scale(self) -> float: ...
    @property
    def pose(self) -> FloatArray: ...

class Scene:
    """A scene file as values (metres, radians); planner settings, grip, approach point and
    quality are writable."""
    def __init__(self, scene: dict[str, Any], base_dir: str = ".") -> None: ...
    @property
    def file(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def units(self) -> str: ...
    @property
    def part(self) -> Part: ...
    @property
    def obstacles(self) -> list[Obstacle]: ...
    @property
    def assembly_path(self) -> list[FloatArray]: ...
    @property
    def hand(self) -> dict[str, Any]: ...
    grip: str
    approach_point: Optional[FloatArray]
    seed: int
    grasps: Optional[int]
    time: Optional[float]
    threads: int
    mu: float
    edges: int
    shake_enabled: bool
    shake_top: int

def load_scene(path: str) -> Scene:
    """Reads and validates a scene file; ValueError 'file:line: ...' for any problem."""

def plan(
    scene: Scene,
    grasps: Optional[int] = None,
    time: Optional[float] = None,
    threads: Optional[int] = None,
    seed: Optional[int] = None,
    progress: Optional[Callable[[int, float], Any]] = None,
    keep_rejected: bool = False,
) -> PlanResult:
    """Plans grasps as `graspsim plan` does; Ctrl-C returns the samples done (interrupted=True).

    Every usable grasp is kept; of the rejected samples a few examples per reason (all counted
    in the summary), or every one with keep_rejected=True (`graspsim plan --keep-rejected`)."""

def quality(
    contacts: Union[npt.ArrayLike, Sequence[Contact], Sequence[dict[str, Any]]],
    mu: float = 0.5,
    edges: int = 8,
    torque_origin: Sequence[float] = (0.0, 0.0, 0.0),
    torque_scale: float = 1.0,
    reference: bool = False,
) -> dict[str, Any]:
    """epsilon, volume, force_closure and reason of one grasp, as `graspsim quality`."""

def shake(
    scene: Scene,
    grasps: Union[PlanResult, Sequence[Grasp]],
    top: Optional[int] = None,
    threads: Optional[int] = None,
) -> list[Grasp]:
    """Shakes the best `top` usable grasps; returns them with their shake outcomes."""

def color(scene: Scene, method: Optional[str] = None, threads: Optional[int] = None) -> dict[str, Any]:
    """Per-vertex feasibility values (psd or clearance) of the part as numpy arrays."""

def render(
    scene: Scene,
    grasp: Optional[Grasp] = None,
    view: str = "",
    size: Optional[tuple[int, int]] = None,
    supersample: int = 0,
    threads: Optional[int] = None,
) -> npt.NDArray[np.uint8]:
    """The scene, or one grasp, as an H x W x 3 uint8 image."""

def hands() -> list[dict[str, Any]]:
    """The built-in hands."""

def grips(hand: str = "human") -> list[dict[str, Any]]:
    """A built-in hand's grips with open and closed joint angles."""
