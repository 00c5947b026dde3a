"""Dynamics of a plan: what the floor and the joints must produce for it, and where they cannot.

Modules:

- `contact_dynamics`: inverse dynamics of a planned joint trajectory (contact forces in
  friction pyramids, joint torques);
- `feasibility`: the contact, torque, flight-power and clearance checks of those dynamics.
"""

from __future__ import annotations
