"""Diagnostics of the SoGuDiff method, each one command with its ``--help``:

    python -m bench.diagnostics.openloop       # open-loop style effects of a checkpoint on geometric_100
    python -m bench.diagnostics.expert_check   # the "default" expert budget against the "paper" one, timed
    python -m bench.diagnostics.expert_side    # the expert's passing side on oncoming / overtake scenes
    python -m bench.diagnostics.expert_axes    # the expert's plans at each axis' extremes
    python -m bench.diagnostics.demos_card DIR # a demonstration directory's manifest and data card
"""
