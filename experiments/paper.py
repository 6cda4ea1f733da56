"""Thin wrapper for the checkout: the same as the ``quadnn-paper`` console script (quadnn/apps/paper.py)."""

from quadnn.apps.paper import cli

if __name__ == "__main__":
    cli()
