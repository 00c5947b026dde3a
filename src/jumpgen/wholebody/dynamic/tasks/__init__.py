"""The tasks of the dynamic step: weighted acceleration rows (`task.AccelerationTask`).

One module per task: `com` (the SLIP height and forward quintic), `momentum` (L_y of Eq. 3),
`joints` (the arm swing, held joints, posture, the flight's return), `hand` (the arm swing
as the hands' paths relative to the shoulders, `dynamic.arm_task = "hand"`), `foot_pitch` (the foot
posture rule on the tiptoe), `foot_placement` (the feet under the COM before a
landing), `lateral` (no lateral base motion), `symmetry` (left = right),
`effort` (the torques over their limits: the paper's weight matrix), `trunk_pitch` (the trunk
held upright on the ground, off by default).
"""

from jumpgen.wholebody.dynamic.tasks.com import ComAccelerationTask
from jumpgen.wholebody.dynamic.tasks.effort import TorqueEffortTask
from jumpgen.wholebody.dynamic.tasks.foot_pitch import FootPitchTask
from jumpgen.wholebody.dynamic.tasks.foot_placement import FootPlacementTask
from jumpgen.wholebody.dynamic.tasks.hand import ArmPoints, HandTask, arm_points
from jumpgen.wholebody.dynamic.tasks.joints import JointTask
from jumpgen.wholebody.dynamic.tasks.lateral import BaseLateralTask
from jumpgen.wholebody.dynamic.tasks.momentum import MomentumRateTask
from jumpgen.wholebody.dynamic.tasks.symmetry import SymmetryTask
from jumpgen.wholebody.dynamic.tasks.task import AccelerationError, AccelerationTask
from jumpgen.wholebody.dynamic.tasks.trunk_pitch import TrunkPitchTask

__all__ = [
    "AccelerationError",
    "AccelerationTask",
    "ArmPoints",
    "BaseLateralTask",
    "ComAccelerationTask",
    "FootPitchTask",
    "FootPlacementTask",
    "HandTask",
    "JointTask",
    "MomentumRateTask",
    "SymmetryTask",
    "TorqueEffortTask",
    "TrunkPitchTask",
    "arm_points",
]
