"""Seeded scenario suites: each scene is a deterministic function of (suite, index).

Suites:

========================  =======  ======================================================
name                      size     module
========================  =======  ======================================================
``random_crowd``          500      :mod:`envs.scenarios.random_crowd` (paper comparison set)
``geometric``             500      :mod:`envs.scenarios.geometric` (paper style set)
``geometric_100``         100      stratified subset of ``geometric`` (32/26/22/12/8)
``geometric_fig4``        4        four representative ``geometric`` scenes for the figures
                                   (passing 345, group 70, yield 190, overtaking 425)
``circle_crossing``       500      :mod:`envs.scenarios.circle_crossing` (CrowdNav test set)
``training``              None     :mod:`envs.scenarios.training` (unbounded stream)
``training_encounters``   None     :mod:`envs.scenarios.encounters` (unbounded; head-on and
                                   overtaking encounters for the pass axis's demonstrations)
``crossing_encounters``   None     :mod:`envs.scenarios.style_encounters` (unbounded; crossers
                                   on the robot's way, for the yield axis's demonstrations)
``group_encounters``      None     :mod:`envs.scenarios.style_encounters` (unbounded; a group
                                   on the robot's way, for the group axis's demonstrations)
``eth_ucy``               500      :mod:`envs.scenarios.eth_ucy` (recorded ETH/UCY crowds,
                                   100 episodes from each of eth, hotel, univ, zara1, zara2)
``eth_ucy_<scene>``       100      one scene of ``eth_ucy`` (the same episodes)
``eth_ucy[_<scene>]_orca`` 500/100 the same episodes with ORCA agents seeded from the recording
``yaml:<path>``           file     :mod:`envs.scenarios.yaml_suite` (a user's own scenes)
========================  =======  ======================================================

The evaluator picks a suite with ``suite=<name>`` (``conf/suite/<name>.yaml``; the unbounded
streams default to scenes 0-99) or ``suite=yaml:<path>``; ``docs/scenes.md`` describes the suites
and the YAML format for users.  The eth_ucy suite configs name the pedestrian mode
(``suite.mode=replay|orca_seeded``); :func:`suite_with_mode` maps it to the registered name.
"""

from __future__ import annotations

from typing import Callable, Iterator, Optional

from envs.scenarios import circle_crossing, encounters, eth_ucy, geometric, random_crowd, style_encounters, training
from envs.scenarios.common import check_index
from envs.scenarios.yaml_suite import dump_yaml_suite, load_yaml_scene, load_yaml_suite, yaml_suite_size
from envs.types import Scene

__all__ = ["list_suites", "suite_size", "get_scene", "iter_scenes", "load_yaml_suite", "dump_yaml_suite",
           "suite_with_mode"]

YAML_PREFIX = "yaml:"

#: ``geometric`` indices of the four representative scenes of the trajectory-distribution figures
#: (paper Fig. 3 and 5): a head-on pass, a walking pair, a single crosser, a slower walker ahead.
FIGURE_SCENES = (345, 70, 190, 425)


def _figure_scene(index: int) -> Scene:
    source = FIGURE_SCENES[index]
    scene = geometric.generate(source)
    return scene.replace(suite="geometric_fig4", index=index, meta={**scene.meta, "geometric_index": source})


# name -> (size or None for unbounded, generator)
_SUITES: dict[str, tuple[Optional[int], Callable[[int], Scene]]] = {
    "circle_crossing": (circle_crossing.SIZE, circle_crossing.generate),
    "geometric": (geometric.SIZE, geometric.generate),
    "geometric_100": (geometric.SIZE_100, geometric.generate_100),
    "geometric_fig4": (len(FIGURE_SCENES), _figure_scene),
    "random_crowd": (random_crowd.SIZE, random_crowd.generate),
    "training": (None, training.generate),
    "training_encounters": (None, encounters.generate),
    "crossing_encounters": (None, style_encounters.generate_crossing),
    "group_encounters": (None, style_encounters.generate_group),
    **{name: eth_ucy.make_generator(name) for name in eth_ucy.SUITES},
}


def suite_with_mode(name: str, mode) -> str:
    """The registered suite that runs ``name`` with pedestrian mode ``mode`` (``None``: ``name`` itself).

    Only the recorded-crowd suites have modes: ``eth_ucy...`` with ``"replay"`` (the name itself) or
    ``"orca_seeded"`` (``<name>_orca``); any other suite accepts ``None`` only.
    """
    if mode is None:
        return name
    if isinstance(name, str) and name in eth_ucy.SUITES and eth_ucy.SUITES[name][1] == "replay":
        return eth_ucy.suite_name(name, str(mode))
    raise ValueError(f"suite {name!r} has no pedestrian mode (suite.mode = {mode!r}); only the replay eth_ucy "
                     f"suites do: {sorted(k for k, v in eth_ucy.SUITES.items() if v[1] == 'replay')}")


def list_suites() -> list[str]:
    """Names of the built-in suites (``"yaml:<path>"`` is accepted in addition)."""
    return sorted(_SUITES)


def _lookup(name: str):
    if not isinstance(name, str):
        raise ValueError(f"suite name must be a string, got {name!r}")
    if name not in _SUITES:
        raise ValueError(f"unknown suite {name!r}; known suites: {list_suites()} (or 'yaml:<path>')")
    return _SUITES[name]


def suite_size(name: str) -> int | None:
    """Number of scenes of a suite; ``None`` for the unbounded ``training`` stream."""
    if isinstance(name, str) and name.startswith(YAML_PREFIX):
        return yaml_suite_size(name[len(YAML_PREFIX):])
    return _lookup(name)[0]


def get_scene(name: str, index: int) -> Scene:
    """Scene ``index`` of suite ``name``.

    Raises ValueError for an unknown suite (listing the known ones) or an index
    outside a finite suite (naming the valid range).
    """
    if isinstance(name, str) and name.startswith(YAML_PREFIX):
        path = name[len(YAML_PREFIX):]
        check_index(name, index, None)
        return load_yaml_scene(path, int(index))
    size, generate = _lookup(name)
    return generate(check_index(name, index, size))


def iter_scenes(name: str, start: int = 0, stop: int | None = None) -> Iterator[Scene]:
    """Scenes ``start .. stop-1`` of a suite (``stop=None``: to the end; endless for ``training``)."""
    if isinstance(name, str) and name.startswith(YAML_PREFIX):
        scenes = load_yaml_suite(name[len(YAML_PREFIX):])
        size = len(scenes)
        generate = scenes.__getitem__
    else:
        size, generate = _lookup(name)
    check_index(name, start, None)
    if stop is not None:
        if isinstance(stop, bool) or not isinstance(stop, int) or stop < start:
            raise ValueError(f"iter_scenes: stop must be an integer >= start ({start}), got {stop!r}")
        if size is not None and stop > size:
            raise ValueError(f"iter_scenes: stop {stop} exceeds the size {size} of suite {name!r}")
    if size is not None and start > size:
        raise ValueError(f"iter_scenes: start {start} exceeds the size {size} of suite {name!r}")
    end = stop if stop is not None else size
    return _iterate(generate, int(start), end)


def _iterate(generate, start: int, end: Optional[int]) -> Iterator[Scene]:
    i = start
    while end is None or i < end:
        yield generate(i)
        i += 1
