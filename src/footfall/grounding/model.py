"""What the grounding stage takes and gives: body-relative contact candidates in, the carrier's
world translation out.

Canonical frame throughout: metres, seconds, +Y up, X and Z horizontal; frames are 0-based
rows. Every range is half-open, [start, stop): a flight from its first airborne frame to the
first frame back on the floor, a grip from its first frame held to the first let go (README
"Frame ranges").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

GRAVITY = 9.81  # m/s^2
FRICTION = 0.5  # shoe on floor: the lower end of the available friction (0.5-1.0)
FRICTION_MOST = 1.0  # the upper end: no stance pushes the body sideways harder than its vertical push
COM_PRIOR_SECONDS = 0.2  # the centre of mass keeps its horizontal velocity over ~0.2 s (a quarter stride)


@dataclass(frozen=True)
class GroundingInput:
    points: np.ndarray  # (frames, points, 3) contact candidates, body-relative
    com: np.ndarray  # (frames, 3) centre of mass, body-relative
    frame_time: float  # seconds
    first: int = 0  # frames before it (a reference pose) copy this frame's translation
    ground: float = 0.0  # floor height, metres
    gravity: float = GRAVITY
    point_rotations: list | None = None  # per point, (frames, 3, 3) world rotation of its joint
    point_kinds: tuple[str, ...] | None = None  # "ankle", "toe", "toe tip", ...
    point_feet: tuple[int, ...] | None = None  # per point, its foot (-1: none, a knee or a hand)
    radii: np.ndarray | None = None  # (points,) metres: the pad below each joint centre that touches the floor
    smooth: bool | None = None  # low-pass the input first: None when it jitters (signal.jitters), or always / never
    hands: np.ndarray | None = None  # (frames, 2, 3) left and right hand (their End Sites' mean), body-relative
    head_height: np.ndarray | None = None  # (frames,) the head's top, body-relative height
    hold_toes: bool = False  # hold planted toes still, the heel's roll giving way (pinning.hold_planted_toes)
    seats: bool = True  # a seat may carry a body its feet cannot (seating.py); False: the feet alone
    joins: tuple[int, ...] = ()  # frames at which one copy of a loop's cycle follows another: the pose
    # jumps there by the cycle's mismatch, a cut, not by motion
    terrain: str = "auto"  # "auto": footholds at distinct heights are terrain; "flat": one floor; "terrain"
    spin: np.ndarray | None = None  # (frames, 3) the body's angular momentum about its centre of mass per unit
    # mass, m^2/s (kinematics.forward_kinematics' spin): the ground's force passes the COM by the moment that changes it


@dataclass
class GroundingResult:
    translation: np.ndarray  # (frames, 3) world translation of the carrier
    contact: np.ndarray  # (frames, points) contact weight in [0, 1]
    airborne: np.ndarray  # (frames,) bool
    flights: list[tuple[int, int]]  # [first airborne frame, first frame back on the floor): the runs of airborne
    method: str
    warnings: list[str] = field(default_factory=list)
    radii: np.ndarray | None = None  # (points,) contact pad radii used, metres
    heel_how: str | None = None  # how the heel pads under the ankles were set (feet.HEEL_FROM_FALLS, ...)
    clearance: np.ndarray | None = None  # (frames,) height of the lowest contact pad above the floor, metres
    input_jitter: float | None = None  # m: the input's frame-to-frame noise, when it was filtered out
    smoothed_how: str | None = None  # "jitter" or "given" when the input was smoothed
    likely_fps: float | None = None  # when the motion looks played too fast: the likely frame rate (0: < 24)
    falls_share: float | None = None  # with it: the share of the accelerations at which the supported falls
    # stay within gravity (the motion slower, or its body smaller than read)
    grips: list[tuple[int, int]] = field(default_factory=list)  # [start, stop) frames hanging from the hands
    seats: list[tuple[int, int]] = field(default_factory=list)  # [start, stop) frames sitting: the seat holds the body
    within_friction: list[tuple[int, int]] = field(default_factory=list)  # [start, stop) frames whose pinned path
    # needed more than friction: the COM keeps the velocity either side there (momentum.within_friction)
    toes_held: int = 0  # frame transitions whose planted toes were held still (hold_toes)
    gravity_ratio: float | None = None  # the gravity the long flights fall under, over the one assumed (flights.measured_gravity)
    gravity_flights: int = 0  # how many flights told it
    starts_in_air: bool = False  # the take is cut in the air at its start: its first flight falls from frame `first`
    ends_in_air: bool = False  # ... at its end: its last flight runs to the last frame
    starts_hanging_m: float | None = None  # the take starts hanging (its first grip): the feet's median height over the floor there
    loop: dict | None = None  # one cycle of a loop: period_frames, stride_m, velocity_mps (x, z), speed_mps
    footholds: list = field(default_factory=list)  # terrain.Foothold per support: foot, [start, stop), height, position
    upsampled_by: int = 1  # the input was interpolated this many frames per frame to ground it (rate.py: below 22 fps,
    # a loop's cycle below 31)

    def __repr__(self) -> str:
        return (f"GroundingResult({self.method}: {len(self.translation)} frames, {self.contact.shape[1]} points, "
                f"{len(self.flights)} flights, {len(self.grips)} grips, {len(self.footholds)} footholds)")
