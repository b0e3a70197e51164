"""Build ``manifest.json`` for a demonstration directory and print its data-set card.

    python -m bench.diagnostics.demos_card data/demos/single_axis

The manifest lists the finished shards, counts per arm, style histograms per axis, the stopping
count, total generation time and the generator config; the training data set reads it
(:mod:`planners.sogudiff.data.card`).
"""

from __future__ import annotations

import argparse

from planners.sogudiff.data.card import build_manifest, card


def main(argv=None) -> None:
    p = argparse.ArgumentParser(prog="python -m bench.diagnostics.demos_card", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("root")
    args = p.parse_args(argv)
    print(card(build_manifest(args.root)))


if __name__ == "__main__":
    main()
