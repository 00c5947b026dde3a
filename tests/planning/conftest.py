import pytest

from jumpgen.planning.body import ArmSegments, PlanningBody


def make_body() -> PlanningBody:
    return PlanningBody(
        mass_kg=60.0,
        com_x_m=0.02,
        com_z_m=0.93,
        toe_x_m=0.15,
        heel_x_m=-0.05,
        arm=ArmSegments(
            upper_mass_kg=2 * 1.63,
            upper_length_m=0.275,
            upper_com_m=0.159,
            lower_mass_kg=2 * 1.34,
            lower_com_m=0.19,
        ),
        shoulder_range_rad=(-3.1, 1.0),
        elbow_range_rad=(-2.5, 0.0),
        ankle_range_rad=(-0.6, 0.8),
        contact_names=("toe", "heel"),
        tiptoe_names=("toe",),
    )


@pytest.fixture
def body() -> PlanningBody:
    return make_body()


@pytest.fixture(scope="session")
def refs_all():
    from jumpgen.config.params import JumpgenConfig
    from jumpgen.planning.references import plan_references
    from jumpgen.planning.scenarios import Scenario

    b = make_body()
    return b, {s: plan_references(b, JumpgenConfig(), s) for s in Scenario}
