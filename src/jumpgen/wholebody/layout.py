"""Names of the reduced sagittal state ``s`` and of its parts (the solver's vocabulary).

The reduced state is ``s = [x_0, z_0, pitch_0, θ_shoulder, θ_elbow, θ_trunk, θ_hip, θ_knee,
θ_ankle]``: base position in the world x-z plane [m], base pitch about +y [rad] and the six
pitch-role angles [rad]. ``ṡ`` and every row of the whole-body step (a `Task` row against ṡ)
use the same columns. Index with these names, never with bare numbers.

The rows of the step are named by their tasks: `jumpgen.wholebody.tasks.TASK_ROWS`.
"""

from __future__ import annotations

from jumpgen.vocabulary import ROLES

#: Size of the reduced state: 3 base coordinates + 6 pitch roles.
N_STATE = 9
#: Number of pitch roles (`jumpgen.vocabulary.ROLES`, in state order: ``s[JOINT_PART]``).
N_ROLES = len(ROLES)

#: Base x, world [m].
BASE_X = 0
#: Base z, world [m].
BASE_Z = 1
#: Base pitch about +y [rad].
BASE_PITCH = 2
#: Pitch-role angles [rad], in `jumpgen.vocabulary.ROLES` order.
SHOULDER, ELBOW, TRUNK, HIP, KNEE, ANKLE = range(3, N_STATE)

#: The base coordinates ``[x_0, z_0, pitch_0]``.
BASE = slice(BASE_X, BASE_PITCH + 1)
#: The six pitch-role angles (the joint part of ``s``) [rad].
JOINT_PART = slice(SHOULDER, N_STATE)
#: The arm roles ``[θ_shoulder, θ_elbow]`` [rad].
ARM = slice(SHOULDER, ELBOW + 1)
#: Columns whose sum is the foot pitch (all pitch axes parallel, Eq. 10): base pitch, hip,
#: knee, ankle.
FOOT_PITCH_CHAIN = (BASE_PITCH, HIP, KNEE, ANKLE)
