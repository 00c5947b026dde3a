"""The configuration of a jump: one frozen dataclass per section, every field with its unit.

Defaults are the paper's values where it gives them (k = 5600 N/m, tiptoe over the last 30 %
of the motion, 400 W knee target) and documented choices elsewhere (docs/method.md).
Every numeric field has a lower and an upper bound (`jumpgen config` prints them). The bounds
keep the physically plausible ranges and the defaults, and keep one plan + simulate run
bounded in time (about a minute at most on two cores); the combined durations are checked
in `jumpgen.config.io` (planned samples and physics steps).
Sign convention of every pitch angle: right-handed about the world/body +y axis (pointing to
the robot's left), so knee flexion and forward trunk lean are positive, hip flexion, ankle
dorsiflexion, shoulder flexion (arm forward/up) and elbow flexion are negative.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from jumpgen.config.fields import param


@dataclass(frozen=True)
class SlipParams:
    """Spring-loaded inverted pendulum with a linear actuator (§II-B, Eqs. 1-2)."""

    stiffness_n_per_m: float = param(
        5600.0, "leg spring stiffness k (Eqs. 1-2)", "N/m", ge=100.0, le=1e6
    )
    stroke_amplitude_m: float = param(
        0.05, "amplitude of the sine stroke of the linear actuator", "m", gt=0, le=0.5
    )
    stroke_period_s: float = param(
        0.7, "period of the sine stroke (sinking, then push-off)", "s", ge=0.1, le=5.0
    )
    max_duration_s: float = param(
        3.0, "give up when no take-off happens within this time", "s", ge=0.1, le=10.0
    )


@dataclass(frozen=True)
class TiptoeParams:
    """Tiptoe phase and the angular momentum that keeps the ZMP at the toe (§II-C, Eq. 3)."""

    fraction: float = param(
        0.3, "share of the motion (start to take-off) spent on the tiptoe", "-", gt=0, lt=1
    )
    zmp_margin_m: float = param(
        0.0,
        "on the tiptoe the planned ZMP is this far behind the toe contact point (0: on the "
        "toe line, the only place the toe spheres alone can hold it, as the paper plans)",
        "m",
        ge=0,
        le=0.1,
    )
    com_offset_m: float = param(
        -0.04, "forward COM target relative to the toe at the tiptoe start", "m", ge=-0.2, le=0.2
    )
    com_shift_s: float = param(
        1.25,
        "duration of the COM shift toward the toe before the stroke starts (0: the shift "
        "runs from the stroke start to the tiptoe start instead); 1.25 s keeps the planned "
        "ZMP 2 cm inside the foot on the built-in robot",
        "s",
        ge=0,
        le=10.0,
    )
    momentum_profile: str = param(
        "quintic",
        "the angular momentum before the tiptoe: the ZMP moves from under the COM to the "
        "toe by a smoothstep over the jump and L_y follows from Eq. 3 (zmp_ramp), or a "
        "quintic in L_y from rest to the tiptoe values, the ZMP free on the way (quintic)",
        "-",
        choices=("zmp_ramp", "quintic"),
    )
    momentum_anchor: str = param(
        "tiptoe_start",
        "with the quintic profile, where the planned angular momentum L_y is zero besides "
        "t = 0: at the tiptoe start, or at take-off (no rotation in flight)",
        "-",
        choices=("tiptoe_start", "takeoff"),
    )


@dataclass(frozen=True)
class ArmParams:
    """Arm swing by quintic splines through three keyframes (§II-D).

    Keyframes are (initial posture, lowest point of the swing, top of the swing). The defaults
    are our choice (the paper gives no values): a backswing with the elbow straightening, then
    a forward-up swing during the push in which the elbow flexes, sized so that the Arm Swing's
    simulated shoulder and elbow peaks come near the paper's Table II (350 W, 200 W) within the
    robot's velocity and torque limits (docs/method.md, §II-D).
    """

    shoulder_keyframes_rad: tuple[float, float, float] = param(
        (0.0, 0.6, -1.8),
        "shoulder pitch at the initial, lowest and top keyframes (+ swings the arm back: "
        "hanging, 0.6 rad behind, 1.8 rad forward-up)",
        "rad",
        length=3,
        ge=-math.pi,
        le=math.pi,
    )
    elbow_keyframes_rad: tuple[float, float, float] = param(
        (-0.3, -0.05, -2.1),
        "elbow pitch at the initial, lowest and top keyframes (- flexes: nearly straight at "
        "the back of the swing, flexed 2.1 rad at the top)",
        "rad",
        length=3,
        ge=-math.pi,
        le=math.pi,
    )
    low_time_s: float = param(
        0.25,
        "time of the lowest point of the swing, from the start of the jump proper (the "
        "upswing starts late in the sinking)",
        "s",
        ge=0.01,
        le=10.0,
    )
    top_time_s: float = param(
        0.6,
        "time of the top of the swing, from the start of the jump proper (about the planned "
        "take-off: the upswing spans the push)",
        "s",
        ge=0.01,
        le=10.0,
    )


@dataclass(frozen=True)
class FootParams:
    """Foot posture rules (§II-E)."""

    ankle_threshold_margin_rad: float = param(
        0.05,
        "heel raise starts this far before the ankle dorsiflexion limit",
        "rad",
        ge=0,
        le=0.5,
    )
    ankle_entry_band_rad: float = param(
        0.03,
        "the ankle-limit heel raise ramps in over this band centred on the threshold (the "
        "raise is a C1 function of the ankle, so the planned accelerations do not step; "
        "0: the paper's switch at the threshold)",
        "rad",
        ge=0,
        le=0.2,
    )
    ankle_release_band_rad: float = param(
        0.03,
        "beyond the entry band, the ankle-limit hold fades out over this band (0: switch at "
        "once; with the zmp_ramp momentum profile the ankle leaves it at up to 6 rad/s, and "
        "0.2 keeps the accelerations from stepping)",
        "rad",
        ge=0,
        le=0.3,
    )
    tiptoe_pitch_rad: float = param(
        0.85, "planned foot pitch (heel up) reached at take-off", "rad", ge=0, le=1.4
    )
    heel_contact_tolerance_m: float = param(
        0.001,
        "heel counts as on the ground below this height above its rest height",
        "m",
        gt=0,
        le=0.05,
    )


@dataclass(frozen=True)
class WholeBodyParams:
    """Whole-body resolution (§II-F, Eqs. 4-10)."""

    rate_hz: float = param(1000.0, "output rate of the joint trajectory", "Hz", ge=50, le=20000)
    method: str = param(
        "kinematic",
        "how the joint trajectory is resolved: the paper's joint rates from the COM and "
        "momentum references (kinematic, Eqs. 4-10), or a QP per step over joint accelerations "
        "and contact forces with torque, friction and joint limits as hard constraints "
        "(dynamic, section [dynamic])",
        "-",
        choices=("kinematic", "dynamic"),
    )
    com_gain_1_s: float = param(
        200.0, "feedback gain on the COM position error", "1/s", ge=0, le=10000.0
    )
    toe_gain_1_s: float = param(600.0, "feedback gain on the toe drift", "1/s", ge=0, le=10000.0)
    arm_gain_1_s: float = param(
        200.0, "feedback gain on the arm joint error", "1/s", ge=0, le=10000.0
    )
    foot_gain_1_s: float = param(
        100.0, "feedback gain on the foot pitch error", "1/s", ge=0, le=10000.0
    )
    damping: float = param(
        1e-6, "damped least squares: damping added to the normal matrix", "-", ge=0, le=1.0
    )
    joint_weights: tuple[float, float, float, float, float, float] = param(
        (1.0, 1.0, 1.0, 1.0, 1.0, 1.0),
        "weights of the minimised joint-rate norm per role (shoulder, elbow, trunk, hip, knee, "
        "ankle); all 1 is the paper's minimum norm, a larger weight makes a joint move less",
        "-",
        length=6,
        gt=0,
        le=1e6,
    )
    joint_limits: str = param(
        "enforce",
        "joint ranges and velocity limits: keep every pitch-role rate within them, the COM and "
        "secondary rows giving way (enforce), or only report violations (report)",
        "-",
        choices=("enforce", "report"),
    )
    limit_approach_s: float = param(
        0.02,
        "with enforced limits, a joint moves toward a range limit at most at (distance to it) "
        "/ this, so it slows down before the stop instead of hitting it",
        "s",
        gt=0,
        le=1.0,
    )
    takeoff_rule: str = param(
        "ground_force",
        "where the ground phase ends: when the resolved motion's vertical ground force "
        "m (z_G'' + g) first reaches zero in the push-off (ground_force), or at the spring "
        "model's unloading time as in the paper, even where the floor would have to pull "
        "(slip; the plan then reports the pull)",
        "-",
        choices=("ground_force", "slip"),
    )
    flight_duration_s: float = param(
        0.5,
        "flight part appended after take-off (the joints decelerate toward the stance)",
        "s",
        ge=0,
        le=5.0,
    )
    flight_jerk_limit_rad_s3: float = param(
        10000.0,
        "in flight no joint's acceleration changes faster than this (10 rad/s² per 1 ms "
        "sample), so the accelerations do not step at take-off",
        "rad/s³",
        ge=100.0,
        le=1e6,
    )
    flight_torque_share: float = param(
        0.5,
        "in flight each joint decelerates with at most this share of its torque limit "
        "(over its inertia; the rest is left for the coupling between joints)",
        "-",
        gt=0,
        le=1.0,
    )


@dataclass(frozen=True)
class DynamicParams:
    """Dynamic whole-body resolution (wholebody.method = "dynamic"; the project's extension)."""

    com_weight: float = param(
        1000.0, "weight of the COM acceleration task (x, z)", "1/(m/s²)²", gt=0, le=1e8
    )
    com_frequency_rad_s: float = param(
        30.0,
        "natural frequency of the COM task's critically damped PD on the tracking error",
        "rad/s",
        ge=0,
        le=1000.0,
    )
    momentum_weight: float = param(
        1.0, "weight of the angular momentum rate task (Eq. 3)", "1/(N·m)²", ge=0, le=1e8
    )
    momentum_gain_1_s: float = param(
        30.0, "feedback gain on the angular momentum error", "1/s", ge=0, le=1000.0
    )
    arm_weight: float = param(
        10.0, "weight of the arm swing task (shoulder, elbow)", "1/(rad/s²)²", ge=0, le=1e8
    )
    arm_frequency_rad_s: float = param(
        30.0, "natural frequency of the arm task's PD", "rad/s", ge=0, le=1000.0
    )
    arm_task: str = param(
        "joints",
        "what the arm swing task tracks: the shoulder and elbow pitch joints' splines "
        "(joints), or the hand's position relative to the shoulder in the trunk frame that "
        "those splines give on the robot's own arm, tracked over every arm joint (hand: for "
        "an arm without one sagittal shoulder joint; docs/method.md)",
        "-",
        choices=("joints", "hand"),
    )
    foot_weight: float = param(
        10.0, "weight of the foot pitch task on the tiptoe", "1/(rad/s²)²", ge=0, le=1e8
    )
    foot_frequency_rad_s: float = param(
        30.0, "natural frequency of the foot pitch task's PD", "rad/s", ge=0, le=1000.0
    )
    lateral_weight: float = param(
        10.0,
        "weight of the tasks holding the sagittal symmetry: base y, roll, yaw, the non-pitch "
        "joints at their stance, left = right",
        "1/(rad/s²)²",
        ge=0,
        le=1e8,
    )
    lateral_frequency_rad_s: float = param(
        30.0, "natural frequency of the symmetry tasks' PD", "rad/s", ge=0, le=1000.0
    )
    posture_weight: float = param(
        0.01, "weight of the posture regulariser toward the stance", "1/(rad/s²)²", ge=0, le=1e6
    )
    trunk_weight: float = param(
        0.0,
        "weight of the task holding the trunk link's world pitch at the stance's on the "
        "ground (0: no such task; for a robot whose waist torque cannot hold a leaning upper "
        "body in the push, docs/robots.md)",
        "1/(rad/s²)²",
        ge=0,
        le=1e8,
    )
    trunk_frequency_rad_s: float = param(
        10.0, "natural frequency of the trunk pitch task's PD", "rad/s", ge=0, le=1000.0
    )
    posture_frequency_rad_s: float = param(
        3.0, "natural frequency of the posture regulariser's PD", "rad/s", ge=0, le=1000.0
    )
    effort_weight: float = param(
        0.1,
        "weight of the torque effort Σ w_role (τ / τ_limit)² (the paper's weight matrix: "
        "wholebody.joint_weights per role, each torque over its joint's limit)",
        "-",
        ge=0,
        le=1e6,
    )
    force_regularisation: float = param(
        1e-6, "weight of ‖f‖² (shares the load between the contact points)", "1/N²", gt=0, le=1.0
    )
    torque_share: float = param(
        0.9,
        "the plan uses at most this share of each joint's torque limit (the rest is left to "
        "the servo's feedback in the verification)",
        "-",
        gt=0,
        le=1.0,
    )
    braking_torque_share: float = param(
        0.5,
        "a joint must be able to brake before its range and velocity limits with this share "
        "of its torque limit over its inertia (diagonal of the mass matrix at the stance)",
        "-",
        gt=0,
        le=1.0,
    )
    braking_rad_s2: float = param(
        0.0,
        "a fixed braking acceleration for every joint instead (0: from the torque share)",
        "rad/s²",
        ge=0,
        le=1e5,
    )
    tilt_margin_rad: float = param(
        0.02,
        "the plan keeps the trunk's tilt from the vertical this far below the simulation's "
        "fall bound sim.fall_tilt_rad",
        "rad",
        ge=0,
        le=0.5,
    )
    tilt_braking_rad_s2: float = param(
        30.0,
        "the trunk's tilt must be able to stop before its bound with this deceleration",
        "rad/s²",
        gt=0,
        le=1e4,
    )
    takeoff_force_n: float = param(
        1.0,
        "take-off: the planned vertical contact forces sum to at most this after the lowest point",
        "N",
        ge=0,
        le=1000.0,
    )
    contact_transition_s: float = param(
        0.0,
        "a contact point that opens on the ground (the heels at the tiptoe start) unloads "
        "over this long before: its normal force's upper bound ramps from its force to 0 "
        "(TSID's contact transition; 0: the force may step to 0)",
        "s",
        ge=0,
        le=0.2,
    )
    contact_model: str = param(
        "soft",
        "the plan's contact law on a closed point: rigid (it does not accelerate), or soft "
        "(MuJoCo's soft contact law J q̈ = a_ref − R f on its normal and tangential rows, "
        "from the MJCF's solref, solimp and margin: the sphere sinks under load and a "
        "loaded contact creeps, as in the verification)",
        "-",
        choices=("rigid", "soft"),
    )
    flight_frequency_rad_s: float = param(
        15.0,
        "in flight every joint returns to the stance by a critically damped PD of this "
        "natural frequency, within its torque and braking limits",
        "rad/s",
        ge=0,
        le=1000.0,
    )


@dataclass(frozen=True)
class SimParams:
    """MuJoCo verification (§III); see docs/simulation.md for every choice."""

    timestep_s: float = param(0.0005, "physics timestep", "s", ge=1e-5, le=0.005)
    feedforward: str = param(
        "plan",
        "joint torques added to the position servos: the plan's inverse dynamics (plan), or "
        "none (the servos alone track the joint angles)",
        "-",
        choices=("none", "plan"),
    )
    kp_nm_per_rad: float = param(
        10000.0, "servo stiffness of every joint", "N·m/rad", ge=1.0, le=1e6
    )
    kv_nms_per_rad: float = param(
        100.0, "servo damping of every joint", "N·m·s/rad", ge=0, le=10000.0
    )
    servo_damping: str = param(
        "auto",
        "how the leg pitch servos' damping kv (v_ref - v) is applied: integrated by MuJoCo's "
        "implicitfast step (implicit; the constraint solver's contact forces then assume an "
        "acceleration the damped step does not take, and the feet do not carry the planned "
        "load), from the velocity of each physics step (sampled; the contact forces follow "
        "MuJoCo's soft law, which a dynamic plan carries), or sampled for a dynamic plan with "
        "soft contacts and implicit otherwise (auto); the other joints' damping stays implicit",
        "-",
        choices=("auto", "implicit", "sampled"),
    )
    settle_s: float = param(0.5, "settling time on the floor before the motion", "s", ge=0, le=10.0)
    max_flight_s: float = param(
        1.0, "stop this long after take-off at the latest", "s", gt=0, le=5.0
    )
    apex_margin_s: float = param(
        0.02,
        "keep simulating this long after the COM starts to fall in flight",
        "s",
        ge=0,
        le=1.0,
    )
    contact_force_threshold_n: float = param(
        1.0, "a sphere carries load when its normal force exceeds this", "N", ge=0, le=100.0
    )
    heel_lift_m: float = param(
        0.002,
        "a heel counts as raised (tiptoe) when its sphere is this far above the floor",
        "m",
        gt=0,
        le=0.05,
    )
    fall_tilt_rad: float = param(
        1.0, "fell: trunk tilt from the vertical beyond this", "rad", gt=0, le=3.2
    )
    fall_com_ratio: float = param(
        0.5, "fell: COM height below this share of the standing COM height", "-", gt=0, lt=1
    )
    zmp_tolerance_m: float = param(
        0.01,
        "ZMP counts as inside the support this far beyond the contact points",
        "m",
        ge=0,
        le=0.1,
    )
    diverge_speed: float = param(
        200.0,
        "diverged: any joint or base speed beyond this (13x the robot's joint velocity "
        "limit; only a numerically unstable run gets there)",
        "rad/s or m/s",
        ge=10.0,
        le=10000.0,
    )
    landing: str = param(
        "controlled",
        "what happens after the flight's apex: it goes on into a landing controlled from the "
        "measured touchdown by the dynamic resolution's QP at the servo rate until the robot "
        "stands still, falls or bounces (controlled: status landed, fell, bounced or "
        "unsettled; docs/simulation.md 'Landing'), or no controller takes over (none, a "
        "jump-only verification: the run stops apex_margin_s after the apex, status jumped; "
        "a plan with its own landing is tracked by the servos to its end)",
        "-",
        choices=("none", "controlled"),
    )
    landing_frequency_rad_s: float = param(
        6.0,
        "natural frequency of the critically damped spring-damper that takes the COM from its "
        "measured touchdown position and velocity to rest over the feet at the stance height "
        "(its peak deceleration is 2 w v_touchdown)",
        "rad/s",
        gt=0.5,
        le=50.0,
    )
    landing_posture_weight: float = param(
        1.0,
        "cost of the landing controller's posture task (every joint to the stance)",
        "-",
        gt=0,
        le=1e4,
    )
    landing_posture_frequency_rad_s: float = param(
        6.0,
        "natural frequency of the landing controller's posture task",
        "rad/s",
        gt=0,
        le=100.0,
    )
    landing_momentum_weight: float = param(
        100.0,
        "cost of the landing controller's angular momentum task (L_y to 0); measured on the "
        "built-in No Swing: 1 (the plan's dynamic.momentum_weight) falls backward at 2.51 s, "
        "100 lands",
        "-",
        gt=0,
        le=1e5,
    )
    landing_cop_margin_m: float = param(
        0.022,
        "the landing controller's centre of pressure at least this far inside the support "
        "(the plan's: feasibility.cop_margin_m + 2 mm)",
        "m",
        ge=0,
        le=0.1,
    )
    landing_leg_compensation: bool = param(
        True,
        "in flight, the hips take the base's pitch off their stance angles, so the legs keep "
        "the stance's orientation in the world and the feet land under the COM",
        "-",
    )
    landing_base_weight: float = param(
        10.0,
        "on the floor, the cost of the base's pitch to the stance's (0: off)",
        "-",
        ge=0,
        le=1e5,
    )
    landing_placement_weight: float = param(
        100.0,
        "in flight, the cost of each foot's mean contact point x under the COM as at the "
        "stance (0: off)",
        "-",
        ge=0,
        le=1e5,
    )
    landing_placement_frequency_rad_s: float = param(
        15.0,
        "natural frequency of the foot placement task in flight",
        "rad/s",
        gt=0,
        le=100.0,
    )
    landing_kp_nm_per_rad: float = param(
        1000.0,
        "servo stiffness of every joint from the touchdown: the servos track the landing "
        "controller's state integrated from the measured one over each control period, its "
        "torques fed forward (0: pure torque control)",
        "N·m/rad",
        ge=0,
        le=1e6,
    )
    landing_kv_nms_per_rad: float = param(
        10.0,
        "servo damping of every joint from the touchdown (with landing_kp_nm_per_rad)",
        "N·m·s/rad",
        ge=0,
        le=10000.0,
    )
    standstill_s: float = param(
        1.0, "landed: standing still this long after the touchdown", "s", gt=0, le=10.0
    )
    standstill_speed_mps: float = param(
        0.05, "standing still: COM speed below this", "m/s", gt=0, le=1.0
    )
    standstill_pitch_rad: float = param(
        0.1, "standing still: base pitch within this of the stance's", "rad", gt=0, le=1.0
    )
    fall_pitch_rad: float = param(
        0.6,
        "fell (after the touchdown): base pitch this far from the stance's",
        "rad",
        gt=0,
        le=3.2,
    )
    bounce_s: float = param(
        0.02,
        "bounced: airborne this long without a break after the touchdown",
        "s",
        gt=0,
        le=1.0,
    )
    landing_time_cap_s: float = param(
        4.0,
        "unsettled: no standstill nor fall this long after the touchdown",
        "s",
        gt=0,
        le=20.0,
    )


@dataclass(frozen=True)
class CalibrationParams:
    """Adjustment of one motion parameter to a peak knee output (§III)."""

    knee_power_target_w: float = param(
        400.0, "target maximum instantaneous knee output", "W", gt=0, le=1e5
    )
    tolerance: float = param(0.02, "relative tolerance on the knee output", "-", ge=0.001, lt=1)
    parameter: str = param(
        "slip.stroke_amplitude_m",
        "the motion parameter that is adjusted",
        "-",
        choices=("slip.stroke_amplitude_m",),
    )
    bracket: tuple[float, float] = param(
        (0.035, 0.09),
        "range searched for the parameter (both ends must also be allowed values of it, "
        "checked before the first run)",
        "m",
        length=2,
        gt=0,
        le=1.0,
    )
    if_unreached: str = param(
        "closest",
        "when the target cannot be reached: run with the closest value tried and record why "
        "(closest), or stop with an error (error)",
        "-",
        choices=("closest", "error"),
    )
    max_iterations: int = param(30, "root-finder iteration limit", "-", ge=1, le=200)
    within_joint_limits_only: bool = param(
        True,
        "skip parameter values whose plan leaves a joint range or exceeds a joint velocity "
        "limit (as failed evaluations); the plan's dynamics verdict (torque, CoP, friction, "
        "flight power: plan.json dynamics.feasible) is not checked here",
        "-",
    )


@dataclass(frozen=True)
class LandingParams:
    """The planned landing of the dynamic resolution (the project's extension, method.md).

    From touchdown the COM rides a virtual leg spring (stiffness ``leg_stiffness_n_per_m``,
    damping ratio ``damping_ratio``) unloaded at touchdown down to its lowest point, then a
    quintic brings it back up to the stance height in ``recovery_s``, and the robot stands
    still for ``standing_s``. Only ``wholebody.method = "dynamic"`` plans it.
    """

    planned: bool = param(
        True,
        "the dynamic resolution plans the landing after the flight, with the soft contact law "
        "(false, or dynamic.contact_model = rigid: the plan ends in flight, the joints braking "
        "toward the stance)",
        "-",
    )
    leg_stiffness_n_per_m: float = param(
        15000.0,
        "the COM's virtual leg spring from touchdown (unloaded at touchdown): with the "
        "damping it sets the landing's peak ground force",
        "N/m",
        ge=500.0,
        le=200000.0,
    )
    damping_ratio: float = param(
        0.5,
        "damping ratio of the landing spring-damper (1: critically damped)",
        "-",
        ge=0.3,
        le=2.0,
    )
    recovery_s: float = param(
        0.6,
        "time from the landing's lowest COM point back up to the stance COM height (a quintic)",
        "s",
        gt=0.0,
        le=5.0,
    )
    standing_s: float = param(
        1.0,
        "standing still at the stance after the recovery",
        "s",
        ge=0.0,
        le=10.0,
    )
    feet_weight: float = param(
        1000.0,
        "weight of the landing's foot tasks: in flight each foot's point goes to its stance "
        "offset from the COM and the feet to flat; on the landing the feet stay flat",
        "1/(m/s²)²",
        gt=0.0,
        le=1e8,
    )
    feet_frequency_rad_s: float = param(
        20.0,
        "natural frequency of the landing's foot tasks' PD",
        "rad/s",
        gt=0.0,
        le=1000.0,
    )
    takeoff_momentum_weight: float = param(
        0.0,
        "with a landing planned, the tiptoe's angular momentum task tracks L_y to zero at this "
        "weight instead of Eq. 3's reference at dynamic.momentum_weight: the robot leaves the "
        "floor without the arm swing's forward turn (0: Eq. 3's reference)",
        "1/(N·m)²",
        ge=0.0,
        le=1e8,
    )
    capture_gain: float = param(
        0.0,
        "in flight each foot's stance offset from the COM is moved forward by this share of "
        "the COM's capture offset v_x / omega (omega = sqrt(g / stance COM height)): the feet "
        "touch down where the COM's horizontal speed can be stopped over them (0: the stance "
        "offset)",
        "-",
        ge=0.0,
        le=2.0,
    )
    momentum_task_weight: float = param(
        100.0,
        "weight of the landing's angular momentum task (L_y to zero)",
        "1/(N·m)²",
        gt=0.0,
        le=1e8,
    )
    stance_posture_weight: float = param(
        0.0,
        "weight of the landing's posture task: every joint to the stance (the blend from the "
        "touchdown posture), ramped in from the lowest COM point over stance_ramp_s (0: not "
        "built, the posture regulariser alone)",
        "1/(rad/s²)²",
        ge=0.0,
        le=1e6,
    )
    stance_base_weight: float = param(
        0.0,
        "weight of the landing's base pitch task (the base's world pitch to the stance's, the "
        "feet flat on the floor: the body upright over them), ramped in as the posture task "
        "(0: not built; off by default: on the built-in robot's No Swing and the G1's Arm "
        "Swing it holds the base upright at the cost of the COM over the feet, docs/method.md)",
        "1/(rad/s²)²",
        ge=0.0,
        le=1e6,
    )
    stance_frequency_rad_s: float = param(
        6.0,
        "natural frequency of the landing's posture task's critically damped PD",
        "rad/s",
        gt=0.0,
        le=100.0,
    )
    stance_ramp_s: float = param(
        0.3,
        "time over which the landing's posture task's weight rises (a quintic, 0 to "
        "stance_posture_weight) from the lowest COM point: the absorption is not disturbed",
        "s",
        gt=0.0,
        le=5.0,
    )


@dataclass(frozen=True)
class FeasibilityParams:
    """What a plan must meet to be physically feasible (the project's extension, method.md)."""

    cop_margin_m: float = param(
        0.02,
        "with the heels down, the planned centre of pressure at least this far inside the "
        "heel-toe support (on the tiptoe it must be at the toe: the support is a line)",
        "m",
        ge=0.0,
        le=0.1,
    )
    wrench_tolerance_n: float = param(
        2.0,
        "the contact forces meet the planned centroidal wrench when the error is below this "
        "(force [N], and moment [N·m] per metre)",
        "N",
        ge=0.01,
        le=100.0,
    )


@dataclass(frozen=True)
class JumpgenConfig:
    """The whole configuration of a jump; every section has documented defaults."""

    slip: SlipParams = SlipParams()
    tiptoe: TiptoeParams = TiptoeParams()
    arm: ArmParams = ArmParams()
    foot: FootParams = FootParams()
    wholebody: WholeBodyParams = WholeBodyParams()
    dynamic: DynamicParams = DynamicParams()
    sim: SimParams = SimParams()
    calibration: CalibrationParams = CalibrationParams()
    feasibility: FeasibilityParams = FeasibilityParams()
    landing: LandingParams = LandingParams()


RENAMED_KEYS: dict[str, tuple[str, str]] = {
    "calibration.feasible_plans_only": (
        "calibration.within_joint_limits_only",
        "it checks the joint ranges and velocity limits only, not the plan's dynamics verdict",
    ),
}
"""Old dotted key -> (its new name, why it was renamed): an old key is refused, naming the new."""


def default_config() -> JumpgenConfig:
    """Return the default configuration (the paper's values where it gives them)."""
    return JumpgenConfig()
