"""Adaptive neural networks (paper Sec. ANN): activations, input features, approximators (``mlp``, ...)."""

from quadnn.nn import adaptive as adaptive  # registers the architectures
from quadnn.nn import deep as deep
from quadnn.nn import linear as linear
from quadnn.nn import rbf as rbf
from quadnn.nn import zero as zero
from quadnn.nn.approximator import ARCHITECTURES, Approximator, make_approximator

__all__ = ["ARCHITECTURES", "Approximator", "make_approximator"]
