"""``python -m bench.perf <section>``: see :mod:`bench.perf`."""

from bench.perf import main

main()
