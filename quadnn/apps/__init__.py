"""The command-line applications: ``quadnn-fly`` (Hydra), ``quadnn-collect``, ``quadnn-paper``."""
