"""Model parameters with their defaults, units and bounds, validated in one place."""
import math
from dataclasses import dataclass, fields

from . import config


@dataclass
class Params:
    """Parameters of one simulation (paper Table 1 defaults where the paper gives them).

    rock_density: kg/m3 (2700).
    restitution_variation: relative perturbation of rn and rt at every impact, uniform in
        [-v, +v] (paper: 15 %).
    size_effect: relative growth of rn and rt from 1 m3 to very large blocks (bounded law
        r(V) = r0 (1 + s tanh(log10(V / 1 m3) / 2)); the paper states the effect, not the law).
    stop_velocity: m/s (0.5): a piece slower than this comes to rest where the slope is
        within the friction angle of its ground (or in a hollow); elsewhere it slides on.
    rolling: contact phase (rolling / sliding with the class friction) for bounces too low
        to fly; off = the paper's pure bouncing (slow pieces still slide to a place to rest).
    fragmentation: the paper's breakage model (Eqs. 1-8).
    energy_threshold_kj: E_threshold of Eq. 4 (kJ, paper 8000).
    survival_probability: P_br of Eq. 4 (paper 0.7): breakage when P_br < random[0, 1].
    breakage_energy_loss: C_b of Eq. 2 (the paper gives no value; default 0.1).
    power_law_c, power_law_b: c and b of Eqs. 5-6 (paper 0.02 and 1.0).
    cone_angle_deg: FULL apex angle theta of the fragments' cone (paper 10 deg).
    max_fragments: largest number of final pieces per released block.
    max_impacts, max_time_s, max_path_m: safety limits of one piece (status `limit`).
    """

    rock_density: float = 2700.0
    restitution_variation: float = 0.15
    size_effect: float = config.SIZE_EFFECT
    stop_velocity: float = 0.5
    rolling: bool = True
    fragmentation: bool = True
    energy_threshold_kj: float = 8000.0
    survival_probability: float = 0.7
    breakage_energy_loss: float = config.BREAKAGE_ENERGY_LOSS
    power_law_c: float = 0.02
    power_law_b: float = 1.0
    cone_angle_deg: float = 10.0
    max_fragments: int = config.MAX_FRAGMENTS_PER_BLOCK
    max_impacts: int = config.MAX_IMPACTS
    max_time_s: float = config.MAX_TIME_S
    max_path_m: float = config.MAX_PATH_M

    #: name -> (low, high, low inclusive, high inclusive); None = unbounded.
    BOUNDS = {
        "rock_density": (0.0, None, False, True),
        "restitution_variation": (0.0, 1.0, True, False),
        "size_effect": (0.0, 1.0, True, False),
        "stop_velocity": (0.0, None, False, True),
        "energy_threshold_kj": (0.0, None, True, True),
        "survival_probability": (0.0, 1.0, True, True),
        "breakage_energy_loss": (0.0, 1.0, True, True),
        "power_law_c": (0.0, None, False, True),
        "power_law_b": (0.0, None, False, True),
        "cone_angle_deg": (0.0, 180.0, True, True),
        "max_fragments": (1, None, True, True),
        "max_impacts": (1, None, True, True),
        "max_time_s": (0.0, None, False, True),
        "max_path_m": (0.0, None, False, True),
    }

    def validate(self):
        """Raise ValueError naming the first parameter outside its range."""
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name in ("rolling", "fragmentation"):
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f"parameter {f.name}: expected a number, got {value!r}")
            if isinstance(value, float) and math.isnan(value):
                raise ValueError(f"parameter {f.name}: is not a number (NaN)")
            lo, hi, lo_in, hi_in = self.BOUNDS[f.name]
            if lo is not None and (value < lo or (value == lo and not lo_in)):
                op = ">=" if lo_in else ">"
                raise ValueError(f"parameter {f.name} = {value}: must be {op} {lo}")
            if hi is not None and (value > hi or (value == hi and not hi_in)):
                op = "<=" if hi_in else "<"
                raise ValueError(f"parameter {f.name} = {value}: must be {op} {hi}")
            if f.name != "energy_threshold_kj" and math.isinf(value):
                raise ValueError(f"parameter {f.name}: must be finite")
        return self
