"""The dynamic whole-body resolution (``wholebody.method = "dynamic"``; the project's extension).

At every step a QP on the full Pinocchio model over the joint accelerations and the contact
forces (`qp`), with the equation of motion's floating-base rows, the closed contacts, friction,
torque and joint limits as hard constraints (`constraints`) and the paper's references as
weighted acceleration tasks (`tasks`); `stepper` integrates it, `resolve` turns the result into
the `JointTrajectory` every later layer reads. docs/method.md, "The dynamic resolution".
"""

from jumpgen.wholebody.dynamic.resolve import resolve_dynamic

__all__ = ["resolve_dynamic"]
