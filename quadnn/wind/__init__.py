"""Wind models behind one interface, by registry name, composable by sum.

A :class:`WindModel` is a description; ``model.sampler(dt, rngs)`` starts one seeded
realisation per vehicle (one generator each) on a fixed time grid ``t = k dt``; the sampler returns
``(batch, 3)`` m/s (inertial, e3 down) each time it is called with the next grid time.
To add a model: subclass :class:`WindModel`, implement ``sampler``, ``@register("name")``.
"""

from quadnn.wind.base import WIND_MODELS, Sum, WindModel, WindSampler, make_wind, register, wind_window
from quadnn.wind.dryden import Dryden
from quadnn.wind.simple import Constant, CSVProfile, Gust, NoWind, Sinusoid

__all__ = [
    "WIND_MODELS",
    "WindModel",
    "WindSampler",
    "wind_window",
    "Sum",
    "make_wind",
    "register",
    "Dryden",
    "NoWind",
    "Constant",
    "Gust",
    "Sinusoid",
    "CSVProfile",
]
