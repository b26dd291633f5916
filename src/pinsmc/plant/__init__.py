"""The true plant: a perturbed robot and composable effects on its torque path.

Contract: every effect is an :class:`Effect` with an activation window ``[start, end)`` [s] and one method,
``apply(t, q, v, tau) -> tau``; the :class:`Plant` applies them in the documented stage order
(dead zone, saturation, wiring, loss of effectiveness, stuck actuators, bias, friction, disturbance).
"""

from pinsmc.plant.actuation import Actuation
from pinsmc.plant.dead_zone import DeadZone
from pinsmc.plant.disturbance import Disturbance
from pinsmc.plant.effect import Effect, Stage
from pinsmc.plant.faults import BiasFault, LossOfEffectiveness, StuckActuator
from pinsmc.plant.friction import Friction
from pinsmc.plant.plant import Plant
from pinsmc.plant.saturation import Saturation
from pinsmc.plant.wiring import Wiring

EFFECTS: dict[str, type[Effect]] = {
    "dead_zone": DeadZone,
    "saturation": Saturation,
    "wiring": Wiring,
    "loss_of_effectiveness": LossOfEffectiveness,
    "stuck": StuckActuator,
    "bias": BiasFault,
    "friction": Friction,
    "disturbance": Disturbance,
}
"""Effects by name, for scenario files and the CLI (the same classes as the Python API)."""
FAULT_NAMES = {cls.__name__: cls.fault_name for cls in EFFECTS.values() if cls.is_fault}
"""Each fault class name -> the fault in words (``"LossOfEffectiveness"`` -> ``"loss of effectiveness"``)."""


def is_fault_description(description: object) -> bool:
    """Whether one entry of ``metadata["plant_effects"]`` describes a fault (a healthy wiring ``B = I`` does not)."""
    if not isinstance(description, dict):
        return False
    kind = next((cls for cls in EFFECTS.values() if cls.__name__ == description.get("type")), None)
    return kind is not None and kind.describes_fault(description)


__all__ = [
    "Actuation",
    "EFFECTS",
    "FAULT_NAMES",
    "BiasFault",
    "DeadZone",
    "Disturbance",
    "Effect",
    "Friction",
    "LossOfEffectiveness",
    "Plant",
    "Saturation",
    "Stage",
    "StuckActuator",
    "Wiring",
    "is_fault_description",
]
