"""The registry of the recurrent PPO networks: ``build_network(name, **kwargs)``."""

from __future__ import annotations

from baselines.crowdnav_rl.recurrent import RecurrentActorCritic

NETWORKS = ("dsrnn", "height", "navistar")


def build_network(name: str, **kwargs) -> RecurrentActorCritic:
    """DS-RNN (``dsrnn``), HEIGHT (``height``) or NaviSTAR (``navistar``) with the given sizes."""
    if name == "dsrnn":
        from baselines.crowdnav_rl.dsrnn import DSRNN

        return DSRNN(**kwargs)
    if name == "height":
        from baselines.crowdnav_rl.height import HEIGHT

        return HEIGHT(**kwargs)
    if name == "navistar":
        from baselines.crowdnav_rl.navistar import NaviSTAR

        return NaviSTAR(**kwargs)
    raise ValueError(f"network = {name!r}; allowed: {list(NETWORKS)}")


def parameter_count(net) -> int:
    return int(sum(p.numel() for p in net.parameters()))
