"""Wind models behind one interface, by registry name, composable by sum.

A :class:`WindModel` is a description; ``model.sampler(dt, rngs)`` starts one seeded
realisation per vehicle (one generator each) on a fixed time grid ``t = k dt``; the sampler returns
``(batch, 3)`` m/s (inertial, e3 down) each time it is called with the next grid time.
Spatial models (``uniform = False``, :class:`SpatialField`) are fields ``w(t, x)``: the loop
evaluates them at each vehicle's centre and rotor hubs every period (:mod:`quadnn.wind.field`).
To add a model: subclass :class:`WindModel` (time only: implement ``sampler``) or
:class:`SpatialField` (implement ``velocity``, or ``field`` for a random field), ``@register("name")``.
"""

from quadnn.wind.base import (
    WIND_MODELS,
    FieldSampler,
    Sum,
    WindModel,
    WindSampler,
    make_wind,
    register,
    wind_window,
)
from quadnn.wind.dryden import Dryden
from quadnn.wind.field import SpatialField
from quadnn.wind.front import GustFront
from quadnn.wind.frozen import FrozenTurbulence
from quadnn.wind.shear import Shear
from quadnn.wind.simple import Constant, CSVProfile, Gust, NoWind, Sinusoid
from quadnn.wind.tabulated import TabulatedField

__all__ = [
    "WIND_MODELS",
    "WindModel",
    "WindSampler",
    "FieldSampler",
    "SpatialField",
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
    "Shear",
    "GustFront",
    "FrozenTurbulence",
    "TabulatedField",
]
