"""``python -m quadnn.stability [overrides]``: the paper's Prop. 2 (:mod:`quadnn.stability`) for a
composed config, as a Markdown table, and whether it certifies the run."""

from __future__ import annotations

import sys

from quadnn import config as qconfig
from quadnn.stability import applies, certified, table


def main(argv: list[str] | None = None) -> int:
    """Print the table for the config the overrides ``argv`` compose; 0 (also when Prop. 2 does not apply)."""
    run = qconfig.build(qconfig.compose_config(list(argv if argv is not None else sys.argv[1:])))
    why = applies(run)
    if why:
        print(f"not covered: {why}")
        return 0
    rows = list(run.stability)
    print(table(rows))
    print(f"\ncertified by Prop. 2: {'yes' if certified(rows) else 'no'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
