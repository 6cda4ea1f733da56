"""Sensors of the world side (the ``sensors`` config group): models that turn the plant's true state
into measurements, with noise drawn from each vehicle's own generator: the IMU
(:mod:`quadnn.sensors.imu`), position and velocity fixes (:mod:`quadnn.sensors.fix`), the suite a
config describes (:mod:`quadnn.sensors.suite`); :mod:`quadnn.sensors.allan` checks the noise."""

from quadnn.sensors import fix as fix  # registers the built-in sensors
from quadnn.sensors.allan import allan_deviation
from quadnn.sensors.imu import ADIS16448, Imu, ImuAxis, ImuParams

__all__ = ["ADIS16448", "Imu", "ImuAxis", "ImuParams", "allan_deviation"]
