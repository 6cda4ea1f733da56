"""Thin wrapper for the checkout: the same as the ``quadnn-collect`` console script (quadnn/apps/collect.py)."""

from quadnn.apps.collect import cli

if __name__ == "__main__":
    cli()
