"""Sensors of the world side (issue 27, in progress): models that turn the plant's true state into
measurements, with noise drawn from each vehicle's own generator. Not yet wired into the flight
loop: :mod:`quadnn.sensors.imu` and the Allan-deviation check of its noise are the first parts."""

from quadnn.sensors.allan import allan_deviation
from quadnn.sensors.imu import ADIS16448, Imu, ImuAxis, ImuParams

__all__ = ["ADIS16448", "Imu", "ImuAxis", "ImuParams", "allan_deviation"]
