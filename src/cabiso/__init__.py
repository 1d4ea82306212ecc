"""cabiso: seismic and vibration isolation of cabinets on hysteretic isolators.

Units are SI everywhere: m, s, kg, N.
"""

from .errors import InputError
from .isolators import PUBLISHED, BoucWenLaw, Isolator, published_isolator
from .motions.ground_motion import GroundMotion
from .motions.harmonic import HarmonicMotion
from .motions.formats import read_record
from .system import Cabinet
from .config import load_cabinet

__version__ = "0.1.0"

__all__ = ["BoucWenLaw", "Cabinet", "GroundMotion", "HarmonicMotion", "InputError",
           "Isolator", "PUBLISHED", "load_cabinet", "published_isolator", "read_record",
           "__version__"]
