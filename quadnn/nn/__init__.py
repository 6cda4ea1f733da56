"""Adaptive neural networks (paper Sec. ANN): activations, input features, the network module."""
