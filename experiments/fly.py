"""Thin wrapper for the checkout: the same as the ``quadnn-fly`` console script (quadnn/apps/fly.py)."""

from quadnn.apps.fly import cli

if __name__ == "__main__":
    cli()
