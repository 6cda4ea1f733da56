"""quadnn: geometric adaptive neural-network control of quadrotors in wind (Bisheban & Lee).

Conventions (docs/model.md section 1): inertial e3 and body b3 point down, R maps body to
inertial, Omega is the body angular velocity, SI units, float64.
"""

__version__ = "0.1.0"
